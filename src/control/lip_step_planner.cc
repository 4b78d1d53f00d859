#include "control/lip_step_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stonewalk {
namespace {

// Over a phase of duration t with the ZMP z(s) = z_a + r s, e = ξ − z − r/ω obeys ė = ωe,
// so ξ(t) = z(t) + r/ω + (ξ(0) − z_a − r/ω)·e^{ωt}.
//
// Step: single support (ZMP p + u, rate 0, E = e^{ωT}), then double support (ZMP from
// p + u to the foothold f, r = (s − u)/T_ds with s = f − p, E_d = e^{ωT_ds}, k = 1/(ωT_ds)).
// With a = ξ(0) − p:
//   ξ_end − f = (s − u)·k·(1 − E_d) + (a − u)·E·E_d,
// affine in u. The nominal gait (u = 0) is periodic when ξ_end − f equals a with y
// mirrored (the stance foot alternates), which gives
//   a_x = s_x k (E_d − 1) / (E E_d − 1),   a_y = s_y k (E_d − 1) / (E E_d + 1).
struct StepFactors {
  double E, Ed, k;
};

StepFactors Factors(const LipGait& gait) {
  const double w = gait.omega();
  return {std::exp(w * gait.single_support), std::exp(w * gait.double_support),
          1.0 / (w * gait.double_support)};
}

}  // namespace

double LipGait::omega() const { return std::sqrt(gravity / com_height); }

Eigen::Vector2d NominalNextStep(const LipGait& gait, const Eigen::Vector2d& foothold) {
  return {gait.step_length, foothold.y() >= 0.0 ? -gait.step_width : gait.step_width};
}

Eigen::Vector2d NominalDcmOffset(const LipGait& gait, const Eigen::Vector2d& step,
                                 const Eigen::Vector2d& dcm_bias) {
  const StepFactors f = Factors(gait);
  return {(step.x() * f.k * (f.Ed - 1.0) - dcm_bias.x() * f.Ed) / (f.E * f.Ed - 1.0),
          (step.y() * f.k * (f.Ed - 1.0) - dcm_bias.y() * f.Ed) / (f.E * f.Ed + 1.0)};
}

Eigen::Vector2d PredictStepEndDcm(const LipGait& gait, const ComState& start,
                                  const Eigen::Vector2d& foothold, const Eigen::Vector2d& u,
                                  const Eigen::Vector2d& dcm_bias) {
  const StepFactors f = Factors(gait);
  const Eigen::Vector2d a = start.position + start.velocity / gait.omega();
  return (foothold - u) * f.k * (1.0 - f.Ed) + (a - u) * f.E * f.Ed + dcm_bias * f.Ed;
}

Eigen::Vector2d PlanZmpOffset(const LipGait& gait, const ComState& start,
                              const Eigen::Vector2d& foothold, const Eigen::Vector2d& dcm_bias) {
  return PlanStep(gait, start, foothold, dcm_bias,
                  StepTiming{gait.single_support, gait.single_support, 1, 0.0},
                  NominalNextStep(gait, foothold))
      .zmp_offset;
}

double CandidateDuration(double shortest, double longest, int candidates, int i) {
  return candidates > 1 ? shortest + (longest - shortest) * i / (candidates - 1) : shortest;
}

StepPlan PlanStep(const LipGait& gait, const ComState& start, const Eigen::Vector2d& foothold,
                  const Eigen::Vector2d& dcm_bias, const StepTiming& timing,
                  const Eigen::Vector2d& next_step, const Eigen::Vector2d& next_bias) {
  // ξ where the next step's periodic gait starts, whatever this step's duration.
  const Eigen::Vector2d target = NominalDcmOffset(gait, next_step, next_bias);
  StepPlan best;
  double best_cost = std::numeric_limits<double>::infinity();
  LipGait timed = gait;
  for (int i = 0; i < std::max(timing.candidates, 1); ++i) {
    timed.single_support = CandidateDuration(timing.shortest, timing.longest, timing.candidates, i);
    const StepFactors f = Factors(timed);
    const double gain = f.k * (1.0 - f.Ed) + f.E * f.Ed;  // −∂(ξ_end − f)/∂u
    // The prediction is affine in u: solve prediction(0) − gain·u = target, then clamp.
    const Eigen::Vector2d free_end =
        PredictStepEndDcm(timed, start, foothold, Eigen::Vector2d::Zero(), dcm_bias);
    const Eigen::Vector2d u =
        ((free_end - target) / gain).cwiseMax(-gait.zmp_limit).cwiseMin(gait.zmp_limit);
    const double dt = timed.single_support - gait.single_support;
    const double cost = (free_end - gain * u - target).squaredNorm() + timing.weight * dt * dt;
    if (cost < best_cost) {
      best_cost = cost;
      best = {u, timed.single_support};
    }
  }
  return best;
}

Eigen::Vector2d LiftoffDcmOffset(const LipGait& gait, const Eigen::Vector2d& foothold) {
  const StepFactors f = Factors(gait);
  const Eigen::Vector2d target = NominalDcmOffset(gait, NominalNextStep(gait, foothold));
  return (target - foothold * f.k * (1.0 - f.Ed)) / (f.E * f.Ed);
}

Eigen::Vector2d PlanInitiationZmp(const LipGait& gait, const ComState& start, double first,
                                  double second, const Eigen::Vector2d& dcm_goal) {
  // ξ at the end is affine in z1 (each axis on its own): evaluate at z1 = 0 and z1 = 1.
  const double w = gait.omega();
  const auto dcm_end = [&](const Eigen::Vector2d& z1) {
    const ComState a =
        PropagateLip(gait, start, start.position, (z1 - start.position) / first, first);
    const ComState b = PropagateLip(gait, a, z1, -z1 / second, second);
    return Eigen::Vector2d(b.position + b.velocity / w);
  };
  const Eigen::Vector2d at0 = dcm_end(Eigen::Vector2d::Zero());
  const Eigen::Vector2d slope = dcm_end(Eigen::Vector2d::Ones()) - at0;
  return (dcm_goal - at0).cwiseQuotient(slope);
}

ComState PropagateLip(const LipGait& gait, const ComState& start, const Eigen::Vector2d& zmp_start,
                      const Eigen::Vector2d& zmp_rate, double t) {
  // c_p = z(t) is a particular solution (c̈_p = 0); e = c − z solves ë = ω²e.
  const double w = gait.omega();
  const double ch = std::cosh(w * t), sh = std::sinh(w * t);
  const Eigen::Vector2d e0 = start.position - zmp_start;
  const Eigen::Vector2d e0_dot = start.velocity - zmp_rate;
  ComState out;
  out.position = zmp_start + zmp_rate * t + e0 * ch + e0_dot * (sh / w);
  out.velocity = zmp_rate + e0 * (w * sh) + e0_dot * ch;
  return out;
}

std::vector<ComState> PropagateLipThrough(const LipGait& gait, const ComState& start,
                                          const std::vector<Eigen::Vector2d>& zmp, double dt) {
  std::vector<ComState> states;
  PropagateLipThrough(gait, start, zmp, dt, &states);
  return states;
}

void PropagateLipThrough(const LipGait& gait, const ComState& start,
                         const std::vector<Eigen::Vector2d>& zmp, double dt,
                         std::vector<ComState>* states) {
  std::vector<ComState>& out = *states;
  out.resize(std::max<size_t>(zmp.size(), 1));
  out[0] = start;
  for (size_t i = 0; i + 1 < zmp.size(); ++i) {
    out[i + 1] = PropagateLip(gait, out[i], zmp[i], (zmp[i + 1] - zmp[i]) / dt, dt);
  }
}

Eigen::Vector2d AngularMomentumZmpShift(const Eigen::Vector3d& angular_momentum_rate, double mass,
                                        double gravity) {
  return Eigen::Vector2d(-angular_momentum_rate.y(), angular_momentum_rate.x()) / (mass * gravity);
}

Eigen::Vector2d DcmFeedbackZmp(const Eigen::Vector2d& planned_zmp, const Eigen::Vector2d& measured,
                               const Eigen::Vector2d& planned, double rate, double omega) {
  return planned_zmp + (1.0 + rate / omega) * (measured - planned);
}

}  // namespace stonewalk
