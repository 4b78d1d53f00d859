// The HZD gait optimisation as a nonlinear program (docs/method.md §4; Hereid et al., T-RO 2018):
// two domains, ds then ss, of Hermite–Simpson nodes that each carry q, q̇, q̈, u and λ
// (gait/coordinates.h's coordinates), plus each domain's Bézier coefficients α and the
// δp_hip values at its boundaries, and the post-impact velocity and impulses.
//
// Constraints, as blocks of rows over a few variables each:
//  - per node: dynamics M q̈ + H = B u + Jᵀλ and the holonomic constraints: the soles in
//    contact rest flat at their places (stance sole at the origin, the trailing sole of
//    double support at (−L, −W, 0)) at every node but each domain's first, where the
//    previous domain fixes position and velocity and the acceleration level
//    J q̈ + J̇q̇ = 0 holds instead (one level per node: no sole drift, no redundant rows);
//    in single support the swing foot's spring has q̈ = 0 at every node (the stop the
//    unloaded sole hangs on in the simulation, which the gait model lacks);
//    virtual constraints y2^a(q) = b(τ(q), α); |δṗ_hip − vd| ≤ band; swing clearance;
//    contact wrench admissibility (normal force, friction pyramid, CoP, yaw moment);
//  - per interval: Hermite–Simpson defects;
//  - at the first node of each domain: ẏ2 = 0 (so the orbit lies on the zero dynamics);
//  - ds → ss: continuity of q, q̇ and the trailing foot's wrench at zero (the guard);
//  - at the last ss node: swing sole (L, −W, 0) from the stance sole (the guard and the
//    step targets, measured sole to sole) with bounded touchdown velocity; plastic impact
//    with both feet; relabelling to the first ds node, which closes the periodic orbit.
// Bounds: torques, joint ranges and rates, pelvis orientation, waist angles, the pelvis
// position in a band about the guess's pattern, the soles' normal force. Cost: mechanical cost of
// transport ∫ Σ|u_j q̇_j| dt / (m g L) (smoothed), plus an optional small ∫|u|² regulariser and an
// optional penalty on each interval's a_m − (a_0 + a_1)/2 (gait/collocation.h).
//
// Every block is evaluated in physical units; its Jacobian is a forward (or, with
// solver.central_differences, central) difference over the block's own variables only,
// with the sparsity found by probing, and blocks are spread over the worker threads (each
// with its own mjData).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gait/gait_config.h"
#include "gait/gait_outputs.h"
#include "gait/robot_evaluator.h"

namespace stonewalk::gait {

constexpr int kBezierOrder = 7;
constexpr int kBezierCoefficients = kBezierOrder + 1;

// Where one domain's variables sit in the NLP's x.
struct DomainLayout {
  Domain domain = Domain::kDoubleSupport;
  int intervals = 0;
  int nodes = 0;          // 2·intervals + 1
  double duration = 0.0;  // [s]
  int contacts = 0;  // λ rows: 12 in ds (left, right sole), 7 in ss (left sole, swing spring stop)
  int outputs = 0;   // relative degree 2 outputs
  int first_variable = 0;  // node 0's q
  int node_size = 0;       // 3·23 + 15 + contacts
  int alpha = 0;           // α, row-major outputs × kBezierCoefficients
  int phase = 0;           // δp_hip at the domain's start, then at its end

  double interval() const { return duration / intervals; }
  int Node(int k) const { return first_variable + k * node_size; }
  // Offsets inside a node.
  static constexpr int kQ = 0, kQdot = kCoordinates, kQddot = 2 * kCoordinates,
                       kTorque = 3 * kCoordinates;
  static constexpr int kForce = 3 * kCoordinates + 15;
};

// One node of the trajectory in physical units.
struct NodeValues {
  Coordinates q, qdot, qddot;
  Eigen::VectorXd torque, force;
};

class GaitProblem {
 public:
  // `model` comes from LoadGaitModel and must outlive the problem. The initial guess is the
  // config's walking pattern (std::runtime_error where its inverse kinematics cannot reach
  // the step), or `start` clipped into the bounds when given (SetInitialGuess).
  GaitProblem(const mjModel* model, const GaitConfig& config,
              const Eigen::VectorXd* start = nullptr);
  ~GaitProblem();

  int num_variables() const { return static_cast<int>(lower_.size()); }
  int num_constraints() const { return num_rows_; }
  int num_nonzeros() const { return static_cast<int>(jac_rows_.size()); }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& constraint_lower() const { return g_lower_; }
  const Eigen::VectorXd& constraint_upper() const { return g_upper_; }
  const Eigen::VectorXd& scale() const { return scale_; }  // x = scale ⊙ z
  const Eigen::VectorXd& initial_guess() const { return guess_; }
  // Replaces the walking-pattern guess by x, clipped into the variable bounds;
  // std::invalid_argument for a size other than num_variables().
  void SetInitialGuess(const Eigen::VectorXd& x);
  const std::vector<int>& jacobian_rows() const { return jac_rows_; }
  const std::vector<int>& jacobian_cols() const { return jac_cols_; }

  // All in physical units x. The Jacobian is with respect to x (values in the order
  // of jacobian_rows/cols).
  double Objective(const Eigen::VectorXd& x) const;
  Eigen::VectorXd ObjectiveGradient(const Eigen::VectorXd& x) const;
  void Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g);
  void Jacobian(const Eigen::VectorXd& x, Eigen::VectorXd* values);

  // Largest violation of the constraint and variable bounds at x (physical units).
  double MaxViolation(const Eigen::VectorXd& x);
  // The constraint row or variable bound with the largest violation at x, e.g.
  // "ss node 3 dynamics row 5 (...)" or "bound of ss node 4 torque[2] (...)".
  std::string WorstConstraint(const Eigen::VectorXd& x);
  // What variable `index` of x is, e.g. "ds node 2 qdot[7]" or "ss alpha[17]".
  std::string VariableName(int index) const;

  const DomainLayout& layout(Domain domain) const { return domains_[static_cast<int>(domain)]; }
  int impact_velocity() const { return impact_velocity_; }  // q̇⁺ (coordinate rates)
  int impact_impulse() const { return impact_impulse_; }    // Λ (12)
  NodeValues Node(const Eigen::VectorXd& x, Domain domain, int k) const;
  const LegGeometry& leg() const { return leg_; }
  const JointMap& map() const { return map_; }
  double mass() const { return mass_; }
  const GaitConfig& config() const { return config_; }

 private:
  struct Block;
  struct Worker;

  // a_m − (a_0 + a_1)/2 of one Hermite–Simpson interval (gait/collocation.h).
  static Eigen::VectorXd IntervalKink(const Eigen::VectorXd& x, const DomainLayout& d,
                                      int interval);
  void AddDomainVariables(Domain domain, int intervals, double duration);
  void AddBlock(std::string name, std::vector<int> variables, int rows, Eigen::VectorXd lower,
                Eigen::VectorXd upper,
                std::function<void(const double*, double*, RobotEvaluator&)> eval);
  // The constraint blocks (gait_constraints.cc), each appending its rows in this order:
  // per domain, each node's dynamics, outputs and contact rows, then the domain's defects
  // and phase rows; then the ds → ss continuity, touchdown, impact and relabelling.
  void BuildBlocks();
  void AddNodeDynamics(const DomainLayout& d, int k, const std::string& where);
  void AddNodeOutputs(const DomainLayout& d, int k, const std::string& where);
  void AddNodeContact(const DomainLayout& d, int k, const std::string& where);
  void AddIntervalDefects(const DomainLayout& d);
  void AddPhaseNormalisation(const DomainLayout& d);
  void AddDomainContinuity();
  void AddTouchdown();
  void AddImpact();
  void AddRelabelling();
  void BuildGuess();
  void FindSparsity();
  void EvaluateBlock(const Block& block, const Eigen::VectorXd& x, double* out,
                     RobotEvaluator& robot) const;
  void BlockJacobian(const Block& block, const Eigen::VectorXd& x, double* values,
                     RobotEvaluator& robot) const;
  void ForEachBlock(const std::function<void(const Block&, RobotEvaluator&)>& work);

  const mjModel* model_;
  GaitConfig config_;
  JointMap map_;
  LegGeometry leg_;
  double mass_ = 0.0;
  std::vector<DomainLayout> domains_;
  int impact_velocity_ = 0, impact_impulse_ = 0;
  Eigen::VectorXd lower_, upper_, scale_, guess_;
  std::vector<double> lower_list_, upper_list_, scale_list_;
  int num_rows_ = 0;
  Eigen::VectorXd g_lower_, g_upper_;
  std::vector<double> g_lower_list_, g_upper_list_;
  std::vector<std::unique_ptr<Block>> blocks_;
  std::vector<std::unique_ptr<RobotEvaluator>> workers_;
  std::vector<int> jac_rows_, jac_cols_;
};

}  // namespace stonewalk::gait
