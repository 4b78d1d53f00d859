#include "control/qp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace stonewalk {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A constraint normal whose component outside the span of the active normals
// (in the metric of H⁻¹) is below this fraction of its length is treated as
// linearly dependent on them.
constexpr double kDependencyRatio = 1e-10;

// Dual step components below this fraction of the largest one are rounding noise.
constexpr double kDualStepRatio = 1e-14;

// Rotates columns a, b of m by the Givens rotation (c, s):
// a ← c a + s b,  b ← −s a + c b.
void RotateColumns(Eigen::MatrixXd& m, int a, int b, double c, double s) {
  double* col_a = m.col(a).data();
  double* col_b = m.col(b).data();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    const double va = col_a[i];
    const double vb = col_b[i];
    col_a[i] = c * va + s * vb;
    col_b[i] = -s * va + c * vb;
  }
}

}  // namespace

const char* ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal:
      return "ok";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kMaxIterations:
      return "max_iter";
    case QpStatus::kInvalidInput:
      return "invalid";
  }
  return "invalid";
}

QpSolver::QpSolver(int num_variables, int num_equalities, int num_inequalities,
                   const QpSettings& settings)
    : n_(num_variables),
      m_eq_(num_equalities),
      m_in_(num_inequalities),
      settings_(settings),
      cholesky_(num_variables),
      normals_eq_(num_variables, num_equalities),
      normals_in_(num_variables, num_inequalities),
      row_norm_eq_(num_equalities),
      row_norm_in_(num_inequalities),
      J_(num_variables, num_variables),
      R_(num_variables, num_variables),
      d_(num_variables),
      z_(num_variables),
      r_(num_variables),
      u_(num_variables + 1),
      x_(num_variables),
      work_(num_variables),
      active_(num_variables),
      is_active_(num_equalities + num_inequalities + 2 * num_variables),
      warm_list_() {
  warm_list_.reserve(num_variables);
  result_.x = Eigen::VectorXd::Zero(num_variables);
  result_.multipliers = Eigen::VectorXd::Zero(is_active_.size());
  result_.active_set.reserve(num_variables);
}

const QpResult& QpSolver::Solve(const QpProblem& problem) {
  if (!ValidInput(problem)) {
    x_.setZero();
    q_ = 0;
    iterations_ = 0;
    WriteResult(problem, QpStatus::kInvalidInput);
    return result_;
  }
  WriteResult(problem, Run(problem));
  return result_;
}

bool QpSolver::ValidInput(const QpProblem& problem) const {
  const auto rows_ok = [this](const Eigen::MatrixXd& a, const Eigen::VectorXd& b, int m) {
    return a.rows() == m && (m == 0 || a.cols() == n_) && b.size() == m && a.allFinite() &&
           b.allFinite();
  };
  if (problem.H.rows() != n_ || problem.H.cols() != n_ || problem.g.size() != n_ ||
      !problem.H.allFinite() || !problem.g.allFinite() ||
      !rows_ok(problem.A_eq, problem.b_eq, m_eq_) || !rows_ok(problem.A_in, problem.b_in, m_in_)) {
    return false;
  }
  if (problem.lb.size() != 0 && problem.lb.size() != n_) return false;
  if (problem.ub.size() != 0 && problem.ub.size() != n_) return false;
  for (Eigen::Index i = 0; i < problem.lb.size(); ++i) {
    if (std::isnan(problem.lb(i)) || problem.lb(i) == kInfinity) return false;
  }
  for (Eigen::Index i = 0; i < problem.ub.size(); ++i) {
    if (std::isnan(problem.ub(i)) || problem.ub(i) == -kInfinity) return false;
  }
  return true;
}

double QpSolver::Slack(const QpProblem& problem, int id) const {
  if (id < m_eq_) return normals_eq_.col(id).dot(x_) - problem.b_eq(id);
  id -= m_eq_;
  if (id < m_in_) return normals_in_.col(id).dot(x_) - problem.b_in(id);
  id -= m_in_;
  if (id < n_) return problem.lb.size() == 0 ? kInfinity : x_(id) - problem.lb(id);
  id -= n_;
  return problem.ub.size() == 0 ? kInfinity : problem.ub(id) - x_(id);
}

double QpSolver::RowNorm(int id) const {
  if (id < m_eq_) return row_norm_eq_(id);
  if (id < m_eq_ + m_in_) return row_norm_in_(id - m_eq_);
  return 1.0;
}

double QpSolver::NormalDot(int id, const Eigen::VectorXd& v) const {
  if (id < m_eq_) return normals_eq_.col(id).dot(v);
  id -= m_eq_;
  if (id < m_in_) return normals_in_.col(id).dot(v);
  id -= m_in_;
  if (id < n_) return v(id);
  return -v(id - n_);
}

void QpSolver::ComputeTransformedNormal(int id) {
  if (id < m_eq_) {
    d_.noalias() = J_.transpose() * normals_eq_.col(id);
    return;
  }
  id -= m_eq_;
  if (id < m_in_) {
    d_.noalias() = J_.transpose() * normals_in_.col(id);
    return;
  }
  id -= m_in_;
  // Bounds: the normal is ±e_i, so Jᵀn is a row of J.
  if (id < n_) {
    d_ = J_.row(id).transpose();
  } else {
    d_ = -J_.row(id - n_).transpose();
  }
}

int QpSolver::ChooseViolatedConstraint(const QpProblem& problem) {
  const double threshold = -settings_.tolerance;
  while (warm_cursor_ < static_cast<int>(warm_list_.size())) {
    const int id = warm_list_[warm_cursor_++];
    if (id >= m_eq_ && !is_active_[id] && Slack(problem, id) < threshold * RowNorm(id)) return id;
  }
  int chosen = -1;
  double most_negative = threshold;
  const int first_bound = m_eq_ + m_in_;
  for (int id = m_eq_; id < first_bound; ++id) {
    if (is_active_[id]) continue;
    const double slack = Slack(problem, id) / RowNorm(id);
    if (slack < most_negative) {
      most_negative = slack;
      chosen = id;
    }
  }
  for (int i = 0; i < problem.lb.size(); ++i) {
    const double slack = x_(i) - problem.lb(i);
    if (slack < most_negative && !is_active_[first_bound + i]) {
      most_negative = slack;
      chosen = first_bound + i;
    }
  }
  for (int i = 0; i < problem.ub.size(); ++i) {
    const double slack = problem.ub(i) - x_(i);
    if (slack < most_negative && !is_active_[first_bound + n_ + i]) {
      most_negative = slack;
      chosen = first_bound + n_ + i;
    }
  }
  return chosen;
}

void QpSolver::AddToFactor(int id) {
  // Rotate d's tail into its component q, so that the new R column is d's head.
  for (int j = n_ - 1; j > q_; --j) {
    const double b = d_(j);
    if (b == 0.0) continue;
    const double a = d_(j - 1);
    const double h = std::sqrt(a * a + b * b);
    const double c = a / h;
    const double s = b / h;
    d_(j - 1) = h;
    d_(j) = 0.0;
    RotateColumns(J_, j - 1, j, c, s);
  }
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  active_[q_] = id;
  is_active_[id] = 1;
  ++q_;
}

void QpSolver::DropFromFactor(int position) {
  is_active_[active_[position]] = 0;
  for (int j = position; j + 1 < q_; ++j) {
    active_[j] = active_[j + 1];
    u_(j) = u_(j + 1);
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
  }
  u_(q_ - 1) = u_(q_);
  --q_;
  // R is now upper Hessenberg from column `position` on: restore it with Givens
  // rotations of rows (j, j+1), applied to the columns of J as well.
  for (int j = position; j < q_; ++j) {
    const double a = R_(j, j);
    const double b = R_(j + 1, j);
    if (b == 0.0) continue;
    const double h = std::sqrt(a * a + b * b);
    const double c = a / h;
    const double s = b / h;
    R_(j, j) = h;
    R_(j + 1, j) = 0.0;
    for (int k = j + 1; k < q_; ++k) {
      const double ra = R_(j, k);
      const double rb = R_(j + 1, k);
      R_(j, k) = c * ra + s * rb;
      R_(j + 1, k) = -s * ra + c * rb;
    }
    RotateColumns(J_, j, j + 1, c, s);
  }
}

// The dual active-set iterations: from the unconstrained minimiser, the equalities
// first, then the most violated inequality or bound, one at a time, until none is left.
QpStatus QpSolver::Run(const QpProblem& problem) {
  ResetActiveSet();
  for (int i = 0; i < problem.lb.size(); ++i) {
    if (problem.ub.size() != 0 && problem.lb(i) > problem.ub(i)) return QpStatus::kInfeasible;
  }
  if (!StartAtUnconstrainedMinimum(problem)) return QpStatus::kInvalidInput;
  ComputeRowNorms(problem);
  if (!AddEqualities(problem)) return QpStatus::kInfeasible;
  for (;;) {
    const int p = ChooseViolatedConstraint(problem);
    if (p < 0) return QpStatus::kOptimal;
    if (const std::optional<QpStatus> failure = MakeActive(problem, p)) return *failure;
  }
}

void QpSolver::ResetActiveSet() {
  q_ = 0;
  iterations_ = 0;
  std::fill(is_active_.begin(), is_active_.end(), 0);
  warm_cursor_ = settings_.warm_start ? 0 : static_cast<int>(warm_list_.size());
  x_.setZero();
}

bool QpSolver::StartAtUnconstrainedMinimum(const QpProblem& problem) {
  cholesky_.compute(problem.H);
  if (cholesky_.info() != Eigen::Success) return false;
  // J = L⁻ᵀ; the unconstrained minimiser is x = −H⁻¹g = −J Jᵀ g.
  J_.setIdentity();
  cholesky_.matrixU().solveInPlace(J_);
  work_.noalias() = J_.transpose() * problem.g;
  x_.noalias() = -J_ * work_;
  return x_.allFinite();
}

void QpSolver::ComputeRowNorms(const QpProblem& problem) {
  normals_eq_ = problem.A_eq.transpose();
  normals_in_ = problem.A_in.transpose();
  // A zero row keeps norm 1, so 0 ≥ b with b > 0 is found infeasible.
  for (int i = 0; i < m_eq_; ++i) {
    const double norm = normals_eq_.col(i).norm();
    row_norm_eq_(i) = norm > 0.0 ? norm : 1.0;
  }
  for (int i = 0; i < m_in_; ++i) {
    const double norm = normals_in_.col(i).norm();
    row_norm_in_(i) = norm > 0.0 ? norm : 1.0;
  }
}

bool QpSolver::ComputeSteps() {
  const int free_dims = n_ - q_;
  const double free_norm = d_.tail(free_dims).norm();
  for (int i = q_ - 1; i >= 0; --i) {
    double sum = d_(i);
    for (int j = i + 1; j < q_; ++j) sum -= R_(i, j) * r_(j);
    r_(i) = sum / R_(i, i);
  }
  if (free_norm <= kDependencyRatio * d_.norm()) {
    z_.setZero();
    return false;
  }
  z_.noalias() = J_.rightCols(free_dims) * d_.tail(free_dims);
  return true;
}

bool QpSolver::AddEqualities(const QpProblem& problem) {
  // Full steps of either sign; equalities are never dropped.
  for (int id = 0; id < m_eq_; ++id) {
    ComputeTransformedNormal(id);
    const double slack = Slack(problem, id);
    if (!ComputeSteps()) {
      if (std::abs(slack) > settings_.tolerance * RowNorm(id)) {
        return false;
      }
      continue;  // redundant row
    }
    const double step = -slack / NormalDot(id, z_);
    x_ += step * z_;
    u_.head(q_) -= step * r_.head(q_);
    u_(q_) = step;
    AddToFactor(id);
    ++iterations_;
  }
  return true;
}

int QpSolver::BlockingConstraint(double* dual_step) const {
  // Partial (dual) step: the largest step keeping active multipliers ≥ 0.
  *dual_step = kInfinity;
  int blocking = -1;
  const double r_scale = q_ > 0 ? r_.head(q_).cwiseAbs().maxCoeff() : 0.0;
  for (int j = 0; j < q_; ++j) {
    if (active_[j] < m_eq_ || r_(j) <= kDualStepRatio * r_scale) continue;
    const double ratio = u_(j) / r_(j);
    if (ratio < *dual_step) {
      *dual_step = ratio;
      blocking = j;
    }
  }
  return blocking;
}

std::optional<QpStatus> QpSolver::MakeActive(const QpProblem& problem, int p) {
  u_(q_) = 0.0;
  for (;;) {
    if (iterations_ >= settings_.max_iterations) return QpStatus::kMaxIterations;
    ++iterations_;
    ComputeTransformedNormal(p);
    const bool independent = ComputeSteps();
    double dual_step = kInfinity;
    const int blocking = BlockingConstraint(&dual_step);
    // Full (primal) step: the step that makes constraint p active.
    double full_step = kInfinity;
    if (independent) {
      full_step = -Slack(problem, p) / NormalDot(p, z_);
    }

    if (blocking < 0 && !independent) return QpStatus::kInfeasible;
    const double step = std::min(dual_step, full_step);
    if (independent) x_ += step * z_;
    u_.head(q_) -= step * r_.head(q_);
    u_(q_) += step;
    if (independent && full_step <= dual_step) {
      AddToFactor(p);
      // A bound is met exactly, so lb = ub variables stay consistent.
      const int bound = p - m_eq_ - m_in_;
      if (bound >= 0 && bound < n_) x_(bound) = problem.lb(bound);
      if (bound >= n_) x_(bound - n_) = problem.ub(bound - n_);
      return std::nullopt;
    }
    DropFromFactor(blocking);
  }
}

void QpSolver::WriteResult(const QpProblem& problem, QpStatus status) {
  result_.multipliers.setZero();
  result_.active_set.clear();
  for (int j = 0; j < q_; ++j) {
    result_.multipliers(active_[j]) = u_(j);
    result_.active_set.push_back(active_[j]);
  }
  const bool finite = x_.allFinite() && result_.multipliers.allFinite();
  if (status == QpStatus::kInvalidInput || !finite) {
    status = QpStatus::kInvalidInput;
    x_.setZero();
    result_.multipliers.setZero();
    result_.active_set.clear();
  }
  result_.status = status;
  result_.x = x_;
  result_.iterations = iterations_;
  if (status == QpStatus::kInvalidInput) {
    result_.objective = 0.0;
  } else {
    work_.noalias() = problem.H.selfadjointView<Eigen::Lower>() * x_;
    result_.objective = 0.5 * x_.dot(work_) + problem.g.dot(x_);
  }
  warm_list_.assign(result_.active_set.begin(), result_.active_set.end());
}

}  // namespace stonewalk
