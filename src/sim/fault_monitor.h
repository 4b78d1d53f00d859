// Detects the controller faults a run reports in run.json (issue: reliability): an
// infeasible or failed QP, a joint at its limit, a spring bottoming out, a slipping or
// tipping stance foot. The run continues through a fault; a non-finite state or a fall
// ends it and is reported by the run loop itself. Each kind is reported once per step
// (its first occurrence) and counted on every tick it holds.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/contact_monitor.h"
#include "sim/walk_types.h"

namespace stonewalk {

struct FaultSettings {
  double joint_limit_margin = 1e-3;  // hinge within this of its range [rad]
  double slip_speed = 0.05;          // stance sole horizontal speed [m/s]
  double tip_angle = 0.0873;         // stance sole tilt from its stone's normal, 5° [rad]
  double loaded_force = 50.0;        // a foot carrying this much is a stance foot [N]
};

struct FaultEvent {
  std::string kind;    // qp_failure, joint_limit, spring_bottom_out, foot_slip, foot_tip, push
  double t = 0.0;      // first time in its step [s]
  int step = 0;
  std::string detail;  // e.g. the joint or foot
};

class FaultMonitor {
 public:
  explicit FaultMonitor(const mjModel* m, FaultSettings settings = {});
  // Checks one tick: the state after mj_forward, the contacts, the controller's record.
  void Check(const mjModel* m, const mjData* d, const ContactSummary& contacts,
             const StepContext& context, const TickRecord& record);
  // Records an event the run loop causes itself (a scripted push), once per step.
  void Record(const std::string& kind, const std::string& detail, double t, int step) {
    Report(kind, detail, t, step);
  }
  // {"events": [...], "ticks": {kind: count}}.
  nlohmann::json ToJson() const;
  const std::vector<FaultEvent>& events() const { return events_; }

 private:
  void Report(const std::string& kind, const std::string& detail, double t, int step);

  FaultSettings settings_;
  std::array<int, 2> sole_site_{-1, -1};
  std::vector<int> hinge_joints_;  // limited hinges (the motors' joints)
  std::vector<int> spring_joints_;
  std::vector<FaultEvent> events_;
  std::map<std::string, int> last_step_reported_;
  std::map<std::string, long> tick_counts_;
};

}  // namespace stonewalk
