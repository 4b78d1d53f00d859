// Dense strictly convex quadratic programming for the 1 kHz CLF-ECBF-QP loop
// (paper eqs. (10), (16), (24)): the Goldfarb–Idnani dual active-set method
// (Math. Programming 27, 1983) on Eigen matrices. It starts from the
// unconstrained minimiser and adds violated constraints one at a time, keeping the
// dual feasible; the Cholesky factor of H is computed once per solve and the
// factorisation J = L⁻ᵀQ, R of the active constraints is updated with Givens
// rotations. Simple bounds are handled as unit normals, never as dense rows. A
// QpSolver is built for one problem size, preallocates all of its storage and does
// no heap allocation in Solve, so it can run inside the control tick.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <optional>
#include <vector>

namespace stonewalk {

// minimise ½ xᵀH x + gᵀx
// subject to A_eq x = b_eq,  A_in x ≥ b_in,  lb ≤ x ≤ ub.
struct QpProblem {
  Eigen::MatrixXd H;     // n × n, symmetric positive definite; its lower triangle is read
  Eigen::VectorXd g;     // n, linear cost
  Eigen::MatrixXd A_eq;  // m_eq × n, equality rows
  Eigen::VectorXd b_eq;  // m_eq
  Eigen::MatrixXd A_in;  // m_in × n, inequality rows in the form A_in x ≥ b_in
  Eigen::VectorXd b_in;  // m_in
  Eigen::VectorXd lb;    // n lower bounds (-inf = none), or empty for no lower bounds
  Eigen::VectorXd ub;    // n upper bounds (+inf = none), or empty for no upper bounds
};

struct QpSettings {
  // Active-set changes (constraint additions plus drops) before giving up.
  int max_iterations = 200;
  // A constraint counts as satisfied when its slack divided by its row norm (the
  // distance from x to the constraint's hyperplane) is at least -tolerance.
  double tolerance = 1e-9;
  // Try the previous solve's active constraints first; the solution is the same,
  // only the iteration count changes.
  bool warm_start = false;
};

enum class QpStatus {
  kOptimal,        // x satisfies the KKT conditions
  kInfeasible,     // the constraints contradict each other
  kMaxIterations,  // QpSettings::max_iterations reached; x is the last iterate
  kInvalidInput,   // wrong sizes, non-finite data or H not positive definite; x = 0
};

// "ok", "infeasible", "max_iter", "invalid" (the words of trace.csv's qp_status).
const char* ToString(QpStatus status);

// Constraints are numbered in one list: equalities 0..m_eq-1, inequality rows
// m_eq..m_eq+m_in-1, lower bound of x_i at m_eq+m_in+i, upper bound of x_i at
// m_eq+m_in+n+i. With that numbering the KKT stationarity condition reads
//   H x + g = A_eqᵀ λ_eq + A_inᵀ λ_in + λ_lb − λ_ub,
// with λ_in, λ_lb, λ_ub ≥ 0 and λ_eq free.
struct QpResult {
  QpStatus status = QpStatus::kInvalidInput;
  Eigen::VectorXd x;            // n, always finite
  Eigen::VectorXd multipliers;  // m_eq + m_in + 2n, zero for inactive constraints
  std::vector<int> active_set;  // numbers of the active constraints, in order of addition
  int iterations = 0;           // active-set changes made
  double objective = 0.0;       // ½ xᵀH x + gᵀx at x
};

class QpSolver {
 public:
  // A solver for problems with num_variables unknowns, num_equalities rows in A_eq
  // and num_inequalities rows in A_in (bounds are always allowed).
  QpSolver(int num_variables, int num_equalities, int num_inequalities,
           const QpSettings& settings = QpSettings());

  // Solves the problem; the reference stays valid until the next call.
  const QpResult& Solve(const QpProblem& problem);

  const QpResult& result() const { return result_; }
  const QpSettings& settings() const { return settings_; }
  void set_settings(const QpSettings& settings) { settings_ = settings; }

  int num_variables() const { return n_; }
  int num_equalities() const { return m_eq_; }
  int num_inequalities() const { return m_in_; }

 private:
  bool ValidInput(const QpProblem& problem) const;
  QpStatus Run(const QpProblem& problem);
  // Empties the active set and sets x = 0.
  void ResetActiveSet();
  // Factors H and sets J = L⁻ᵀ and x = −H⁻¹g; false when H is not positive definite or x
  // is not finite.
  bool StartAtUnconstrainedMinimum(const QpProblem& problem);
  // The normals (rows of A_eq, A_in as columns) and their norms.
  void ComputeRowNorms(const QpProblem& problem);
  // Step directions for the candidate in d_: z = J₂d₂ (primal), r = R⁻¹d₁ (dual). False
  // when its normal depends linearly on the active normals (z = 0).
  bool ComputeSteps();
  // Makes every equality active; false when they contradict each other.
  bool AddEqualities(const QpProblem& problem);
  // The position of the active constraint that limits the dual step (−1 for none), and
  // that step.
  int BlockingConstraint(double* dual_step) const;
  // Steps until constraint p is active, dropping the active constraints that block it;
  // the failure status, or nothing once p is active.
  std::optional<QpStatus> MakeActive(const QpProblem& problem, int p);
  // Slack nᵀx − b of constraint `id` at the current x (+inf for an absent bound).
  double Slack(const QpProblem& problem, int id) const;
  double RowNorm(int id) const;
  // The most violated inactive constraint (warm-start list first), or -1.
  int ChooseViolatedConstraint(const QpProblem& problem);
  // d = Jᵀ n for the normal n of constraint `id`.
  void ComputeTransformedNormal(int id);
  // n_idᵀ v for the normal of constraint `id`.
  double NormalDot(int id, const Eigen::VectorXd& v) const;
  // Appends the constraint whose transformed normal is in d_ to J and R.
  void AddToFactor(int id);
  // Removes the active constraint at position `position` from J, R and the
  // multipliers u_ (including the candidate's slot at u_(q)).
  void DropFromFactor(int position);
  void WriteResult(const QpProblem& problem, QpStatus status);

  int n_;
  int m_eq_;
  int m_in_;
  QpSettings settings_;

  Eigen::LLT<Eigen::MatrixXd> cholesky_;
  Eigen::MatrixXd normals_eq_;  // n × m_eq, A_eqᵀ (contiguous columns)
  Eigen::MatrixXd normals_in_;  // n × m_in, A_inᵀ
  Eigen::VectorXd row_norm_eq_;
  Eigen::VectorXd row_norm_in_;
  Eigen::MatrixXd J_;  // n × n, L⁻ᵀ Q
  Eigen::MatrixXd R_;  // n × n, its leading q × q block is upper triangular
  Eigen::VectorXd d_;  // Jᵀ n_p
  Eigen::VectorXd z_;  // primal step direction
  Eigen::VectorXd r_;  // dual step direction
  Eigen::VectorXd u_;  // n + 1 multipliers of the active set plus the candidate
  Eigen::VectorXd x_;
  Eigen::VectorXd work_;
  std::vector<int> active_;      // constraint numbers by position, size q_
  std::vector<char> is_active_;  // by constraint number
  std::vector<int> warm_list_;   // previous solve's active set
  int q_ = 0;
  int warm_cursor_ = 0;
  int iterations_ = 0;
  QpResult result_;
};

}  // namespace stonewalk
