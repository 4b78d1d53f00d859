#include "control/bezier.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stonewalk {
namespace {

// Bernstein basis B_{k,n}(s) = C(n,k) s^k (1−s)^(n−k).
double Bernstein(int n, int k, double s) {
  double binomial = 1.0;
  for (int i = 1; i <= k; ++i) binomial = binomial * (n - k + i) / i;
  return binomial * std::pow(s, k) * std::pow(1.0 - s, n - k);
}

}  // namespace

double SaturatePhase(double phase) { return std::clamp(phase, 0.0, 1.0); }

Bezier::Bezier(Eigen::MatrixXd coefficients) : coefficients_(std::move(coefficients)) {
  if (coefficients_.rows() < 1 || coefficients_.cols() < 2) {
    throw std::invalid_argument("Bezier: need at least one output and order >= 1");
  }
  if (!coefficients_.allFinite()) throw std::invalid_argument("Bezier: non-finite coefficient");
}

void Bezier::Evaluate(double s, Eigen::Ref<Eigen::VectorXd> value,
                      Eigen::Ref<Eigen::VectorXd> first,
                      Eigen::Ref<Eigen::VectorXd> second) const {
  const int m = order();
  const auto& a = coefficients_;
  value.setZero();
  first.setZero();
  second.setZero();
  for (int k = 0; k <= m; ++k) value += Bernstein(m, k, s) * a.col(k);
  // b′ = M Σ (α_{k+1} − α_k) B_{k,M−1}; b″ = M(M−1) Σ (α_{k+2} − 2α_{k+1} + α_k) B_{k,M−2}.
  for (int k = 0; k < m; ++k) {
    first += (m * Bernstein(m - 1, k, s)) * (a.col(k + 1) - a.col(k));
  }
  for (int k = 0; k + 1 < m; ++k) {
    second += (m * (m - 1) * Bernstein(m - 2, k, s)) *
              (a.col(k + 2) - 2.0 * a.col(k + 1) + a.col(k));
  }
}

BezierValue Bezier::Evaluate(double s) const {
  BezierValue out{Eigen::VectorXd(num_outputs()), Eigen::VectorXd(num_outputs()),
                  Eigen::VectorXd(num_outputs())};
  Evaluate(s, out.value, out.first, out.second);
  return out;
}

Eigen::MatrixXd FitBezier(const Eigen::VectorXd& s, const Eigen::MatrixXd& values, int order) {
  if (order < 1 || s.size() != values.cols() || s.size() < order + 1 || !s.allFinite() ||
      !values.allFinite()) {
    throw std::invalid_argument("FitBezier: need order+1 or more finite samples");
  }
  Eigen::MatrixXd basis(s.size(), order + 1);
  for (int i = 0; i < s.size(); ++i) {
    for (int k = 0; k <= order; ++k) basis(i, k) = Bernstein(order, k, s(i));
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(basis);
  if (qr.rank() < order + 1) throw std::invalid_argument("FitBezier: phases not distinct enough");
  return qr.solve(values.transpose()).transpose();
}

}  // namespace stonewalk
