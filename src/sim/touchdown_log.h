// The touchdowns of a run as it goes: the steps.csv rows, and what run.json reports of
// them: the limit-cycle change from touchdown to touchdown and the process's memory at
// checkpoint touchdowns.
#pragma once

#include <mujoco/mujoco.h>

#include <nlohmann/json.hpp>
#include <vector>

#include "run_files/steps_csv.h"

namespace stonewalk {

// The state at a touchdown, relative to the sole that landed: the pose (pelvis position
// from the sole centre, pelvis orientation, joint angles) and every velocity. Touchdowns
// of the same foot compare directly (no relabelling); their difference is the
// step-to-step change of a limit cycle, zero once it has settled.
struct TouchdownState {
  std::vector<double> pose, velocity;
};

TouchdownState ReadTouchdownState(const mjModel* m, const mjData* d, int pelvis, int sole_site);

class TouchdownLog {
 public:
  // Records a touchdown (and, at touchdowns 10, 50 and every 100th, the resident set size).
  void Add(const run_files::StepRow& row, TouchdownState state);

  const std::vector<run_files::StepRow>& rows() const { return rows_; }
  int within_tolerance() const;
  int on_stone() const;
  // run.json "limit_cycle": per touchdown from the third, the max-abs change of the pose
  // [m, rad] and velocity [m/s, rad/s] from the same foot's last touchdown, and the
  // largest of each over the last ten.
  nlohmann::json LimitCycleJson() const;
  // run.json "memory": the resident set size [KiB] at the checkpoints and now.
  nlohmann::json MemoryJson() const;

 private:
  std::vector<run_files::StepRow> rows_;
  std::vector<TouchdownState> states_;
  // Per touchdown from the third, against the same foot's last one (two touchdowns before).
  std::vector<double> pose_change_, velocity_change_;
  nlohmann::json rss_kib_ = nlohmann::json::object();
};

}  // namespace stonewalk
