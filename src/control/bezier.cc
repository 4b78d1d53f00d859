#include "control/bezier.h"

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

void CheckCoefficients(const Eigen::Ref<const Eigen::MatrixXd>& coefficients) {
  if (coefficients.rows() < 1 || coefficients.cols() < 2) {
    throw std::invalid_argument("Bezier: need at least one output and order >= 1");
  }
  if (!coefficients.allFinite()) throw std::invalid_argument("Bezier: non-finite coefficient");
}

}  // namespace

double SaturatePhase(double phase) { return std::clamp(phase, 0.0, 1.0); }

Bezier::Bezier(Eigen::MatrixXd coefficients) : coefficients_(std::move(coefficients)) {
  CheckCoefficients(coefficients_);
}

void Bezier::SetCoefficients(const Eigen::Ref<const Eigen::MatrixXd>& coefficients) {
  CheckCoefficients(coefficients);
  coefficients_ = coefficients;
}

void Bezier::Evaluate(double s, Eigen::Ref<Eigen::VectorXd> value,
                      Eigen::Ref<Eigen::VectorXd> first, Eigen::Ref<Eigen::VectorXd> second) const {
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
    second +=
        (m * (m - 1) * Bernstein(m - 2, k, s)) * (a.col(k + 2) - 2.0 * a.col(k + 1) + a.col(k));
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
  BezierFitter fitter(s, order, static_cast<int>(values.rows()));
  Eigen::MatrixXd coefficients;
  fitter.Fit(values, &coefficients);
  return coefficients;
}

BezierFitter::BezierFitter(const Eigen::VectorXd& s, int order, int rows) {
  if (order < 1 || s.size() < order + 1 || !s.allFinite() || rows < 0) {
    throw std::invalid_argument("FitBezier: need order+1 or more finite samples");
  }
  Eigen::MatrixXd basis(s.size(), order + 1);
  for (int i = 0; i < s.size(); ++i) {
    for (int k = 0; k <= order; ++k) basis(i, k) = Bernstein(order, k, s(i));
  }
  qr_.compute(basis);
  if (qr_.rank() < order + 1) throw std::invalid_argument("FitBezier: phases not distinct enough");
  rhs_.resize(s.size(), rows);
  solution_.resize(order + 1, rows);
  householder_workspace_.resize(rows);
}

void BezierFitter::Fit(const Eigen::MatrixXd& values, Eigen::MatrixXd* coefficients) {
  if (values.rows() != num_outputs() || values.cols() != num_samples() || !values.allFinite()) {
    throw std::invalid_argument("BezierFitter: values must be finite, outputs x samples");
  }
  // The least-squares solution basis·x = valuesᵀ as ColPivHouseholderQR::solve computes it
  // (Eigen 3.4): x = P R⁻¹ Qᵀ valuesᵀ, with its temporaries replaced by the members.
  const Eigen::Index pivots = qr_.nonzeroPivots();
  rhs_ = values.transpose();
  qr_.householderQ().setLength(pivots).adjoint().applyThisOnTheLeft(rhs_, householder_workspace_);
  qr_.matrixQR()
      .topLeftCorner(pivots, pivots)
      .triangularView<Eigen::Upper>()
      .solveInPlace(rhs_.topRows(pivots));
  const auto& permutation = qr_.colsPermutation().indices();
  for (Eigen::Index i = 0; i < pivots; ++i) solution_.row(permutation(i)) = rhs_.row(i);
  for (Eigen::Index i = pivots; i < solution_.rows(); ++i) {
    solution_.row(permutation(i)).setZero();
  }
  *coefficients = solution_.transpose();
}

}  // namespace stonewalk
