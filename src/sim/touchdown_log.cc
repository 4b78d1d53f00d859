#include "sim/touchdown_log.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/process_memory.h"

namespace stonewalk {
namespace {

double MaxAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double out = 0.0;
  for (size_t i = 0; i < a.size(); ++i) out = std::max(out, std::abs(a[i] - b[i]));
  return out;
}

// The largest of the last ten entries (null when empty).
nlohmann::json MaxOfLastTen(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  return *std::max_element(v.end() - static_cast<long>(std::min<size_t>(v.size(), 10)), v.end());
}

// Touchdown counts at which the run records its resident set size.
bool IsMemoryCheckpoint(size_t touchdowns) {
  return touchdowns == 10 || touchdowns == 50 || touchdowns % 100 == 0;
}

}  // namespace

TouchdownState ReadTouchdownState(const mjModel* m, const mjData* d, int pelvis, int sole_site) {
  TouchdownState x;
  for (int k = 0; k < 3; ++k) {
    x.pose.push_back(d->xpos[3 * pelvis + k] - d->site_xpos[3 * sole_site + k]);
  }
  for (int k = 3; k < m->nq; ++k) x.pose.push_back(d->qpos[k]);
  x.velocity.assign(d->qvel, d->qvel + m->nv);
  return x;
}

void TouchdownLog::Add(const run_files::StepRow& row, TouchdownState state) {
  rows_.push_back(row);
  states_.push_back(std::move(state));
  if (states_.size() >= 3) {
    const TouchdownState& now = states_.back();
    const TouchdownState& before = states_[states_.size() - 3];
    pose_change_.push_back(MaxAbsDifference(now.pose, before.pose));
    velocity_change_.push_back(MaxAbsDifference(now.velocity, before.velocity));
  }
  if (IsMemoryCheckpoint(rows_.size())) rss_kib_[std::to_string(rows_.size())] = ResidentSetKib();
}

int TouchdownLog::within_tolerance() const {
  return static_cast<int>(std::count_if(rows_.begin(), rows_.end(),
                                        [](const auto& row) { return row.within_tolerance; }));
}

int TouchdownLog::on_stone() const {
  return static_cast<int>(
      std::count_if(rows_.begin(), rows_.end(), [](const auto& row) { return row.on_stone; }));
}

nlohmann::json TouchdownLog::LimitCycleJson() const {
  return {{"touchdown_pose_change", pose_change_},
          {"touchdown_velocity_change", velocity_change_},
          {"max_pose_change_last_10", MaxOfLastTen(pose_change_)},
          {"max_velocity_change_last_10", MaxOfLastTen(velocity_change_)}};
}

nlohmann::json TouchdownLog::MemoryJson() const {
  return {{"rss_kib_at_touchdown", rss_kib_}, {"rss_kib_at_end", ResidentSetKib()}};
}

}  // namespace stonewalk
