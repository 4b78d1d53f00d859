#include "sim/fault_monitor.h"

#include <cmath>
#include <cstring>

namespace stonewalk {

FaultMonitor::FaultMonitor(const mjModel* m, FaultSettings settings) : settings_(settings) {
  sole_site_ = {mj_name2id(m, mjOBJ_SITE, "left_sole"), mj_name2id(m, mjOBJ_SITE, "right_sole")};
  for (int j = 0; j < m->njnt; ++j) {
    if (!m->jnt_limited[j]) continue;
    if (m->jnt_type[j] == mjJNT_HINGE) hinge_joints_.push_back(j);
    if (m->jnt_type[j] == mjJNT_SLIDE) spring_joints_.push_back(j);
  }
}

void FaultMonitor::Report(const std::string& kind, const std::string& detail, double t,
                          int step) {
  ++tick_counts_[kind];
  const auto last = last_step_reported_.find(kind);
  if (last != last_step_reported_.end() && last->second == step) return;
  last_step_reported_[kind] = step;
  events_.push_back({kind, t, step, detail});
}

void FaultMonitor::Check(const mjModel* m, const mjData* d, const ContactSummary& contacts,
                         const StepContext& context, const TickRecord& record) {
  const double t = d->time;
  const int step = context.step;
  const std::string status = record.qp_status;
  if (status != "ok" && status != "none") Report("qp_failure", status, t, step);

  for (int j : hinge_joints_) {
    const double q = d->qpos[m->jnt_qposadr[j]];
    if (q <= m->jnt_range[2 * j] + settings_.joint_limit_margin ||
        q >= m->jnt_range[2 * j + 1] - settings_.joint_limit_margin) {
      Report("joint_limit", mj_id2name(m, mjOBJ_JOINT, j), t, step);
    }
  }
  for (int j : spring_joints_) {
    if (d->qpos[m->jnt_qposadr[j]] >= m->jnt_range[2 * j + 1] - 1e-4) {
      Report("spring_bottom_out", mj_id2name(m, mjOBJ_JOINT, j), t, step);
    }
  }

  // Slip and tip of loaded feet: the sole's linear velocity and its tilt from vertical
  // (stones and platform are flat-topped, so a flat sole has its z axis vertical).
  for (size_t f = 0; f < 2; ++f) {
    if (contacts.feet[f].normal_force < settings_.loaded_force) continue;
    const int site = sole_site_[f];
    mjtNum velocity[6];  // [angular; linear] in the site frame
    mj_objectVelocity(m, d, mjOBJ_SITE, site, velocity, 0);
    const mjtNum* rot = d->site_xmat + 9 * site;
    // World-frame linear velocity = R * v_local.
    double vx = 0, vy = 0;
    for (int k = 0; k < 3; ++k) {
      vx += rot[k] * velocity[3 + k];
      vy += rot[3 + k] * velocity[3 + k];
    }
    const char* foot = ToString(static_cast<Foot>(f));
    if (std::hypot(vx, vy) > settings_.slip_speed) Report("foot_slip", foot, t, step);
    const double tilt = std::acos(std::min(1.0, std::max(-1.0, rot[8])));  // z_site · z_world
    if (tilt > settings_.tip_angle) Report("foot_tip", foot, t, step);
  }
}

nlohmann::json FaultMonitor::ToJson() const {
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : events_) {
    events.push_back({{"kind", e.kind}, {"t", e.t}, {"step", e.step}, {"detail", e.detail}});
  }
  nlohmann::json ticks = nlohmann::json::object();
  for (const auto& [kind, count] : tick_counts_) ticks[kind] = count;
  return {{"events", events}, {"ticks", ticks}};
}

}  // namespace stonewalk
