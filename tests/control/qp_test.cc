#include "control/qp.h"

#include <gtest/gtest.h>
#include <optimization.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>

#include "core/allocation_counter.h"
#include "qp_instances.h"

namespace stonewalk {
namespace {

using qp_instances::kVariables;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kInstanceCount = 2000;

QpSolver MakeSolverFor(const QpProblem& problem, bool warm_start = false) {
  QpSettings settings;
  settings.warm_start = warm_start;
  return QpSolver(static_cast<int>(problem.g.size()), static_cast<int>(problem.b_eq.size()),
                  static_cast<int>(problem.b_in.size()), settings);
}

// Relative KKT residuals, each scaled by the magnitudes of the terms it sums.
struct KktErrors {
  double stationarity = 0.0;
  double primal = 0.0;
  double dual = 0.0;
  double complementarity = 0.0;
};

KktErrors CheckKkt(const QpProblem& problem, const QpResult& result) {
  const int n = static_cast<int>(problem.g.size());
  const int m_eq = static_cast<int>(problem.b_eq.size());
  const int m_in = static_cast<int>(problem.b_in.size());
  const Eigen::VectorXd& x = result.x;
  const Eigen::VectorXd& lambda = result.multipliers;
  const Eigen::VectorXd lambda_eq = lambda.head(m_eq);
  const Eigen::VectorXd lambda_in = lambda.segment(m_eq, m_in);
  const Eigen::VectorXd lambda_lb = lambda.segment(m_eq + m_in, n);
  const Eigen::VectorXd lambda_ub = lambda.segment(m_eq + m_in + n, n);
  const Eigen::VectorXd residual = problem.H * x + problem.g -
                                   problem.A_eq.transpose() * lambda_eq -
                                   problem.A_in.transpose() * lambda_in - lambda_lb + lambda_ub;
  const Eigen::VectorXd magnitude =
      Eigen::VectorXd::Ones(n) + problem.H.cwiseAbs() * x.cwiseAbs() + problem.g.cwiseAbs() +
      problem.A_eq.transpose().cwiseAbs() * lambda_eq.cwiseAbs() +
      problem.A_in.transpose().cwiseAbs() * lambda_in.cwiseAbs() + lambda_lb + lambda_ub;
  KktErrors errors;
  errors.stationarity = residual.cwiseAbs().cwiseQuotient(magnitude).maxCoeff();

  const auto row_error = [&](const Eigen::MatrixXd& a, const Eigen::VectorXd& b, int row) {
    const double slack = a.row(row).dot(x) - b(row);
    const double scale = 1.0 + std::abs(b(row)) + a.row(row).cwiseAbs().dot(x.cwiseAbs());
    return slack / scale;
  };
  const double lambda_scale = 1.0 + lambda.cwiseAbs().maxCoeff();
  for (int i = 0; i < m_eq; ++i) {
    errors.primal = std::max(errors.primal, std::abs(row_error(problem.A_eq, problem.b_eq, i)));
  }
  for (int i = 0; i < m_in; ++i) {
    const double slack = row_error(problem.A_in, problem.b_in, i);
    errors.primal = std::max(errors.primal, -slack);
    errors.dual = std::max(errors.dual, -lambda_in(i) / lambda_scale);
    errors.complementarity =
        std::max(errors.complementarity, std::abs(slack * lambda_in(i)) / lambda_scale);
  }
  for (int i = 0; i < n; ++i) {
    const double slack_lb = (x(i) - problem.lb(i)) / (1.0 + std::abs(problem.lb(i)));
    const double slack_ub = (problem.ub(i) - x(i)) / (1.0 + std::abs(problem.ub(i)));
    errors.primal = std::max({errors.primal, -slack_lb, -slack_ub});
    errors.dual =
        std::max({errors.dual, -lambda_lb(i) / lambda_scale, -lambda_ub(i) / lambda_scale});
    if (std::isfinite(slack_lb)) {
      errors.complementarity =
          std::max(errors.complementarity, std::abs(slack_lb * lambda_lb(i)) / lambda_scale);
    }
    if (std::isfinite(slack_ub)) {
      errors.complementarity =
          std::max(errors.complementarity, std::abs(slack_ub * lambda_ub(i)) / lambda_scale);
    }
  }
  return errors;
}

// ALGLIB's dense interior-point QP as the oracle.
struct OracleSolution {
  int termination_type = 0;
  Eigen::VectorXd x;
};

OracleSolution SolveWithAlglib(const QpProblem& problem) {
  const int n = static_cast<int>(problem.g.size());
  const int m_eq = static_cast<int>(problem.b_eq.size());
  const int m_in = static_cast<int>(problem.b_in.size());
  alglib::minqpstate state;
  alglib::minqpcreate(n, state);
  alglib::real_2d_array quadratic;
  quadratic.setlength(n, n);
  alglib::real_1d_array linear, lower, upper, scale;
  linear.setlength(n);
  lower.setlength(n);
  upper.setlength(n);
  scale.setlength(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) quadratic(i, j) = problem.H(i, j);
    linear(i) = problem.g(i);
    lower(i) = std::isfinite(problem.lb(i)) ? problem.lb(i) : alglib::fp_neginf;
    upper(i) = std::isfinite(problem.ub(i)) ? problem.ub(i) : alglib::fp_posinf;
    scale(i) = 1.0 / std::sqrt(problem.H(i, i));
  }
  alglib::minqpsetquadraticterm(state, quadratic);
  alglib::minqpsetlinearterm(state, linear);
  alglib::minqpsetbc(state, lower, upper);
  const int rows = m_eq + m_in;
  if (rows > 0) {
    alglib::real_2d_array constraints;
    alglib::integer_1d_array types;
    constraints.setlength(rows, n + 1);
    types.setlength(rows);
    for (int r = 0; r < rows; ++r) {
      const bool equality = r < m_eq;
      for (int j = 0; j < n; ++j) {
        constraints(r, j) = equality ? problem.A_eq(r, j) : problem.A_in(r - m_eq, j);
      }
      constraints(r, n) = equality ? problem.b_eq(r) : problem.b_in(r - m_eq);
      types(r) = equality ? 0 : 1;
    }
    alglib::minqpsetlc(state, constraints, types);
  }
  alglib::minqpsetscale(state, scale);
  alglib::minqpsetalgodenseipm(state, 1e-13);
  alglib::minqpoptimize(state);
  alglib::real_1d_array solution;
  alglib::minqpreport report;
  alglib::minqpresults(state, solution, report);
  OracleSolution oracle;
  oracle.termination_type = static_cast<int>(report.terminationtype);
  oracle.x.resize(n);
  for (int i = 0; i < n; ++i) oracle.x(i) = solution(i);
  return oracle;
}

double Objective(const QpProblem& problem, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(problem.H * x) + problem.g.dot(x);
}

TEST(QpSolverTest, ToStringGivesTraceWords) {
  EXPECT_STREQ(ToString(QpStatus::kOptimal), "ok");
  EXPECT_STREQ(ToString(QpStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(ToString(QpStatus::kMaxIterations), "max_iter");
  EXPECT_STREQ(ToString(QpStatus::kInvalidInput), "invalid");
}

// Nocedal & Wright, Numerical Optimization, Example 16.4: minimise
// (x1 − 1)² + (x2 − 2.5)² over a pentagon; x* = (1.4, 1.7), only row 0 active with
// multiplier 0.8 (∇f = (0.8, −1.6) = 0.8 · (1, −2)).
TEST(QpSolverTest, TextbookExampleWithInequalities) {
  QpProblem problem;
  problem.H = 2.0 * Eigen::Matrix2d::Identity();
  problem.g = Eigen::Vector2d(-2.0, -5.0);
  problem.A_in.resize(3, 2);
  problem.A_in << 1, -2, -1, -2, -1, 2;
  problem.b_in = Eigen::Vector3d(-2.0, -6.0, -2.0);
  problem.lb = Eigen::Vector2d::Zero();
  problem.ub = Eigen::Vector2d(kInf, kInf);
  QpSolver solver(2, 0, 3);
  const QpResult& result = solver.Solve(problem);
  ASSERT_EQ(result.status, QpStatus::kOptimal);
  EXPECT_NEAR(result.x(0), 1.4, 1e-12);
  EXPECT_NEAR(result.x(1), 1.7, 1e-12);
  EXPECT_NEAR(result.multipliers(0), 0.8, 1e-12);
  EXPECT_EQ(result.active_set, std::vector<int>{0});
  EXPECT_NEAR(result.objective, 0.16 + 0.64 - 1.0 - 6.25, 1e-12);  // f − constant 7.25
}

// minimise (x1 − 3)² + (x2 + 1)² on the box [0, 2]²: x* = (2, 0); ∇f = (−2, 2),
// so the upper bound of x1 and the lower bound of x2 carry multiplier 2.
TEST(QpSolverTest, BoxConstrainedCorner) {
  QpProblem problem;
  problem.H = 2.0 * Eigen::Matrix2d::Identity();
  problem.g = Eigen::Vector2d(-6.0, 2.0);
  problem.lb = Eigen::Vector2d::Zero();
  problem.ub = Eigen::Vector2d(2.0, 2.0);
  QpSolver solver(2, 0, 0);
  const QpResult& result = solver.Solve(problem);
  ASSERT_EQ(result.status, QpStatus::kOptimal);
  EXPECT_DOUBLE_EQ(result.x(0), 2.0);
  EXPECT_DOUBLE_EQ(result.x(1), 0.0);
  // numbering: lower bounds at 0, 1; upper bounds at 2, 3
  EXPECT_NEAR(result.multipliers(1), 2.0, 1e-12);
  EXPECT_NEAR(result.multipliers(2), 2.0, 1e-12);
  EXPECT_EQ(result.multipliers(0), 0.0);
  EXPECT_EQ(result.multipliers(3), 0.0);
}

// minimise x1² + x2² subject to x1 + x2 = 1: x* = (½, ½), λ = 1.
TEST(QpSolverTest, EqualityConstrainedMinimumNorm) {
  QpProblem problem;
  problem.H = 2.0 * Eigen::Matrix2d::Identity();
  problem.g = Eigen::Vector2d::Zero();
  problem.A_eq = Eigen::RowVector2d(1.0, 1.0);
  problem.b_eq = Eigen::VectorXd::Ones(1);
  QpSolver solver(2, 1, 0);
  const QpResult& result = solver.Solve(problem);
  ASSERT_EQ(result.status, QpStatus::kOptimal);
  EXPECT_NEAR(result.x(0), 0.5, 1e-14);
  EXPECT_NEAR(result.x(1), 0.5, 1e-14);
  EXPECT_NEAR(result.multipliers(0), 1.0, 1e-14);
  EXPECT_NEAR(result.objective, 0.5, 1e-14);
}

// Unconstrained: x = −H⁻¹ g for a non-diagonal H.
TEST(QpSolverTest, UnconstrainedMinimiser) {
  QpProblem problem;
  problem.H.resize(2, 2);
  problem.H << 4, 1, 1, 3;
  problem.g = Eigen::Vector2d(1.0, 2.0);
  QpSolver solver(2, 0, 0);
  const QpResult& result = solver.Solve(problem);
  ASSERT_EQ(result.status, QpStatus::kOptimal);
  // H⁻¹ = [3 −1; −1 4] / 11
  EXPECT_NEAR(result.x(0), -(3.0 - 2.0) / 11.0, 1e-15);
  EXPECT_NEAR(result.x(1), -(-1.0 + 8.0) / 11.0, 1e-15);
  EXPECT_EQ(result.iterations, 0);
}

// A variable fixed by lb = ub, and a duplicated inequality row (both depend
// linearly on an active constraint once one is added).
TEST(QpSolverTest, FixedVariableAndDuplicateRow) {
  QpProblem problem;
  problem.H = 2.0 * Eigen::Matrix2d::Identity();
  problem.g = Eigen::Vector2d(-2.0, -2.0);  // unconstrained minimum (1, 1)
  problem.A_in.resize(2, 2);
  problem.A_in << -1, 0, -1, 0;  // x1 ≤ 0.5, twice
  problem.b_in = Eigen::Vector2d(-0.5, -0.5);
  problem.lb = Eigen::Vector2d(-kInf, 0.25);
  problem.ub = Eigen::Vector2d(kInf, 0.25);
  QpSolver solver(2, 0, 2);
  const QpResult& result = solver.Solve(problem);
  ASSERT_EQ(result.status, QpStatus::kOptimal);
  EXPECT_NEAR(result.x(0), 0.5, 1e-14);
  EXPECT_DOUBLE_EQ(result.x(1), 0.25);
  // ∂f/∂x1 = 2·0.5 − 2 = −1 = −(λ0 + λ1): the two rows share multiplier 1.
  EXPECT_NEAR(result.multipliers(0) + result.multipliers(1), 1.0, 1e-12);
  EXPECT_GE(result.multipliers(0), 0.0);
  EXPECT_GE(result.multipliers(1), 0.0);
}

TEST(QpSolverTest, ContradictoryRowsAreInfeasible) {
  QpProblem problem;
  problem.H = Eigen::Matrix2d::Identity();
  problem.g = Eigen::Vector2d(1.0, -1.0);
  problem.A_in.resize(2, 2);
  problem.A_in << 1, 1, -1, -1;  // x1 + x2 ≥ 1 and x1 + x2 ≤ 0
  problem.b_in = Eigen::Vector2d(1.0, 0.0);
  QpSolver solver(2, 0, 2);
  const QpResult& result = solver.Solve(problem);
  EXPECT_EQ(result.status, QpStatus::kInfeasible);
  EXPECT_TRUE(result.x.allFinite());
}

TEST(QpSolverTest, RowBeyondBoundsIsInfeasible) {
  QpProblem problem;
  problem.H = Eigen::Matrix2d::Identity();
  problem.g = Eigen::Vector2d::Zero();
  problem.A_in = Eigen::RowVector2d(1.0, 1.0);  // x1 + x2 ≥ 3 on [0, 1]²
  problem.b_in = Eigen::VectorXd::Constant(1, 3.0);
  problem.lb = Eigen::Vector2d::Zero();
  problem.ub = Eigen::Vector2d::Ones();
  QpSolver solver(2, 0, 1);
  const QpResult& result = solver.Solve(problem);
  EXPECT_EQ(result.status, QpStatus::kInfeasible);
  EXPECT_TRUE(result.x.allFinite());
}

TEST(QpSolverTest, InconsistentEqualitiesAreInfeasible) {
  QpProblem problem;
  problem.H = Eigen::Matrix2d::Identity();
  problem.g = Eigen::Vector2d::Zero();
  problem.A_eq.resize(2, 2);
  problem.A_eq << 1, 2, 2, 4;
  problem.b_eq = Eigen::Vector2d(1.0, 3.0);
  QpSolver solver(2, 2, 0);
  const QpResult& result = solver.Solve(problem);
  EXPECT_EQ(result.status, QpStatus::kInfeasible);
  EXPECT_TRUE(result.x.allFinite());
}

TEST(QpSolverTest, ContradictoryControllerRowsAreInfeasible) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    QpProblem problem = qp_instances::BuildProblem(qp_instances::RandomParameters(rng, 0));
    // The second contact row becomes the negation of the first, shifted past its bound.
    const int first = qp_instances::kFirstContactRow;
    problem.A_in.row(first + 1) = -problem.A_in.row(first);
    problem.b_in(first + 1) = -problem.b_in(first) + 1.0;
    QpSolver solver = MakeSolverFor(problem);
    const QpResult& result = solver.Solve(problem);
    EXPECT_EQ(result.status, QpStatus::kInfeasible) << "trial " << trial;
    EXPECT_TRUE(result.x.allFinite());
    EXPECT_TRUE(result.multipliers.allFinite());
  }
}

TEST(QpSolverTest, ControllerRowBeyondTorqueLimitsIsInfeasible) {
  // A contact row asking for more than any torque within ±250 N·m can give: the rows are
  // consistent, the bounds are consistent, together they are not.
  std::mt19937 rng(8);
  for (int trial = 0; trial < 50; ++trial) {
    QpProblem problem = qp_instances::BuildProblem(qp_instances::RandomParameters(rng, 0));
    const int row = qp_instances::kFirstContactRow + trial % kContactRowCount;
    const double reachable = problem.A_in.row(row).head(qp_instances::kTorques).cwiseAbs().sum() *
                             qp_instances::kTorqueLimit;
    problem.b_in(row) = 1.01 * reachable + 1.0;
    QpSolver solver = MakeSolverFor(problem);
    const QpResult& result = solver.Solve(problem);
    EXPECT_EQ(result.status, QpStatus::kInfeasible) << "trial " << trial;
    EXPECT_TRUE(result.x.allFinite());
  }
}

TEST(QpSolverTest, NonFiniteOrMisshapenInputIsInvalid) {
  QpProblem good;
  good.H = Eigen::Matrix2d::Identity();
  good.g = Eigen::Vector2d::Ones();
  good.A_in = Eigen::RowVector2d(1.0, 0.0);
  good.b_in = Eigen::VectorXd::Zero(1);
  QpSolver solver(2, 0, 1);
  ASSERT_EQ(solver.Solve(good).status, QpStatus::kOptimal);

  std::vector<QpProblem> bad(6, good);
  bad[0].g(1) = std::numeric_limits<double>::quiet_NaN();
  bad[1].H(0, 1) = bad[1].H(1, 0) = kInf;
  bad[2].b_in(0) = -kInf;
  bad[3].lb = Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0);
  bad[4].H(1, 1) = -1.0;  // not positive definite
  bad[5].g = Eigen::Vector3d::Ones();
  for (size_t k = 0; k < bad.size(); ++k) {
    const QpResult& result = solver.Solve(bad[k]);
    EXPECT_EQ(result.status, QpStatus::kInvalidInput) << "case " << k;
    EXPECT_TRUE(result.x.allFinite()) << "case " << k;
    EXPECT_TRUE(result.x.isZero()) << "case " << k;
  }
}

// The main statement: on controller-shaped instances the solution satisfies the
// KKT conditions and agrees with ALGLIB's interior-point solver.
TEST(QpSolverTest, ControllerInstancesSatisfyKktAndMatchAlglib) {
  const std::vector<QpProblem> problems = qp_instances::RandomInstances(kInstanceCount, 2016);
  QpSolver without_equalities(kVariables, 0, qp_instances::kInequalities);
  QpSolver with_equalities(kVariables, 2, qp_instances::kInequalities);
  KktErrors worst;
  double worst_x_error = 0.0;
  double worst_objective_error = 0.0;
  int active_barrier_instances = 0;
  int active_contact_instances = 0;
  int loose_x_instances = 0;  // x within 1e-5 but not 1e-6 of the oracle's
  int active_bound_total = 0;
  int equality_instances = 0;
  int max_iterations = 0;
  for (size_t k = 0; k < problems.size(); ++k) {
    const QpProblem& problem = problems[k];
    QpSolver& solver = problem.b_eq.size() > 0 ? with_equalities : without_equalities;
    const QpResult& result = solver.Solve(problem);
    ASSERT_EQ(result.status, QpStatus::kOptimal) << "instance " << k;
    const KktErrors kkt = CheckKkt(problem, result);
    EXPECT_LE(kkt.stationarity, 1e-8) << "instance " << k;
    EXPECT_LE(kkt.primal, 1e-8) << "instance " << k;
    EXPECT_LE(kkt.dual, 1e-8) << "instance " << k;
    EXPECT_LE(kkt.complementarity, 1e-8) << "instance " << k;
    worst.stationarity = std::max(worst.stationarity, kkt.stationarity);
    worst.primal = std::max(worst.primal, kkt.primal);
    worst.dual = std::max(worst.dual, kkt.dual);
    worst.complementarity = std::max(worst.complementarity, kkt.complementarity);
    EXPECT_NEAR(result.objective, Objective(problem, result.x),
                1e-12 * (1.0 + std::abs(result.objective)));

    const OracleSolution oracle = SolveWithAlglib(problem);
    ASSERT_GT(oracle.termination_type, 0) << "instance " << k;
    const double x_scale = std::max(1.0, result.x.cwiseAbs().maxCoeff());
    const double x_error = (result.x - oracle.x).cwiseAbs().maxCoeff() / x_scale;
    const double oracle_objective = Objective(problem, oracle.x);
    const double objective_error =
        std::abs(result.objective - oracle_objective) / std::max(1.0, std::abs(oracle_objective));
    // A strictly convex QP has one minimiser x*, and every feasible y has
    // f(y) − f(x*) ≥ ½‖y − x*‖²_H. So the solver's x must be at least as good as the
    // oracle's, and their distance in the H-norm must be explained by the oracle's
    // excess objective (the interior-point oracle is the less accurate one along
    // directions where H is nearly flat).
    const double rounding = 1e-11 * (1.0 + std::abs(oracle_objective));
    const Eigen::VectorXd difference = result.x - oracle.x;
    const double excess = oracle_objective - result.objective;
    EXPECT_GE(excess, -rounding) << "instance " << k;
    EXPECT_LE(0.5 * difference.dot(problem.H * difference), std::max(excess, 0.0) + rounding)
        << "instance " << k;
    EXPECT_LE(x_error, 1e-5) << "instance " << k;
    EXPECT_LE(objective_error, 1e-8) << "instance " << k;
    if (x_error > 1e-6) ++loose_x_instances;
    worst_x_error = std::max(worst_x_error, x_error);
    worst_objective_error = std::max(worst_objective_error, objective_error);

    for (int id : result.active_set) {
      const int first_barrier =
          static_cast<int>(problem.b_eq.size()) + qp_instances::kFirstBarrierRow;
      if (id >= first_barrier && id < first_barrier + qp_instances::kBarrierRows) {
        ++active_barrier_instances;
        break;
      }
    }
    for (int id : result.active_set) {
      const int first_contact =
          static_cast<int>(problem.b_eq.size()) + qp_instances::kFirstContactRow;
      if (id >= first_contact && id < first_contact + qp_instances::kContactRows) {
        ++active_contact_instances;
        break;
      }
    }
    for (int id : result.active_set) {
      if (id >= problem.b_eq.size() + problem.b_in.size()) ++active_bound_total;
    }
    if (problem.b_eq.size() > 0) ++equality_instances;
    max_iterations = std::max(max_iterations, result.iterations);
  }
  std::printf(
      "worst KKT: stationarity %.2e primal %.2e dual %.2e complementarity %.2e\n"
      "worst vs ALGLIB: x %.2e objective %.2e (x beyond 1e-6: %d instances)\n"
      "instances %zu, with equalities %d, with an active barrier row %d, with an active "
      "contact row %d, mean active bounds %.1f, max iterations %d\n",
      worst.stationarity, worst.primal, worst.dual, worst.complementarity, worst_x_error,
      worst_objective_error, loose_x_instances, problems.size(), equality_instances,
      active_barrier_instances, active_contact_instances,
      static_cast<double>(active_bound_total) / problems.size(), max_iterations);
  // The instances exercise what they claim to.
  EXPECT_GE(active_barrier_instances, kInstanceCount / 5);
  EXPECT_GE(active_contact_instances, kInstanceCount / 5);
  EXPECT_GE(active_bound_total, 3 * kInstanceCount);
  EXPECT_GE(equality_instances, kInstanceCount / 5);
}

TEST(QpSolverTest, WarmStartGivesTheColdSolution) {
  const std::vector<QpProblem> problems = qp_instances::TickSequences(20, 50, 11);
  QpSolver cold = MakeSolverFor(problems.front(), false);
  QpSolver warm = MakeSolverFor(problems.front(), true);
  long cold_iterations = 0;
  long warm_iterations = 0;
  for (size_t k = 0; k < problems.size(); ++k) {
    const QpResult& cold_result = cold.Solve(problems[k]);
    const QpResult& warm_result = warm.Solve(problems[k]);
    ASSERT_EQ(cold_result.status, warm_result.status) << "instance " << k;
    if (cold_result.status != QpStatus::kOptimal) continue;
    const double scale = std::max(1.0, cold_result.x.cwiseAbs().maxCoeff());
    EXPECT_LE((cold_result.x - warm_result.x).cwiseAbs().maxCoeff(), 1e-9 * scale)
        << "instance " << k;
    EXPECT_NEAR(cold_result.objective, warm_result.objective,
                1e-10 * (1.0 + std::abs(cold_result.objective)));
    cold_iterations += cold_result.iterations;
    warm_iterations += warm_result.iterations;
  }
  std::printf("iterations over %zu ticks: cold %ld, warm %ld\n", problems.size(), cold_iterations,
              warm_iterations);
  // Same random instances too: a warm list from an unrelated problem is harmless.
  const std::vector<QpProblem> unrelated = qp_instances::RandomInstances(200, 5);
  for (size_t k = 0; k < unrelated.size(); k += 4) {
    if (unrelated[k].b_eq.size() != 0) continue;
    const Eigen::VectorXd cold_x = cold.Solve(unrelated[k]).x;
    const QpResult& warm_result = warm.Solve(unrelated[k]);
    ASSERT_EQ(warm_result.status, QpStatus::kOptimal);
    EXPECT_LE((cold_x - warm_result.x).cwiseAbs().maxCoeff(),
              1e-9 * std::max(1.0, cold_x.cwiseAbs().maxCoeff()));
  }
}

TEST(QpSolverTest, AllocationCounterSeesEigenAllocations) {
  const long before = HeapAllocations();
  Eigen::VectorXd vector(1000);
  vector.setOnes();
  EXPECT_GT(HeapAllocations(), before);
  EXPECT_EQ(vector.sum(), 1000.0);
}

TEST(QpSolverTest, SolveDoesNotAllocate) {
  const std::vector<QpProblem> problems = qp_instances::RandomInstances(200, 3);
  const std::vector<QpProblem> ticks = qp_instances::TickSequences(2, 50, 4);
  QpSolver cold(kVariables, 0, qp_instances::kInequalities);
  QpSolver warm(kVariables, 0, qp_instances::kInequalities);
  QpSolver equalities(kVariables, 2, qp_instances::kInequalities);
  QpSettings warm_settings;
  warm_settings.warm_start = true;
  warm.set_settings(warm_settings);
  QpProblem invalid = problems.front();
  invalid.g(0) = std::numeric_limits<double>::quiet_NaN();

  const long before = HeapAllocations();
  int solved = 0;
  for (const QpProblem& problem : problems) {
    QpSolver& solver = problem.b_eq.size() > 0 ? equalities : cold;
    solved += solver.Solve(problem).status == QpStatus::kOptimal;
  }
  for (const QpProblem& problem : ticks) solved += warm.Solve(problem).status == QpStatus::kOptimal;
  cold.Solve(invalid);
  const long allocations = HeapAllocations() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(solved, static_cast<int>(problems.size() + ticks.size()));
}

}  // namespace
}  // namespace stonewalk
