// Detects the controller faults a run reports in run.json: an
// infeasible or failed QP, a joint at its limit, a spring bottoming out, a slipping or
// tipping stance foot, a non-finite torque from the controller (replaced by zero before
// it reaches MuJoCo), and a non-finite state. The run continues through a fault except
// a non-finite state, which ends it (the run loop asks CheckState and CheckStep). Each
// kind is reported once per step (its first occurrence) and counted on every tick it
// holds.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/contact_monitor.h"
#include "sim/walk_types.h"

namespace stonewalk {

struct FaultSettings {
  double joint_limit_margin = 1e-3;  // hinge within this of its range [rad]
  // A loaded sole that slides this far [m] from where it was when its load first reached
  // loaded_force slips. (A 5 cm/s speed threshold flagged every touchdown: on flat a
  // landing sole moved at up to 0.36 m/s in its first 3 ms under load, and 0.3 mm in all.
  // Sole centres moved up to 8 mm on case1-3 where a sole tipped onto its edge.)
  double slip_distance = 0.01;
  double tip_angle = 0.0873;  // stance sole tilt from its stone's normal, 5° [rad]
  // A loaded sole that turns this far about the vertical [rad] from its heading when its
  // load began twists on its stone (a planned walk turns a loaded sole by at most 0.005).
  double twist_angle = 0.05;
  double loaded_force = 50.0;  // a foot carrying this much is a stance foot [N]
};

struct FaultEvent {
  // qp_failure, joint_limit, spring_bottom_out, foot_slip, foot_tip, foot_twist,
  // non_finite_torque, non_finite_state, push, injection
  std::string kind;
  double t = 0.0;  // first time in its step [s]
  int step = 0;
  std::string detail;  // e.g. the joint or foot
};

class FaultMonitor {
 public:
  explicit FaultMonitor(const mjModel* m, FaultSettings settings = {});
  // Checks one tick: the state after mj_forward, the contacts, the controller's record.
  void Check(const mjModel* m, const mjData* d, const ContactSummary& contacts,
             const StepContext& context, const TickRecord& record);
  // After mj_forward, before anything reads the state: a non_finite_state event (and
  // the event returned) when qpos, qvel, qacc or a constraint force is NaN or infinite;
  // nullptr when all are finite.
  const FaultEvent* CheckState(const mjModel* m, const mjData* d, int step);
  // After the physics steps of a tick that started at `t`: as CheckState, and also when
  // MuJoCo found a bad qpos, qvel or qacc itself (mjWARN_BADQPOS/BADQVEL/BADQACC) and
  // reset the data to the model's defaults and time 0, which would otherwise hide it.
  const FaultEvent* CheckStep(const mjModel* m, const mjData* d, double t, int step);
  // Sends the controller's torque to MuJoCo (d->ctrl); a non-finite entry is sent as 0
  // and reported as non_finite_torque, so d->ctrl is always finite.
  void SendTorque(const mjModel* m, const TickRecord& record, mjData* d, int step);
  // Records an event the run loop causes itself (a scripted push), once per step.
  void Record(const std::string& kind, const std::string& detail, double t, int step) {
    Report(kind, detail, t, step);
  }
  // {"events": [...], "ticks": {kind: count}, "max_stance_slide_m": {left, right},
  // "max_stance_twist_rad": {left, right}}: the farthest each sole slid and turned about
  // the vertical while loaded, over the run.
  nlohmann::json ToJson() const;
  const std::vector<FaultEvent>& events() const { return events_; }

 private:
  void Report(const std::string& kind, const std::string& detail, double t, int step);

  FaultSettings settings_;
  std::array<int, 2> sole_site_{-1, -1};
  // Per foot: where the sole was and its heading when its load began (x, y, yaw; nullopt
  // while unloaded), and the farthest it slid and turned from there while loaded.
  std::array<std::optional<std::array<double, 3>>, 2> load_anchor_;
  std::array<double, 2> max_slide_{0.0, 0.0};
  std::array<double, 2> max_twist_{0.0, 0.0};
  std::vector<int> hinge_joints_;  // limited hinges (the motors' joints)
  std::vector<int> spring_joints_;
  std::array<int, 3> bad_state_warnings_{};  // MuJoCo's counts seen so far
  std::vector<FaultEvent> events_;
  std::map<std::string, int> last_step_reported_;
  std::map<std::string, long> tick_counts_;
};

}  // namespace stonewalk
