// The optimised HZD gaits the walking controller (sim/walking_controller.h) tracks with
// reference = "gait" (one gait file, models/durus/gait_nominal.json) or "library" (a gait
// interpolated per step from models/durus/gait_library.json): in every domain of a gait
// step the QP tracks the gait's Bézier curves in the state-based τ(q) of δp_hip (the
// paper's §II-C), with vd from the file.
//
// As the step-to-step regulator a 3D underactuated orbit needs, the stance sole's centre
// of pressure steers ξ to the gait's own nominal ξ at this τ (from the file's nodes and
// their contact wrenches, the latter's trend in τ; `gait_dcm_feedback_rate`), and the
// swing sole's landing is moved onto the stone (`gait_placement_gain`).
//
// Library: at the start of every gait step (the double support after a touchdown) the
// gait is interpolated for the step from the stance sole to the target; its swing starts
// on the gait of the step just made (`gait_transition_blend`), and its ξ target moves across
// toward what the next step's width asks for at impact (`gait_step_preview`).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "control/virtual_constraints.h"
#include "core/robot_state.h"
#include "gait_files/gait_file.h"
#include "gait_files/gait_library.h"
#include "sim/centre_of_mass.h"
#include "sim/walk_types.h"
#include "sim/walking_settings.h"

namespace stonewalk {

class GaitSteps {
 public:
  // Reads the gait file (kGait) or library (kLibrary) of `settings`; throws InputError for
  // a model without a left_foot geom or a bad file, std::invalid_argument for
  // gait_entry_steps < 1.
  GaitSteps(const mjModel* m, const WalkingControllerSettings& settings,
            const VirtualConstraints& constraints);

  bool library() const { return library_.has_value(); }
  // kGait: the posture the planned entry steps take on so that the gait's first domain
  // starts near its own orbit: the pelvis height above the sole and the waist pitch at
  // the gait's first node. kLibrary: the pelvis at gait_entry_pelvis_height (the library's
  // gaits carry it at about 1.005 m above the sole, the planned steps at 0.95), the planned
  // waist pitch; nullopt (the planned posture) when that setting is 0.
  std::optional<std::array<double, 2>> EntryPosture() const { return entry_posture_; }

  // Whether the domain being entered tracks the gait.
  bool TakesOver(const StepContext& context) const;
  // A gait step's domain begins (state measured now): its stance sole is the origin, and
  // in double support the library's gait for this step is selected.
  void BeginStep(const RobotState& state, Foot stance, const StepContext& context, Domain domain);
  // The reference of a gait domain starting now: the step's gait (kLibrary,
  // gait_phase_from_entry: this domain's hip_start at the measured δp_hip).
  const GaitReference& StartDomain(const RobotState& state, Domain domain, Foot stance);
  // Single support: the gait's curves with the swing slope and leg roll moved so that the
  // sole lands at the target plus the ξ share (settings).
  const GaitReference& PlaceSwing(Foot stance, const StepContext& context);
  // The stance sole's centre-of-pressure target (from its centre, the front sole in
  // double support) that steers the measured ξ to the gait's nominal ξ at this τ; keeps
  // the measured ξ's error from the nominal one for PlaceSwing.
  Eigen::Vector2d BalanceCop(const mjData* d, Domain domain, Foot stance);
  // δp_hip of qpos on `stance` (docs/method.md §2), linear in the joint angles.
  double HipPosition(const double* qpos, Foot stance) const;
  // The hip's δp_hip at the end of the step's double support.
  double DoubleSupportHipEnd() const;
  // gait_step_preview: the shift of this step's single-support nominal ξ at τ = 1 (the
  // tables' left-stance frame, across only; zero without a next stone or the setting).
  const Eigen::Vector2d& preview_shift() const { return preview_shift_; }

 private:
  struct NominalBalance {
    std::vector<double> tau;
    std::vector<Eigen::Vector2d> dcm, cop;
  };
  struct GaitBalance {
    std::array<NominalBalance, 2> domains;
    Eigen::Vector2d step = Eigen::Vector2d::Zero();
  };
  // The nominal balance (ξ, centre of pressure and τ at the nodes) and the gait's own step
  // (swing sole from the stance sole at ss τ = 1, left stance) of `gait`; also the mean
  // centre-of-mass height above the stance sole [m].
  void MeasureGaitBalance(const GaitFile& gait, GaitBalance* balance, double* mean_height);
  // Blends the balance tables of `blend` into *balance (sizes kept) and returns their step.
  Eigen::Vector2d BlendBalance(const GaitBlend& blend,
                               std::array<NominalBalance, 2>* balance) const;
  // kLibrary: a world step from a stance of `mirror` (+1 left, −1 right) as the library's
  // (length, width), clamped into its grid.
  Eigen::Vector2d GridStep(const Eigen::Vector2d& step, double mirror) const;
  // kLibrary: the gait and its balance for the step from the stance sole to the target
  // (clamped into the library's grid).
  void SelectStepGait(const RobotState& state, Foot stance, const StepContext& context);
  // kLibrary, gait_step_preview: preview_shift_ for the step of `length` (mirror: +1 for a
  // left stance, −1 for a right one).
  void SetStepPreview(const StepContext& context, double length, double mirror);

  const mjModel* model_;
  WalkingControllerSettings settings_;
  VirtualConstraints constraints_;
  CentreOfMass com_;
  std::optional<std::array<double, 2>> entry_posture_;
  // The gait file (the step's interpolated gait), and per Domain the nominal ξ and
  // centre of pressure (relative to the stance sole centre, left stance) at the nodes' τ.
  std::optional<GaitFile> gait_;
  std::array<NominalBalance, 2> gait_balance_;
  // kLibrary: the library, each grid gait's balance, and the last step requested of it.
  std::optional<GaitLibrary> library_;
  std::vector<GaitBalance> library_balance_;
  // gait_transition_blend: the gait of the last step and its balance.
  std::optional<GaitFile> gait_last_;
  std::array<NominalBalance, 2> balance_last_;
  // gait_step_preview: the balance of this step's length at this step's and at the next
  // step's width, the last step's target, and the shift of the single support's nominal ξ
  // at τ = 1 (left-stance frame; across only).
  std::array<NominalBalance, 2> preview_now_, preview_next_;
  std::optional<Eigen::Vector2d> previous_target_;
  Eigen::Vector2d preview_shift_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d library_step_ = Eigen::Vector2d::Zero();  // (length, width) [m]
  double gait_omega_ = 0.0;  // √(g/z0), z0 the nodes' mean centre-of-mass height [1/s]
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();     // stance sole centre at the step's entry
  Eigen::Vector2d gait_step_ = Eigen::Vector2d::Zero();  // swing sole at ss τ = 1, left stance
  Eigen::Vector2d dcm_error_ = Eigen::Vector2d::Zero();  // measured − nominal ξ (world)
  GaitReference placed_;  // the gait with this domain's start and PlaceSwing's curves
};

}  // namespace stonewalk
