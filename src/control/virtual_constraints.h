// Virtual constraints of the HZD controller (paper §II-C, docs/method.md §2): DURUS's output set
// for double support (9 relative-degree-2 outputs) and single support (14), the
// relative-degree-1 linearised hip velocity y1 = δṗ_hip − vd, the phase τ, the 7th-order
// Bézier desired outputs of eq. (3), and the output dynamics η = (y1, y2, ẏ2) with
// μ = A u + L²f (eqs. (4)–(5)) that the CLF of eqs. (7)–(10) is built on.
//
// Outputs are written for a left stance foot; a right stance foot is handled by
// relabelling (mirroring through y = 0): the legs swap and every roll and yaw
// coordinate changes sign, so one Bézier design serves both feet. Apart from the three
// swing-foot orientation outputs the outputs are linear in the joint angles, so their
// Jacobians are constant and their J̇q̇ is zero. Pure Eigen: no MuJoCo.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "control/bezier.h"
#include "control/constrained_dynamics.h"
#include "core/robot_state.h"
#include "model/joint_map.h"

namespace stonewalk {

// Row order of the relative-degree-2 outputs (docs/method.md §2). Double support uses the
// first 9 rows, single support all 14.
enum OutputRow : int {
  kStanceKnee,        // θsk
  kStanceTorsoPitch,  // −θsa − θsk − θsh
  kStanceAnkleRoll,   // φsa
  kStanceTorsoRoll,   // −φsa − φsh
  kStanceHipYaw,      // ψsh
  kWaistRollOutput,
  kWaistPitchOutput,
  kWaistYawOutput,
  kSwingKnee,       // θnsk
  kSwingSlope,      // −θsa − θsk − θsh + Lc/(Lc+Lt)·θnsk + θnsh
  kSwingLegRoll,    // φsh − φnsh
  kSwingFootRoll,   // sole inner − outer height, per metre of separation
  kSwingFootPitch,  // sole toe − heel height, per metre of separation
  kSwingFootYaw,    // sole toe − heel lateral offset (world y), per metre
  kOutputRowCount
};

constexpr int kLinearOutputRows = kSwingFootRoll;  // rows 0..10 are linear in q
constexpr int OutputCount(Domain domain) {
  return domain == Domain::kDoubleSupport ? 9 : kOutputRowCount;
}

// Segment lengths of δp_hip = La·θsa + (La+Lc)·θsk + (La+Lc+Lt)·θsh (docs/method.md §2) and of
// the swing slope; defaults are the model's (models/durus/durus.xml).
struct LegLengths {
  double ankle = 0.10;  // La: ankle pitch axis to sole [m]
  double calf = 0.44;   // Lc: knee to ankle [m]
  double thigh = 0.44;  // Lt: hip to knee [m]
};

// δp_hip = La·θa + (La+Lc)·θk + (La+Lc+Lt)·θh (docs/method.md §2) from the stance leg's ankle,
// knee and hip pitch; of their rates it is δṗ_hip.
double LinearHipPosition(const LegLengths& legs, double ankle_pitch, double knee_pitch,
                         double hip_pitch);

// The actual outputs ya(q) with ẏa = J q̇ and ÿa = J q̈ + J̇q̇, and δp_hip(q), the
// forward position of the hip over the stance sole in the pelvis frame, linearised
// (its J̇q̇ is zero). Rows beyond `count` are unused.
struct ActualOutputs {
  ActualOutputs() = default;
  explicit ActualOutputs(int nv);

  int count = 0;
  Eigen::Matrix<double, kOutputRowCount, 1> value;
  Eigen::Matrix<double, kOutputRowCount, Eigen::Dynamic> jacobian;  // rows × nv
  Eigen::Matrix<double, kOutputRowCount, 1> jdot_qdot;
  double hip_position = 0.0;        // δp_hip [m]
  Eigen::RowVectorXd hip_jacobian;  // ∂δp_hip/∂q over qvel, 1 × nv
};

class VirtualConstraints {
 public:
  explicit VirtualConstraints(const JointMap& map, const LegLengths& legs = LegLengths());

  ActualOutputs MakeOutputs() const { return ActualOutputs(map_.nv); }

  // Fills *out for `domain` with `stance` on the ground. Uses state.qpos and the swing
  // sole's rotation, Jacobian and J̇q̇; no heap allocation.
  void Evaluate(const RobotState& state, Domain domain, Foot stance, ActualOutputs* out) const;

  const JointMap& joint_map() const { return map_; }

 private:
  JointMap map_;
  // Per stance side, coefficients of the linear rows on the 17 joint angles, with the
  // relabelling signs already applied.
  std::array<Eigen::Matrix<double, kLinearOutputRows, kJointCount>, 2> linear_;
  std::array<Eigen::Matrix<double, 1, kJointCount>, 2> hip_;
};

// How τ advances: from the hip position (the paper's state-based τ(q)), or from the time
// spent in the domain (for motions where the hip does not progress, such as standing and
// shifting weight).
enum class PhaseSource { kHipPosition, kTime };

// One domain of a gait, in the left-stance frame.
// One row of up to 8 Bézier coefficients (7th order), stored inline: empty or full, it
// is copied without touching the heap.
using BezierRow = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, 8>;

struct DomainReference {
  Eigen::MatrixXd alpha;   // OutputCount(domain) × 8 Bézier coefficients (7th order)
  double hip_start = 0.0;  // δp_hip(q⁺), where τ = 0 [m]
  double hip_end = 0.1;    // δp_hip(q⁻), where τ = 1 [m]
  double duration = 0.3;   // nominal time in the domain [s]; sets τ for PhaseSource::kTime
  // How far past τ = 1 the desired outputs go on along the curves' end tangents before
  // they hold (a swing whose touchdown comes late keeps descending); 0: they hold at 1.
  // δp_hip^d holds at τ = 1 either way.
  double overrun = 0.0;
  // PhaseSource::kHipPosition only: how far below τ = 0 (the hip still behind hip_start)
  // the desired outputs go back along the curves' start tangents, with their rates
  // b′(0)·τ̇; beyond, or 0, they hold at τ = 0 at rest. Holding makes the desired rates
  // jump by b′(0)·τ̇ when the hip reaches hip_start: after an early lift-off that jump
  // in the swing outputs' rates spiked V from 0.1 to 90 in 10 ms (docs/status.md).
  double underrun = 0.0;
  // PhaseSource::kTime only, optional: 8 Bézier coefficients of δp_hip^d(τ). Empty: the
  // smoothstep from hip_start to hip_end of GaitReference::hip_position_gain's comment.
  BezierRow hip_path;
  // PhaseSource::kHipPosition only, optional: 8 Bézier coefficients of the desired hip
  // velocity δṗ_hip^d(τ), and then y1 = δṗ_hip − δṗ_hip^d(τ): an optimised gait keeps
  // δṗ_hip only within a band about vd (gait/gait_problem.h), and a y1 about the constant
  // vd would pull it off its own orbit. Empty: y1 = δṗ_hip − vd.
  BezierRow hip_velocity;
};

// The gait the controller tracks: per domain (indexed by Domain) the Bézier
// coefficients and phase range, and the desired hip velocity.
struct GaitReference {
  std::array<DomainReference, 2> domains;
  double vd = 0.6;  // desired forward hip velocity [m/s]
  PhaseSource phase = PhaseSource::kHipPosition;
  // PhaseSource::kTime only: δp_hip then has a desired value too, hip_start + σ(τ)·(hip_end −
  // hip_start) with σ(τ) = 3τ² − 2τ³, and the velocity output becomes y1 = δṗ_hip − vd − δṗ_hip^d −
  // k·(δp_hip^d − δp_hip) with k this gain [1/s], so a standing robot does not drift and a
  // moving hip follows its desired path (y1 stays relative degree 1).
  double hip_position_gain = 2.0;
  // PhaseSource::kHipPosition only: within a domain τ never goes back. Where δp_hip falls
  // behind the furthest point of the domain it reached, the desired outputs hold there at
  // rest (τ̇ = 0) until the hip passes it again.
  bool monotone_phase = false;
};

// Throws std::invalid_argument when a domain has the wrong number of rows, not 8
// columns, non-finite entries, duration ≤ 0, overrun or underrun negative or not finite,
// (state-based phase) hip_start == hip_end,
// or a hip_path / hip_velocity with the wrong phase source, size or non-finite entries.
// Allocates only to throw.
void ValidateGaitReference(const GaitReference& reference);

// A hand-made reference for standing and shifting the weight onto the left foot
// (relabelled for the right by the controller), τ time-based, vd = 0, the hip held at
// `start_hip` (δp_hip). Double support moves the hip over the stance foot by rolling
// the stance ankle, keeping the torso upright, and bends the swing knee: the feet's
// normal forces are carried by the passive springs, so the load only moves to the
// stance foot when the geometry lets the swing spring extend; the trailing foot's force
// then crosses zero (the ds→ss guard). Single support bends the swing knee further
// (with the defaults the sole rises by about 5 cm) and holds it. `start` are the actual ss
// outputs at the initial double-support pose, left-stance frame.
struct WeightShiftSpec {
  double shift_time = 2.5;      // double support duration [s]
  double lift_time = 1.5;       // single support duration until the hold [s]
  double ankle_roll = 0.15;     // stance ankle roll at the end of the shift [rad]
  double unload_knee = 0.15;    // extra swing knee bend in double support [rad]
  double knee_lift = 0.35;      // extra swing knee bend in single support [rad]
  double swing_leg_roll = 0.0;  // φsh − φnsh in ss; 0 keeps the legs parallel [rad]
};
GaitReference WeightShiftReference(const Eigen::Matrix<double, kOutputRowCount, 1>& start,
                                   double start_hip,
                                   const WeightShiftSpec& spec = WeightShiftSpec());

// η = (y1, y2, ẏ2) of eq. (5) and the terms of μ = A u + L²f for one domain.
struct OutputDynamics {
  OutputDynamics() = default;
  OutputDynamics(int n2, int nu);

  int n2 = 0;
  Eigen::VectorXd eta;      // 1 + 2·n2
  Eigen::MatrixXd A;        // decoupling matrix, (1 + n2) × nu
  Eigen::VectorXd drift;    // L²f, 1 + n2
  double tau = 0.0;         // phase, saturated to [0, 1]
  Eigen::VectorXd desired;  // y2^d including the entry blend, n2
};

// Single support: `in` without y1 (δp_hip) and the stance ankle roll, the two outputs
// that place the centre of mass over the stance sole (their η entries and their rows of
// A and L²f zeroed), into *out (sized like `in`; no allocation then). A controller that
// steers the centre of pressure instead (QpContacts::track_cop) leaves them free.
void ReleaseCentreOfMassOutputs(const OutputDynamics& in, OutputDynamics* out);

// Desired outputs in τ, the decaying entry offset (docs/method.md §8: after a domain switch the
// desired outputs start at the actual ones and blend into the Bézier curves), and the
// assembly of η, A and L²f from the constrained dynamics q̈ = a_q + B_q u.
class OutputTracker {
 public:
  // blend_time > 0 [s]. Throws what ValidateGaitReference throws.
  OutputTracker(const GaitReference& reference, int nv, int nu, double blend_time);

  // Replaces the reference (throws what ValidateGaitReference throws, keeping the old
  // one); takes effect at the next Update (a domain entry's blend offsets are taken
  // against the curves of that Update; later changes move the desired outputs). Updates the
  // curves in place: no heap allocation once each kind of curve (hip path, hip velocity)
  // has appeared, so switching between planned references and a gait does not allocate.
  void SetReference(const GaitReference& reference);
  const GaitReference& reference() const { return reference_; }

  // entering: the first tick of this domain (records the blend offsets);
  // time: now; domain_start: when the domain began (for PhaseSource::kTime).
  const OutputDynamics& Update(Domain domain, bool entering, double time, double domain_start,
                               const ActualOutputs& actual, const Eigen::VectorXd& qvel,
                               const ConstrainedDynamicsResult& dynamics);

 private:
  // The phase of one Update (saturated τ, with the rates that apply past its ends).
  struct Phase {
    double tau = 0.0;          // saturated to [0, 1]
    double tau_dot = 0.0;      // τ̇ of the desired outputs (0 where they hold)
    double hip_tau_dot = 0.0;  // τ̇ of δp_hip^d and the hip velocity curve
    double phase_gain = 0.0;   // ∂τ/∂δp_hip (0 for a time-based τ or where τ holds)
  };
  // The entry blend's weight w and its first two time derivatives.
  struct EntryBlend {
    double w = 0.0, w1 = 0.0, w2 = 0.0;
  };
  // The desired-hip terms of y1 and L_f y1.
  struct HipTargets {
    double feedback = 0.0, feedback_rate = 0.0;      // k·(δp_hip^d − δp_hip), its rate
    double position_rate = 0.0, position_acc = 0.0;  // δṗ_hip^d, δp̈_hip^d (time-based τ)
    double velocity = 0.0, velocity_rate = 0.0;      // the desired δṗ_hip, its rate
  };

  // Sets curves_ and hip_curves_ from reference_, in place when they exist.
  void UpdateCurves();
  // τ and τ̇ of domain d, with b(τ), b′, b″ in bez_, bez1_, bez2_ (extended along the end
  // tangents by overrun and underrun, held beyond).
  Phase EvaluatePhase(int d, const DomainReference& ref, int n2, double time, double domain_start,
                      const ActualOutputs& actual, const Eigen::VectorXd& qvel);
  // jacobian_ = J_a − b′ J_τ and curvature_ = J̇q̇ − b″τ̇² for the first n2 outputs.
  void SetEffectiveJacobian(int n2, const Phase& phase, const ActualOutputs& actual);
  // The blend weights `elapsed` after the domain's entry (0 once blend_time_ has passed).
  EntryBlend EntryBlendAt(double elapsed) const;
  // The desired hip position (time-based τ) and velocity terms of y1 in domain d.
  HipTargets EvaluateHipTargets(int d, const DomainReference& ref, const Phase& phase,
                                double hip_position, double hip_rate);
  // desired, the y2 and ẏ2 entries of η, and the entry offset's part of curvature_.
  void SetOutputErrors(int n2, double tau_dot, double elapsed, const EntryBlend& blend,
                       const ActualOutputs& actual, const Eigen::VectorXd& qvel, OutputDynamics* o);

  GaitReference reference_;
  std::vector<Bezier> curves_;  // by Domain
  // By Domain when every domain has a hip_path (hip_velocity); the *_active_ flags
  // say whether the reference has them (the curves stay, so switching back and forth does
  // not allocate).
  std::vector<Bezier> hip_curves_;
  std::vector<Bezier> velocity_curves_;
  bool hip_path_active_ = false;
  bool velocity_active_ = false;
  double blend_time_;
  std::array<OutputDynamics, 2> out_;
  // By Domain: the furthest τ (before saturation) reached since the domain's entry, for
  // GaitReference::monotone_phase.
  std::array<double, 2> tau_reached_{};
  // Entry offset o(t) = w(t − t0)·(o0 + ȯ0 (t − t0)), w a quintic from 1 to 0.
  double blend_start_ = 0.0;
  Eigen::Matrix<double, kOutputRowCount, 1> offset0_, offset_rate0_;
  Eigen::Matrix<double, kOutputRowCount, 1> bez_, bez1_, bez2_;
  Eigen::Matrix<double, kOutputRowCount, Eigen::Dynamic> jacobian_;  // J_a − b′ J_τ
  Eigen::Matrix<double, kOutputRowCount, 1> curvature_;              // J̇q̇ − b″τ̇² − ö
  Eigen::VectorXd hip_value_, hip_first_, hip_second_;               // 1 each, for hip_curves_
  Eigen::VectorXd velocity_value_, velocity_first_, velocity_second_;  // 1 each
};

}  // namespace stonewalk
