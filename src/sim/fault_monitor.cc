#include "sim/fault_monitor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/walking_terms.h"

namespace stonewalk {
namespace {

constexpr std::array<int, 3> kBadStateWarnings = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};
constexpr std::array<const char*, 3> kBadStateNames = {"qpos", "qvel", "qacc"};

// "qvel[6] = nan" for the first non-finite entry of `values`, or empty.
std::string FirstNonFinite(const char* name, const mjtNum* values, int size) {
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(values[i])) {
      char text[64];
      std::snprintf(text, sizeof(text), "%s[%d] = %g", name, i, values[i]);
      return text;
    }
  }
  return {};
}

std::string NonFiniteState(const mjModel* m, const mjData* d) {
  for (const auto& found :
       {FirstNonFinite("qpos", d->qpos, m->nq), FirstNonFinite("qvel", d->qvel, m->nv),
        FirstNonFinite("qacc", d->qacc, m->nv),
        FirstNonFinite("efc_force", d->efc_force, d->nefc)}) {
    if (!found.empty()) return found;
  }
  return {};
}

}  // namespace

FaultMonitor::FaultMonitor(const mjModel* m, FaultSettings settings) : settings_(settings) {
  sole_site_ = {mj_name2id(m, mjOBJ_SITE, "left_sole"), mj_name2id(m, mjOBJ_SITE, "right_sole")};
  for (int j = 0; j < m->njnt; ++j) {
    if (!m->jnt_limited[j]) continue;
    if (m->jnt_type[j] == mjJNT_HINGE) hinge_joints_.push_back(j);
    if (m->jnt_type[j] == mjJNT_SLIDE) spring_joints_.push_back(j);
  }
}

void FaultMonitor::Report(const std::string& kind, const std::string& detail, double t, int step) {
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

  // Slip and tip of loaded feet: how far the sole centre has moved horizontally since its
  // load began, and its tilt from vertical (stones and platform are flat-topped, so a flat
  // sole has its z axis vertical).
  for (size_t f = 0; f < 2; ++f) {
    if (contacts.feet[f].normal_force < settings_.loaded_force) {
      load_anchor_[f].reset();
      continue;
    }
    const int site = sole_site_[f];
    const mjtNum* position = d->site_xpos + 3 * site;
    const mjtNum* rot = d->site_xmat + 9 * site;
    const double heading = std::atan2(rot[3], rot[0]);  // of the sole's x axis
    if (!load_anchor_[f])
      load_anchor_[f] = std::array<double, 3>{position[0], position[1], heading};
    const double slide =
        std::hypot(position[0] - (*load_anchor_[f])[0], position[1] - (*load_anchor_[f])[1]);
    max_slide_[f] = std::max(max_slide_[f], slide);
    const char* foot = ToString(static_cast<Foot>(f));
    if (slide > settings_.slip_distance) {
      char detail[64];
      std::snprintf(detail, sizeof(detail), "%s sole slid %.1f mm", foot, 1000.0 * slide);
      Report("foot_slip", detail, t, step);
    }
    const double tilt = std::acos(std::min(1.0, std::max(-1.0, rot[8])));  // z_site · z_world
    if (tilt > settings_.tip_angle) Report("foot_tip", foot, t, step);
    const double turn = heading - (*load_anchor_[f])[2];
    const double twist = std::abs(std::atan2(std::sin(turn), std::cos(turn)));
    max_twist_[f] = std::max(max_twist_[f], twist);
    if (twist > settings_.twist_angle) {
      char detail[64];
      std::snprintf(detail, sizeof(detail), "%s sole turned %.1f°", foot, twist * 180.0 / kPi);
      Report("foot_twist", detail, t, step);
    }
  }
}

const FaultEvent* FaultMonitor::CheckState(const mjModel* m, const mjData* d, int step) {
  const std::string found = NonFiniteState(m, d);
  if (found.empty()) return nullptr;
  Report("non_finite_state", found, d->time, step);
  return &events_.back();
}

const FaultEvent* FaultMonitor::CheckStep(const mjModel* m, const mjData* d, double t, int step) {
  // mj_resetData clears the warnings before MuJoCo counts the one that caused it, so a
  // reset shows as a changed count, or as time going back.
  std::string found;
  for (size_t k = 0; k < kBadStateWarnings.size(); ++k) {
    const mjWarningStat& warning = d->warning[kBadStateWarnings[k]];
    if (warning.number != bad_state_warnings_[k] && found.empty()) {
      found = std::string("MuJoCo reset the simulation: bad ") + kBadStateNames[k] + " at " +
              std::to_string(warning.lastinfo);
    }
    bad_state_warnings_[k] = warning.number;
  }
  if (found.empty() && d->time < t) found = "MuJoCo reset the simulation";
  if (found.empty()) found = NonFiniteState(m, d);
  if (found.empty()) return nullptr;
  Report("non_finite_state", found, t, step);
  return &events_.back();
}

void FaultMonitor::SendTorque(const mjModel* m, const TickRecord& record, mjData* d, int step) {
  for (int i = 0; i < m->nu; ++i) {
    const double u = record.ctrl[i];
    d->ctrl[i] = std::isfinite(u) ? u : 0.0;
    if (!std::isfinite(u))
      Report("non_finite_torque", mj_id2name(m, mjOBJ_ACTUATOR, i), d->time, step);
  }
}

nlohmann::json FaultMonitor::ToJson() const {
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : events_) {
    events.push_back({{"kind", e.kind}, {"t", e.t}, {"step", e.step}, {"detail", e.detail}});
  }
  nlohmann::json ticks = nlohmann::json::object();
  for (const auto& [kind, count] : tick_counts_) ticks[kind] = count;
  return {{"events", events},
          {"ticks", ticks},
          {"max_stance_slide_m", {{"left", max_slide_[0]}, {"right", max_slide_[1]}}},
          {"max_stance_twist_rad", {{"left", max_twist_[0]}, {"right", max_twist_[1]}}}};
}

}  // namespace stonewalk
