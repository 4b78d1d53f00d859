#include "control/cbf.h"

#include <stdexcept>

namespace stonewalk {

double EcbfBarrier(double h, double h_dot, double beta) { return h_dot + beta * h; }

EcbfConstraint BuildEcbfConstraint(const EcbfInput& input, const EcbfParams& params) {
  if (!(params.beta > 0.0) || !(params.gamma > 0.0) || !(params.gamma_max >= params.gamma)) {
    throw std::invalid_argument("BuildEcbfConstraint: need beta > 0 and 0 < gamma <= gamma_max");
  }
  // Ḃ = ḧ + βḣ = (a + βḣ) + b·u, so Ḃ + (γd − δγ)B ≥ 0 reads −b·u + B·δγ ≤ a + βḣ + γd·B.
  EcbfConstraint row;
  row.barrier = EcbfBarrier(input.h, input.h_dot, params.beta);
  row.a_u = -input.h_ddot_input;
  row.a_gamma = row.barrier;
  row.b = input.h_ddot_drift + params.beta * input.h_dot + params.gamma * row.barrier;
  row.gamma_slack_min = params.gamma - params.gamma_max;
  row.gamma_slack_max = params.gamma;
  return row;
}

}  // namespace stonewalk
