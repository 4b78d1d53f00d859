// `stonewalk gait optimize`: builds the GaitProblem (gait/gait_problem.h) from a config,
// solves it with IPOPT (sparse Jacobian from the problem, limited-memory Hessian) and
// turns the solution into the gait file: vd, the Bézier coefficients of every output of
// both domains, the domain durations, δp_hip at the domain boundaries, the fixed point
// of the step-to-step map, the nodes, and the optimiser's settings and result.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "gait/gait_config.h"

namespace stonewalk::gait {

// One IPOPT iteration, for progress reports.
struct IterationInfo {
  int iteration = 0;
  double objective = 0.0;
  double infeasibility = 0.0;       // largest violation of the gait constraints (unscaled)
  double dual_infeasibility = 0.0;  // inf_du
  double elapsed = 0.0;             // wall time since the solve began [s]
};

struct GaitResult {
  bool converged = false;  // IPOPT Solve_Succeeded
  int status_code = 0;     // IPOPT's ApplicationReturnStatus
  std::string status;      // its name, e.g. "Solve_Succeeded"
  int iterations = 0;
  double objective = 0.0;
  double constraint_violation = 0.0;  // largest bound or constraint violation, SI units
  double wall_time = 0.0;             // [s], problem set-up included
  std::string worst_constraint;       // the most violated constraint row, for diagnosis
  bool wall_time_exceeded = false;    // stopped at solver.max_wall_time (User_Requested_Stop)
  nlohmann::json gait;                // the gait file
  Eigen::VectorXd solution;  // the NLP's final x (physical units), to warm-start a neighbour
  // IPOPT's final multipliers (of its scaled problem): bounds below, above, constraints.
  Eigen::VectorXd bound_lower_multipliers, bound_upper_multipliers, constraint_multipliers;
};

// A starting point for the solve other than the config's walking pattern: the x of an
// earlier solution of a problem with the same layout (same intervals), e.g. a
// neighbouring gait of the library (continuation).
struct WarmStart {
  Eigen::VectorXd x;
  // The earlier solution's multipliers (GaitResult's); empty: IPOPT's own start for them.
  // With them IPOPT starts from the primal-dual point (warm_start_init_point).
  Eigen::VectorXd bound_lower_multipliers, bound_upper_multipliers, constraint_multipliers;
  double barrier = 1e-3;  // IPOPT mu_init: the start is near-optimal, so a small barrier
  // The config x solved. When set, the start is predicted:
  // x plus the change of the walking pattern from that config's target to this one's,
  // which moves the feet, pelvis and outputs toward the new step before IPOPT starts.
  std::optional<GaitConfig> solved_config;
};

// Solves the gait optimisation. `progress` (may be empty) sees every iteration; returning
// false stops IPOPT (User_Requested_Stop), e.g. on SIGINT/SIGTERM. The solve also stops,
// with wall_time_exceeded, at the first iteration that ends after solver.max_wall_time
// seconds of wall time since the call (problem set-up included).
// With `warm_start`, IPOPT starts from its x (clipped into the bounds) instead of the pattern;
// std::invalid_argument if its size is not the problem's.
GaitResult OptimizeGait(const GaitConfig& config,
                        const std::function<bool(const IterationInfo&)>& progress,
                        const WarmStart* warm_start = nullptr);

// The settings a gait file records under optimizer.settings.
nlohmann::json SettingsJson(const GaitConfig& config);

// The IPOPT return status names (Solve_Succeeded, Infeasible_Problem_Detected, ...).
std::string IpoptStatusName(int status);

}  // namespace stonewalk::gait
