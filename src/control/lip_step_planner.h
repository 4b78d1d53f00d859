// Step planning with the linear inverted pendulum (LIP): the centre of mass at constant
// height z0 above the ground obeys c̈ = ω²(c − z) in each horizontal axis, ω = √(g/z0),
// z the centre of pressure (ZMP). Its divergent component ξ = c + ċ/ω obeys
// ξ̇ = ω(ξ − z); ξ alone decides whether the robot falls, c follows ξ by itself.
//
// A step is a single support of duration T with the ZMP held at the stance sole centre
// plus an offset u, then a double support of duration T_ds with the ZMP moving linearly
// from there to the next foothold. Per step the planner picks u (one per axis, inside
// the sole) so that ξ at the end of the double support lands where the nominal
// periodic gait would have it relative to the new stance foot: a one-step
// divergent-component controller. The walking controller (sim/walking_controller.h)
// turns the planned centre-of-mass path into joint references by inverse kinematics.
//
// This is not the paper's HZD gait (which comes from `stonewalk gait optimize`); it
// is the reference the controller tracks until it tracks that gait (docs/status.md).
// Pure Eigen: no MuJoCo.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace stonewalk {

struct LipGait {
  double com_height = 0.95;               // z0 [m]
  double single_support = 0.51;           // T [s]
  double double_support = 0.10;           // T_ds [s]
  double step_length = 0.366;             // nominal, between consecutive sole centres [m]
  double step_width = 0.233;              // nominal [m]
  double gravity = 9.81;                  // [m/s²]
  Eigen::Vector2d zmp_limit{0.08, 0.03};  // |u| bound along x and y (sole frame ≈ world) [m]

  double omega() const;
};

// Centre-of-mass state in one horizontal plane (x, y), relative to a chosen origin.
struct ComState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
};

// ξ − p of the periodic gait that repeats `step` (the next foothold − p, y mirrored on
// every other step) at the start of single support, relative to the stance sole centre
// p. Derived in lip_step_planner.cc.
Eigen::Vector2d NominalDcmOffset(const LipGait& gait, const Eigen::Vector2d& step,
                                 const Eigen::Vector2d& dcm_bias = Eigen::Vector2d::Zero());

// The nominal step (gait.step_length, ±gait.step_width) that follows a step to `foothold`
// (relative to the stance sole): to the other side.
Eigen::Vector2d NominalNextStep(const LipGait& gait, const Eigen::Vector2d& foothold);

// The single-support ZMP offset u (clamped to ±zmp_limit) that brings ξ at the end of
// the step's double support to the nominal offset of the next step, for the current
// state (relative to the stance sole centre) and the next foothold (relative to it).
// `dcm_bias`: what else moves ξ at the end of single support (e.g. the swing leg's
// angular momentum, see PropagateLipThrough), added to the prediction.
Eigen::Vector2d PlanZmpOffset(const LipGait& gait, const ComState& start,
                              const Eigen::Vector2d& foothold,
                              const Eigen::Vector2d& dcm_bias = Eigen::Vector2d::Zero());

// Step-timing adaptation: the single-support durations PlanStep may choose between. The
// footholds are fixed by the stones, so beyond the sole's ZMP range the only other lever
// on ξ at touchdown is when the touchdown happens (e^{ωT} in the prediction).
struct StepTiming {
  double shortest = 0.51;  // [s]; equal bounds: the nominal duration only
  double longest = 0.51;   // [s]
  int candidates = 1;      // durations tried, evenly spaced over [shortest, longest]
  // Cost of leaving the nominal duration [m²/s²]: the step picks the T minimising
  // |ξ_end − ξ_nominal|² + weight·(T − T_nominal)², so T moves only once u saturates.
  double weight = 0.04;
};

// Candidate i of `candidates` durations evenly spaced over [shortest, longest]; with one
// candidate, `shortest`. PlanStep's single-support durations and the walking controller's
// double-support ones are both searched over this grid.
double CandidateDuration(double shortest, double longest, int candidates, int i);

struct StepPlan {
  Eigen::Vector2d zmp_offset = Eigen::Vector2d::Zero();  // u, inside ±zmp_limit
  double single_support = 0.0;                           // T [s]
};

// PlanZmpOffset over each candidate duration T (gait.single_support is the nominal
// one): the T and its clamped u whose predicted ξ at the end of the double support is
// closest to the nominal next step's, with the timing cost above.
// `next_step` (from the foothold to the one after) and `next_bias` set the next step's
// NominalDcmOffset.
StepPlan PlanStep(const LipGait& gait, const ComState& start, const Eigen::Vector2d& foothold,
                  const Eigen::Vector2d& dcm_bias, const StepTiming& timing,
                  const Eigen::Vector2d& next_step,
                  const Eigen::Vector2d& next_bias = Eigen::Vector2d::Zero());

// ξ − f at the end of the step's double support (f = foothold, both relative to the
// stance sole centre, like `start`) for single-support ZMP offset u and an extra shift
// `dcm_bias` of ξ at the end of single support: the prediction PlanZmpOffset inverts.
Eigen::Vector2d PredictStepEndDcm(const LipGait& gait, const ComState& start,
                                  const Eigen::Vector2d& foothold, const Eigen::Vector2d& u,
                                  const Eigen::Vector2d& dcm_bias = Eigen::Vector2d::Zero());

// The ξ − p at lift-off for which PlanZmpOffset gives u = 0: where gait initiation
// should bring the divergent component before the first step toward `foothold`.
Eigen::Vector2d LiftoffDcmOffset(const LipGait& gait, const Eigen::Vector2d& foothold);

// Gait initiation from standing, in double support: the ZMP runs from `start.position`
// to a via point z1 in `first` seconds, then from z1 to the stance sole centre (the
// origin) in `second` seconds. Returns the z1 that brings ξ to `dcm_goal` at the end
// (the ZMP first moves away from where ξ must go, since ξ diverges from it).
Eigen::Vector2d PlanInitiationZmp(const LipGait& gait, const ComState& start, double first,
                                  double second, const Eigen::Vector2d& dcm_goal);

// The LIP state after `t` seconds from `start` with the ZMP moving linearly from
// `zmp_start` at rate `zmp_rate` [m/s] (rate 0: a fixed ZMP). Exact solution.
ComState PropagateLip(const LipGait& gait, const ComState& start, const Eigen::Vector2d& zmp_start,
                      const Eigen::Vector2d& zmp_rate, double t);

// The states at times i·dt, i = 0..zmp.size()−1, from `start` at time 0 with the ZMP
// linear between zmp[i] and zmp[i+1]. Exact. zmp.size() ≥ 1.
std::vector<ComState> PropagateLipThrough(const LipGait& gait, const ComState& start,
                                          const std::vector<Eigen::Vector2d>& zmp, double dt);
// The same states into *states (resized to zmp.size(); no heap allocation when it has
// that size already).
void PropagateLipThrough(const LipGait& gait, const ComState& start,
                         const std::vector<Eigen::Vector2d>& zmp, double dt,
                         std::vector<ComState>* states);

// The ZMP shift a centroidal angular-momentum rate L̇ [N·m] causes: the ground must supply
// that moment about the centre of mass, so the ZMP moves by (−L̇_y, L̇_x)/(m g).
Eigen::Vector2d AngularMomentumZmpShift(const Eigen::Vector3d& angular_momentum_rate, double mass,
                                        double gravity);

// The ZMP that makes the divergent component's error from its plan decay at `rate` k
// [1/s]: ξ̇ = ω(ξ − z), so z = z_plan + (1 + k/ω)(ξ − ξ_plan).
Eigen::Vector2d DcmFeedbackZmp(const Eigen::Vector2d& planned_zmp, const Eigen::Vector2d& measured,
                               const Eigen::Vector2d& planned, double rate, double omega);

}  // namespace stonewalk
