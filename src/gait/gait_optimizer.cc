#include "gait/gait_optimizer.h"

#include <IpIpoptApplication.hpp>
#include <IpIpoptCalculatedQuantities.hpp>
#include <IpTNLP.hpp>
#include <chrono>
#include <cmath>

#include "gait/gait_problem.h"
#include "gait/impact.h"
#include "gait_files/gait_file.h"
#include "model/model.h"

namespace stonewalk::gait {
namespace {

using Clock = std::chrono::steady_clock;
using Vec = Eigen::VectorXd;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// IPOPT sees the scaled variables z = x / scale.
class GaitTnlp : public Ipopt::TNLP {
 public:
  GaitTnlp(GaitProblem* problem, std::function<bool(const IterationInfo&)> progress,
           Clock::time_point start, double max_wall_time, const WarmStart* warm_start)
      : problem_(problem),
        progress_(std::move(progress)),
        start_(start),
        max_wall_time_(max_wall_time),
        warm_start_(warm_start) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = problem_->num_variables();
    m = problem_->num_constraints();
    nnz_jac = problem_->num_nonzeros();
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    const Vec& s = problem_->scale();
    for (Ipopt::Index i = 0; i < n; ++i) {
      xl[i] = Finite(problem_->lower()[i] / s[i]);
      xu[i] = Finite(problem_->upper()[i] / s[i]);
    }
    for (Ipopt::Index i = 0; i < m; ++i) {
      gl[i] = Finite(problem_->constraint_lower()[i]);
      gu[i] = Finite(problem_->constraint_upper()[i]);
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_lower, Ipopt::Number* z_upper, Ipopt::Index m,
                          bool init_lambda, Ipopt::Number* lambda) override {
    Eigen::Map<Vec>(x, n) = problem_->initial_guess().cwiseQuotient(problem_->scale());
    if (init_z) {
      if (!warm_start_ || warm_start_->bound_lower_multipliers.size() != n ||
          warm_start_->bound_upper_multipliers.size() != n) {
        return false;
      }
      Eigen::Map<Vec>(z_lower, n) = warm_start_->bound_lower_multipliers;
      Eigen::Map<Vec>(z_upper, n) = warm_start_->bound_upper_multipliers;
    }
    if (init_lambda) {
      if (!warm_start_ || warm_start_->constraint_multipliers.size() != m) return false;
      Eigen::Map<Vec>(lambda, m) = warm_start_->constraint_multipliers;
    }
    return true;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* z, bool, Ipopt::Number& f) override {
    f = problem_->Objective(Physical(n, z));
    return std::isfinite(f);
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* z, bool, Ipopt::Number* grad) override {
    Eigen::Map<Vec>(grad, n) =
        problem_->ObjectiveGradient(Physical(n, z)).cwiseProduct(problem_->scale());
    return true;
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* z, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    Vec values;
    problem_->Constraints(Physical(n, z), &values);
    Eigen::Map<Vec>(g, m) = values;
    return values.allFinite();
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* z, bool, Ipopt::Index, Ipopt::Index nele,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (!values) {
      for (Ipopt::Index i = 0; i < nele; ++i) {
        rows[i] = problem_->jacobian_rows()[static_cast<size_t>(i)];
        cols[i] = problem_->jacobian_cols()[static_cast<size_t>(i)];
      }
      return true;
    }
    Vec jac;
    problem_->Jacobian(Physical(n, z), &jac);
    const Vec& s = problem_->scale();
    for (Ipopt::Index i = 0; i < nele; ++i)
      values[i] = jac[i] * s[problem_->jacobian_cols()[static_cast<size_t>(i)]];
    return jac.allFinite();
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities* cq) override {
    iterations_ = iter;
    // inf_pr is measured on IPOPT's internally scaled constraints; report the largest
    // violation of our own constraints instead (the restoration phase has no such value).
    const double infeasibility = mode == Ipopt::RegularMode && cq != nullptr
                                     ? cq->unscaled_curr_nlp_constraint_violation(Ipopt::NORM_MAX)
                                     : inf_pr;
    const double elapsed = Seconds(start_);
    // IPOPT 3.11 has only a CPU-time limit; the config's limit is on wall time.
    if (elapsed > max_wall_time_) {
      wall_time_exceeded_ = true;
      return false;
    }
    return !progress_ || progress_({iter, obj, infeasibility, inf_du, elapsed});
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* z,
                         const Ipopt::Number* z_lower, const Ipopt::Number* z_upper, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution_ = Physical(n, z);
    bound_lower_multipliers_ = Eigen::Map<const Vec>(z_lower, n);
    bound_upper_multipliers_ = Eigen::Map<const Vec>(z_upper, n);
    constraint_multipliers_ = Eigen::Map<const Vec>(lambda, m);
    objective_ = obj;
  }

  const Vec& bound_lower_multipliers() const { return bound_lower_multipliers_; }
  const Vec& bound_upper_multipliers() const { return bound_upper_multipliers_; }
  const Vec& constraint_multipliers() const { return constraint_multipliers_; }

  const Vec& solution() const { return solution_; }
  double objective() const { return objective_; }
  int iterations() const { return iterations_; }
  bool wall_time_exceeded() const { return wall_time_exceeded_; }

 private:
  static double Finite(double v) { return std::isfinite(v) ? v : (v > 0 ? 2e19 : -2e19); }
  Vec Physical(Ipopt::Index n, const Ipopt::Number* z) const {
    return Eigen::Map<const Vec>(z, n).cwiseProduct(problem_->scale());
  }

  GaitProblem* problem_;
  std::function<bool(const IterationInfo&)> progress_;
  Clock::time_point start_;
  double max_wall_time_;
  bool wall_time_exceeded_ = false;
  const WarmStart* warm_start_;
  Vec solution_, bound_lower_multipliers_, bound_upper_multipliers_, constraint_multipliers_;
  double objective_ = 0.0;
  int iterations_ = 0;
};

}  // namespace

nlohmann::json SettingsJson(const GaitConfig& c) {
  nlohmann::json settings = {{"model", c.model},
                             {"target",
                              {{"speed", c.target.speed},
                               {"step_length", c.target.step_length},
                               {"step_width", c.target.step_width}}},
                             {"domains",
                              {{"ds_duration", c.domains.ds_duration},
                               {"ds_intervals", c.domains.ds_intervals},
                               {"ss_intervals", c.domains.ss_intervals}}},
                             {"bounds",
                              {{"torque", c.bounds.torque},
                               {"friction", c.bounds.friction},
                               {"cop_margin", c.bounds.cop_margin},
                               {"yaw_moment", c.bounds.yaw_moment},
                               {"min_normal_force", c.bounds.min_normal_force},
                               {"torso_angle", c.bounds.torso_angle},
                               {"impact_velocity_down", c.bounds.impact_velocity_down},
                               {"impact_velocity_tangential", c.bounds.impact_velocity_tangential},
                               {"swing_clearance", c.bounds.swing_clearance},
                               {"hip_velocity_band", c.bounds.hip_velocity_band}}},
                             {"cost",
                              {{"power_smoothing", c.cost.power_smoothing},
                               {"torque_regularisation", c.cost.torque_regularisation}}},
                             {"guess",
                              {{"pelvis_height", c.guess.pelvis_height},
                               {"pelvis_offset", c.guess.pelvis_offset},
                               {"lateral_sway", c.guess.lateral_sway},
                               {"swing_height", c.guess.swing_height}}},
                             {"solver",
                              {{"max_iterations", c.solver.max_iterations},
                               {"tolerance", c.solver.tolerance},
                               {"constraint_tolerance", c.solver.constraint_tolerance},
                               {"max_wall_time", c.solver.max_wall_time},
                               {"threads", c.solver.threads},
                               {"fd_step", c.solver.fd_step},
                               {"central_differences", c.solver.central_differences},
                               {"lbfgs_history", c.solver.lbfgs_history},
                               {"hessian", "limited-memory"},
                               {"bound_relax_factor", 0.0},
                               {"linear_solver", "mumps"},
                               {"mumps_mem_percent", 100},
                               {"collocation", "Hermite-Simpson (separated)"},
                               {"jacobian", "finite differences per block, probed sparsity"}}}};
  // The ordinary-walk bounds appear only when set, so a file made without them keeps
  // the settings it had before they existed.
  const BoundSettings off;
  const struct {
    const char* key;
    double value, unset;
  } optional[] = {{"pelvis_yaw", c.bounds.pelvis_yaw, off.pelvis_yaw},
                  {"pelvis_pitch", c.bounds.pelvis_pitch, off.pelvis_pitch},
                  {"waist_angle", c.bounds.waist_angle, off.waist_angle},
                  {"pelvis_forward_band", c.bounds.pelvis_forward_band, off.pelvis_forward_band},
                  {"pelvis_lateral_band", c.bounds.pelvis_lateral_band, off.pelvis_lateral_band},
                  {"max_normal_force", c.bounds.max_normal_force, off.max_normal_force},
                  {"joint_rate", c.bounds.joint_rate, off.joint_rate},
                  {"pelvis_vertical_rate", c.bounds.pelvis_vertical_rate, off.pelvis_vertical_rate},
                  {"pelvis_height_max", c.bounds.pelvis_height_max, off.pelvis_height_max},
                  {"pelvis_height_min", c.bounds.pelvis_height_min, off.pelvis_height_min}};
  for (const auto& bound : optional) {
    if (bound.value != bound.unset) settings["bounds"][bound.key] = bound.value;
  }
  if (c.cost.acceleration_smoothing > 0.0)
    settings["cost"]["acceleration_smoothing"] = c.cost.acceleration_smoothing;
  return settings;
}

namespace {

// The gait file of the solution x (gait_files/gait_file.h writes it).
nlohmann::json GaitJson(GaitProblem& problem, const Vec& x, const mjModel* model) {
  const GaitConfig& config = problem.config();
  const JointMap& map = problem.map();
  RobotEvaluator robot(model);
  GaitRecord gait;
  double t0 = 0.0;
  for (Domain domain : {Domain::kDoubleSupport, Domain::kSingleSupport}) {
    const DomainLayout& d = problem.layout(domain);
    GaitDomainRecord& out = gait.domains[static_cast<size_t>(domain)];
    out.duration = d.duration;
    for (int i = 0; i < d.outputs; ++i) {
      out.alpha.push_back(x.segment(d.alpha + i * kBezierCoefficients, kBezierCoefficients));
      out.outputs.push_back(OutputName(i));
    }
    out.hip_start = x[d.phase];
    out.hip_end = x[d.phase + 1];
    for (int k = 0; k < d.nodes; ++k) {
      const NodeValues v = problem.Node(x, domain, k);
      out.t.push_back(t0 + 0.5 * k * d.interval());
      out.qpos.push_back(ToQpos(map, v.q));
      out.qvel.push_back(ToQvel(map, v.q, v.qdot));
      out.ctrl.push_back(v.torque);
      const int sole_rows = domain == Domain::kDoubleSupport ? 12 : 6;
      out.wrench.push_back(v.force.head(sole_rows));
      if (v.force.size() > sole_rows) out.swing_spring_stop_force.push_back(v.force[sole_rows]);
      gait.max_abs_torque = std::max(gait.max_abs_torque, v.torque.cwiseAbs().maxCoeff());
    }
    t0 += d.duration;
  }
  const DomainLayout& ds = problem.layout(Domain::kDoubleSupport);
  const DomainLayout& ss = problem.layout(Domain::kSingleSupport);
  const NodeValues start = problem.Node(x, Domain::kDoubleSupport, 0);
  const NodeValues pre = problem.Node(x, Domain::kSingleSupport, ss.nodes - 1);
  const Coordinates plus = x.segment<kCoordinates>(problem.impact_velocity());
  const RobotState& s = robot.Evaluate(pre.q.data(), pre.qdot.data());
  const Eigen::Vector3d stance = s.left_sole.position, landed = s.right_sole.position;
  const LegGeometry& leg = problem.leg();
  gait.vd = config.target.speed;
  gait.legs = {leg.ankle, leg.calf, leg.thigh};
  gait.step_time = ds.duration + ss.duration;
  gait.fixed_point_qpos = ToQpos(map, start.q);
  gait.fixed_point_qvel = ToQvel(map, start.q, start.qdot);
  gait.pre_impact_qpos = ToQpos(map, pre.q);
  gait.pre_impact_qvel = ToQvel(map, pre.q, pre.qdot);
  gait.post_impact_qvel = ToQvel(map, pre.q, plus);
  gait.impact_impulse = x.segment(problem.impact_impulse(), 12);
  gait.step_length = landed.x() - stance.x();
  gait.step_width = stance.y() - landed.y();
  gait.speed = gait.step_length / gait.step_time;
  gait.cost_of_transport = problem.Objective(x);
  gait.optimizer_settings = SettingsJson(config);
  return GaitFileJson(gait);
}

}  // namespace

std::string IpoptStatusName(int status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    default:
      return "IPOPT_status_" + std::to_string(status);
  }
}

GaitResult OptimizeGait(const GaitConfig& config,
                        const std::function<bool(const IterationInfo&)>& progress,
                        const WarmStart* warm_start) {
  const Clock::time_point start = Clock::now();
  const ModelPtr model = LoadGaitModel(config.model.empty() ? DefaultModelPath() : config.model);
  // A warm start without a prediction never builds the walking pattern (whose inverse
  // kinematics may not reach the step).
  const bool plain_warm_start = warm_start && !warm_start->solved_config;
  GaitProblem problem(model.get(), config, plain_warm_start ? &warm_start->x : nullptr);
  if (warm_start && warm_start->solved_config) {
    const GaitProblem solved(model.get(), *warm_start->solved_config);
    problem.SetInitialGuess(warm_start->x + problem.initial_guess() - solved.initial_guess());
  }
  Ipopt::SmartPtr<GaitTnlp> nlp =
      new GaitTnlp(&problem, progress, start, config.solver.max_wall_time, warm_start);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto& options = *app->Options();
  options.SetIntegerValue("print_level", 0);
  options.SetStringValue("sb", "yes");
  options.SetStringValue("hessian_approximation", "limited-memory");
  options.SetStringValue("mu_strategy", "adaptive");
  options.SetStringValue("linear_solver", "mumps");
  // IPOPT gives MUMPS 1000 % more workspace than MUMPS estimates, and that workspace is
  // allocated, and faulted in by the kernel, at every factorisation. 100 % suffices here
  // (IPOPT doubles it when MUMPS reports too little): over the first 80 iterations the
  // kernel time falls from 2.3-2.9 s to 0.3-0.5 s, through the same iterates; the user
  // time varies more than that from run to run on the shared machine (15.7-21.4 s).
  options.SetIntegerValue("mumps_mem_percent", 100);
  // IPOPT 3.11 relaxes every bound by bound_relax_factor (1e-8, relative) before solving,
  // so a variable at its bound converges just outside it: moving the final point back
  // inside (honor_original_bounds) left a 4.5e-4 N residual in the stiff foot spring's
  // dynamics row, keeping it left a motor torque 2.3e-6 N·m above its 250 N·m limit
  // (1e-8 of its scaled bound, 5, times its scale, 50). Solve with the bounds as given;
  // the final point is then the one IPOPT checked.
  options.SetNumericValue("bound_relax_factor", 0.0);
  options.SetIntegerValue("max_iter", config.solver.max_iterations);
  options.SetNumericValue("tol", config.solver.tolerance);
  options.SetNumericValue("constr_viol_tol", config.solver.constraint_tolerance);
  options.SetIntegerValue("limited_memory_max_history", config.solver.lbfgs_history);
  if (warm_start) {
    options.SetNumericValue("mu_init", warm_start->barrier);
    if (warm_start->constraint_multipliers.size() > 0) {
      // Start from the neighbour's primal-dual point, pushed only slightly off its bounds.
      options.SetStringValue("warm_start_init_point", "yes");
      options.SetNumericValue("warm_start_bound_push", 1e-6);
      options.SetNumericValue("warm_start_bound_frac", 1e-6);
      options.SetNumericValue("warm_start_slack_bound_push", 1e-6);
      options.SetNumericValue("warm_start_slack_bound_frac", 1e-6);
      options.SetNumericValue("warm_start_mult_bound_push", 1e-6);
    }
  }
  GaitResult result;
  Ipopt::ApplicationReturnStatus status = app->Initialize();
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(nlp);
  result.status_code = static_cast<int>(status);
  result.status = IpoptStatusName(result.status_code);
  result.converged = status == Ipopt::Solve_Succeeded;
  result.wall_time_exceeded = nlp->wall_time_exceeded();
  result.iterations = nlp->iterations();
  const Vec& x = nlp->solution().size() ? nlp->solution() : problem.initial_guess();
  result.objective = problem.Objective(x);
  result.constraint_violation = problem.MaxViolation(x);
  result.worst_constraint = problem.WorstConstraint(x);
  result.wall_time = Seconds(start);
  result.solution = x;
  result.bound_lower_multipliers = nlp->bound_lower_multipliers();
  result.bound_upper_multipliers = nlp->bound_upper_multipliers();
  result.constraint_multipliers = nlp->constraint_multipliers();
  result.gait = GaitJson(problem, x, model.get());
  result.gait["optimizer"]["result"] = {{"status", result.status},
                                        {"iterations", result.iterations},
                                        {"objective", result.objective},
                                        {"constraint_violation", result.constraint_violation},
                                        {"wall_time_s", result.wall_time},
                                        {"variables", problem.num_variables()},
                                        {"constraints", problem.num_constraints()},
                                        {"jacobian_nonzeros", problem.num_nonzeros()}};
  return result;
}

}  // namespace stonewalk::gait
