#include "sim/walking_settings.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace stonewalk {

ClfQpControllerSettings WalkingQpSettings() {
  ClfQpControllerSettings settings;
  settings.qp.epsilon = 0.045;
  settings.qp.contact.yaw_moment_arm = 0.04;
  settings.barrier_params.length_dome_depth = 0.6;
  settings.window_margin = 0.005;
  settings.joint_limit_inset = 0.0;
  return settings;
}

LipGait WalkingControllerSettings::PlanningPendulum() {
  LipGait gait;
  gait.single_support = 0.55;
  return gait;
}

WalkingControllerSettings DefaultWalkingControllerSettings() { return WalkingControllerSettings{}; }

namespace {

using Kind = SettingKind;
constexpr double kLarge = 1e6;
using S = WalkingControllerSettings;

// The table, one row per setting. Each field is reached through a captureless lambda.
std::vector<ControllerSetting> MakeTable() {
  return {
      // [controller.qp]: the CLF-ECBF-QP (control/clf_ecbf_qp.h, sim/clf_qp_controller.h).
      {"qp", "epsilon", Kind::kNumber, 1e-3, 1.0, "ε of eq. (7): outputs converge at about 1/ε [s]",
       [](S& s) -> void* { return &s.controller.qp.epsilon; }},
      {"qp", "clf_state_weight", Kind::kNumber, 1e-6, kLarge, "Q = weight·I in the CARE (6)",
       [](S& s) -> void* { return &s.controller.qp.clf_state_weight; }},
      {"qp", "clf_penalty", Kind::kNumber, 0.0, 1e12, "p of eq. (9), on the CLF relaxation δ",
       [](S& s) -> void* { return &s.controller.qp.clf_penalty; }},
      {"qp", "gamma_penalty", Kind::kNumber, 0.0, 1e12, "pγ of eq. (24), on δγ",
       [](S& s) -> void* { return &s.controller.qp.gamma_penalty; }},
      {"qp", "torque_limit", Kind::kNumber, 1.0, 1000.0, "u_max [N·m]",
       [](S& s) -> void* { return &s.controller.qp.torque_limit; }},
      {"qp", "torque_regularisation", Kind::kNumber, 0.0, kLarge, "ρ, per (N·m)²",
       [](S& s) -> void* { return &s.controller.qp.torque_regularisation; }},
      {"qp", "sole_moment_weight", Kind::kNumber, 0.0, kLarge,
       "double support: each sole's moment, per (N·m)²",
       [](S& s) -> void* { return &s.controller.qp.sole_moment_weight; }},
      {"qp", "sole_shear_weight", Kind::kNumber, 0.0, kLarge,
       "double support: each sole's tangential force, per N²",
       [](S& s) -> void* { return &s.controller.qp.sole_shear_weight; }},
      {"qp", "friction", Kind::kNumber, 0.01, 3.0,
       "μ of the contact rows: each tangential force at most μ f_z",
       [](S& s) -> void* { return &s.controller.qp.contact.friction; }},
      {"qp", "min_normal_force", Kind::kNumber, 0.0, 2000.0, "f_z floor of a loaded sole [N]",
       [](S& s) -> void* { return &s.controller.qp.contact.min_normal_force; }},
      {"qp", "cop_half_length", Kind::kNumber, 0.0, 0.2,
       "the moment about the sole's y axis at most this·f_z [m]",
       [](S& s) -> void* { return &s.controller.qp.contact.cop_half_length; }},
      {"qp", "cop_half_width", Kind::kNumber, 0.0, 0.1,
       "the moment about the sole's x axis at most this·f_z [m]",
       [](S& s) -> void* { return &s.controller.qp.contact.cop_half_width; }},
      {"qp", "yaw_moment_arm", Kind::kNumber, 0.0, 0.1, "the yaw moment at most this·f_z [m]",
       [](S& s) -> void* { return &s.controller.qp.contact.yaw_moment_arm; }},
      {"qp", "solver_iterations", Kind::kInteger, 1, 100000,
       "the QP's active-set changes before it gives up",
       [](S& s) -> void* { return &s.controller.qp.solver.max_iterations; }},
      {"qp", "solver_tolerance", Kind::kNumber, 1e-15, 1e-3, "the QP's feasibility tolerance",
       [](S& s) -> void* { return &s.controller.qp.solver.tolerance; }},
      {"qp", "joint_limit_activation", Kind::kNumber, 0.0, 1.0,
       "a swing joint's limit row acts this near [rad]",
       [](S& s) -> void* { return &s.controller.qp.joint_limits.activation; }},
      {"qp", "joint_limit_beta", Kind::kNumber, 0.0, 1000.0, "the limit rows' β [1/s]",
       [](S& s) -> void* { return &s.controller.qp.joint_limits.beta; }},
      {"qp", "joint_limit_gamma", Kind::kNumber, 0.0, 1000.0, "the limit rows' γ [1/s]",
       [](S& s) -> void* { return &s.controller.qp.joint_limits.gamma; }},
      {"qp", "joint_limit_inset", Kind::kNumber, -1.0, 0.5,
       "the rows keep the swing joints this far inside their ranges [rad]; negative: no rows",
       [](S& s) -> void* { return &s.controller.joint_limit_inset; }},
      {"qp", "blend_time", Kind::kNumber, 1e-3, 10.0,
       "decay of the domain-entry output offsets [s]",
       [](S& s) -> void* { return &s.controller.blend_time; }},
      {"qp", "stance_min_normal_force", Kind::kNumber, 0.0, 2000.0,
       "f_z floor of the stance sole in single support [N]",
       [](S& s) -> void* { return &s.controller.stance_min_normal_force; }},
      {"qp", "cop_weight", Kind::kNumber, 0.0, kLarge,
       "the centre-of-pressure target's cost weight, per (N·m)²",
       [](S& s) -> void* { return &s.controller.cop_weight; }},
      {"qp", "stance_damping", Kind::kNumber, 0.0, 1000.0,
       "the planned steps' stance soles are brought to rest at this rate [1/s]; 0: held at zero "
       "acceleration",
       [](S& s) -> void* { return &s.controller.stance_damping; }},
      // [controller.ecbf]: the step barriers h1..h4 (control/step_barriers.h, control/cbf.h).
      {"ecbf", "beta", Kind::kNumber, 0.0, 1000.0, "β of eq. (15) [1/s], planned steps",
       [](S& s) -> void* { return &s.controller.qp.ecbf.beta; }},
      {"ecbf", "gamma", Kind::kNumber, 0.0, 1000.0, "γd of eq. (25) [1/s], planned steps",
       [](S& s) -> void* { return &s.controller.qp.ecbf.gamma; }},
      {"ecbf", "length_circle_offset", Kind::kNumber, 0.01, 100.0, "l1 of eq. (29) [m]",
       [](S& s) -> void* { return &s.controller.barrier_params.length_circle_offset; }},
      {"ecbf", "length_dome_depth", Kind::kNumber, 0.01, 100.0, "d2 of eq. (29) [m]",
       [](S& s) -> void* { return &s.controller.barrier_params.length_dome_depth; }},
      {"ecbf", "width_max_radius", Kind::kNumber, 0.01, 100.0,
       "O3's radius before the cap of eq. (35) [m]",
       [](S& s) -> void* { return &s.controller.barrier_params.width_max_radius; }},
      {"ecbf", "width_min_radius", Kind::kNumber, 0.01, 100.0, "the largest R4 [m]",
       [](S& s) -> void* { return &s.controller.barrier_params.width_min_radius; }},
      {"ecbf", "width_min_overhang", Kind::kNumber, 0.0, 1.0,
       "O4's arc crosses wmin this far before lmin and after lmax [m]",
       [](S& s) -> void* { return &s.controller.barrier_params.width_min_overhang; }},
      {"ecbf", "start_margin", Kind::kNumber, 0.0, 1.0,
       "O3, O4 pass this far from the lift-off point [m], planned steps",
       [](S& s) -> void* { return &s.controller.barrier_params.start_margin; }},
      {"ecbf", "window_margin", Kind::kNumber, 0.0, 0.02,
       "the barriers' window is the tolerance less this on each side [m]",
       [](S& s) -> void* { return &s.controller.window_margin; }},
      // [controller.planned]: the planned steps (sim/planned_steps.h).
      {"planned", "single_support", Kind::kNumber, 0.2, 2.0, "nominal single-support duration [s]",
       [](S& s) -> void* { return &s.gait.single_support; }},
      {"planned", "double_support", Kind::kNumber, 0.01, 1.0, "nominal double-support duration [s]",
       [](S& s) -> void* { return &s.gait.double_support; }},
      {"planned", "zmp_limit_x", Kind::kNumber, 0.0, 0.2,
       "bound of the ZMP offset u along the sole [m]",
       [](S& s) -> void* { return &s.gait.zmp_limit.x(); }},
      {"planned", "zmp_limit_y", Kind::kNumber, 0.0, 0.1,
       "bound of the ZMP offset u across the sole [m]",
       [](S& s) -> void* { return &s.gait.zmp_limit.y(); }},
      {"planned", "timing_shortest", Kind::kNumber, 0.1, 2.0,
       "shortest single support PlanStep may pick [s]",
       [](S& s) -> void* { return &s.timing.shortest; }},
      {"planned", "timing_longest", Kind::kNumber, 0.1, 2.0,
       "longest single support PlanStep may pick [s]",
       [](S& s) -> void* { return &s.timing.longest; }},
      {"planned", "timing_candidates", Kind::kInteger, 1, 1000, "single-support durations tried",
       [](S& s) -> void* { return &s.timing.candidates; }},
      {"planned", "timing_weight", Kind::kNumber, 0.0, kLarge,
       "cost of leaving the nominal single support [m²/s²]",
       [](S& s) -> void* { return &s.timing.weight; }},
      {"planned", "load_shortest", Kind::kNumber, 0.01, 1.0, "shortest load part [s]",
       [](S& s) -> void* { return &s.load_timing.shortest; }},
      {"planned", "load_longest", Kind::kNumber, 0.01, 1.0, "longest load part [s]",
       [](S& s) -> void* { return &s.load_timing.longest; }},
      {"planned", "load_candidates", Kind::kInteger, 1, 1000, "load durations tried",
       [](S& s) -> void* { return &s.load_timing.candidates; }},
      {"planned", "load_weight", Kind::kNumber, 0.0, kLarge,
       "cost of leaving the nominal double support [m²/s²]",
       [](S& s) -> void* { return &s.load_timing.weight; }},
      {"planned", "initiation_shift", Kind::kNumber, 0.05, 5.0,
       "gait initiation: ZMP to its via point [s]",
       [](S& s) -> void* { return &s.initiation_shift; }},
      {"planned", "initiation_settle", Kind::kNumber, 0.05, 5.0,
       "gait initiation: then onto the stance sole [s]",
       [](S& s) -> void* { return &s.initiation_settle; }},
      {"planned", "swing_clearance", Kind::kNumber, 0.0, 0.3, "sole height at mid-swing [m]",
       [](S& s) -> void* { return &s.swing_clearance; }},
      {"planned", "swing_pitch", Kind::kNumber, 0.0, 0.5, "toe-down swing sole, at most [rad]",
       [](S& s) -> void* { return &s.swing_pitch; }},
      {"planned", "swing_pitch_end", Kind::kNumber, 0.05, 1.0,
       "share of single support with the toe down",
       [](S& s) -> void* { return &s.swing_pitch_end; }},
      {"planned", "landing_depth", Kind::kNumber, 0.0, 0.05,
       "end-of-swing sole below the stance sole [m]",
       [](S& s) -> void* { return &s.landing_depth; }},
      {"planned", "touchdown_speed", Kind::kNumber, 0.0, 2.0,
       "planned descent speed at touchdown [m/s]",
       [](S& s) -> void* { return &s.touchdown_speed; }},
      {"planned", "swing_overrun", Kind::kNumber, 0.0, 1.0,
       "a late touchdown: share of single support the swing goes on",
       [](S& s) -> void* { return &s.swing_overrun; }},
      {"planned", "pelvis_height", Kind::kNumber, 0.7, 1.1,
       "pelvis above the stance sole in the poses [m]",
       [](S& s) -> void* { return &s.pelvis_height; }},
      {"planned", "waist_pitch", Kind::kNumber, -0.5, 0.5, "waist pitch of the poses [rad]",
       [](S& s) -> void* { return &s.waist_pitch; }},
      {"planned", "stop_time", Kind::kNumber, 0.1, 10.0,
       "after the last stone: centre of mass to mid-feet [s]",
       [](S& s) -> void* { return &s.stop_time; }},
      {"planned", "dcm_correction_gain", Kind::kNumber, 0.0, 2.0,
       "share of each ξ prediction error carried into the later steps",
       [](S& s) -> void* { return &s.dcm_correction_gain; }},
      {"planned", "placement_range", Kind::kNumber, 0.0, 0.05,
       "foothold move that takes up the ξ miss, per axis [m]",
       [](S& s) -> void* { return &s.placement_range; }},
      {"planned", "placement_limit", Kind::kNumber, 0.0, 0.05,
       "the aim stays this near the target [m]", [](S& s) -> void* { return &s.placement_limit; }},
      {"planned", "landing_correction_gain", Kind::kNumber, 0.0, 2.0,
       "share of each touchdown error carried into the aim",
       [](S& s) -> void* { return &s.landing_correction_gain; }},
      {"planned", "dcm_feedback_rate", Kind::kNumber, 0.0, 100.0,
       "ξ feedback rate in single support [1/s]; 0: off",
       [](S& s) -> void* { return &s.dcm_feedback_rate; }},
      {"planned", "load_feedback_rate", Kind::kNumber, 0.0, 100.0,
       "ξ feedback rate in the load part [1/s]; 0: off",
       [](S& s) -> void* { return &s.load_feedback_rate; }},
      {"planned", "joint_limit_margin", Kind::kNumber, 0.0, 0.5,
       "the poses keep this far inside the joint ranges [rad]",
       [](S& s) -> void* { return &s.joint_limit_margin; }},
      {"planned", "samples", Kind::kInteger, 8, 200, "inverse-kinematics poses per reference",
       [](S& s) -> void* { return &s.samples; }},
      {"planned", "ik_iterations", Kind::kInteger, 1, 10000,
       "inverse-kinematics iterations per pose, at most",
       [](S& s) -> void* { return &s.ik_iterations; }},
      {"planned", "planning_iterations_per_tick", Kind::kInteger, 0, 1000000,
       "planning work per control tick; 0: all in the switch's tick",
       [](S& s) -> void* { return &s.planning_iterations_per_tick; }},
      {"planned", "swing_plan_lead", Kind::kNumber, 0.0, 0.1,
       "with a planning budget: the next swing is planned this long before the part before it ends "
       "[s]",
       [](S& s) -> void* { return &s.swing_plan_lead; }},
      // [controller.hzd]: the optimised gaits (sim/gait_steps.h).
      {"hzd", "entry_steps", Kind::kInteger, 1, 100, "planned steps from standing before the gait",
       [](S& s) -> void* { return &s.gait_entry_steps; }},
      {"hzd", "entry_pelvis_height", Kind::kNumber, 0.0, 1.1,
       "library: the pelvis height of the planned entry steps [m]; 0: planned.pelvis_height",
       [](S& s) -> void* { return &s.gait_entry_pelvis_height; }},
      {"hzd", "dcm_feedback_rate", Kind::kNumber, 0.0, 100.0,
       "ξ feedback rate about the gait's nominal ξ [1/s]; 0: pure tracking",
       [](S& s) -> void* { return &s.gait_dcm_feedback_rate; }},
      {"hzd", "impact_settle", Kind::kNumber, 0.0, 0.1,
       "the entry blend is taken again this long after a touchdown [s]",
       [](S& s) -> void* { return &s.gait_impact_settle; }},
      {"hzd", "hip_velocity", Kind::kBoolean, 0, 1, "y1 tracks the gait's own hip velocity",
       [](S& s) -> void* { return &s.gait_hip_velocity; }},
      {"hzd", "beta", Kind::kNumber, 0.0, 1000.0, "β of eq. (15) on the gait steps [1/s]",
       [](S& s) -> void* { return &s.gait_ecbf.beta; }},
      {"hzd", "gamma", Kind::kNumber, 0.0, 1000.0, "γd of eq. (25) on the gait steps [1/s]",
       [](S& s) -> void* { return &s.gait_ecbf.gamma; }},
      {"hzd", "barrier_frame_at_entry", Kind::kBoolean, 0, 1,
       "the gait steps' barriers keep the stance sole's place and heading of lift-off",
       [](S& s) -> void* { return &s.gait_barrier_frame_at_entry; }},
      {"hzd", "stance_damping", Kind::kNumber, 0.0, 1000.0,
       "the gait steps' stance soles are brought to rest at this rate [1/s]; 0: held at zero "
       "acceleration",
       [](S& s) -> void* { return &s.gait_stance_damping; }},
      {"hzd", "barrier_start_margin", Kind::kNumber, 0.0, 1.0,
       "O3, O4 pass this far from the lift-off point on the gait steps [m]",
       [](S& s) -> void* { return &s.gait_barrier_start_margin; }},
      {"hzd", "width_min_radius", Kind::kNumber, 0.01, 100.0,
       "the largest R4 on the gait steps [m]",
       [](S& s) -> void* { return &s.gait_barrier_width_min_radius; }},
      {"hzd", "cop_half_width", Kind::kNumber, 0.0, 0.1,
       "the QP's bound on the centre of pressure across the sole in the gait modes, their "
       "planned entry steps too (in place of qp.cop_half_width) [m]",
       [](S& s) -> void* { return &s.gait_cop_half_width; }},
      {"hzd", "underrun", Kind::kNumber, 0.0, 1.0,
       "how far behind τ = 0 the curves go back along their start tangents",
       [](S& s) -> void* { return &s.gait_underrun; }},
      {"hzd", "placement_gain_x", Kind::kNumber, 0.0, 2.0,
       "share of the ξ error (x) added to the landing",
       [](S& s) -> void* { return &s.gait_placement_gain.x(); }},
      {"hzd", "placement_gain_y", Kind::kNumber, 0.0, 2.0,
       "share of the ξ error (y) added to the landing",
       [](S& s) -> void* { return &s.gait_placement_gain.y(); }},
  };
}

// The number of single-character edits between a and b (Levenshtein), for "did you mean".
size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// " (did you mean <nearest>?)" when a key of `table` is within two edits of `key`.
std::string Suggestion(const std::string& table, const std::string& key) {
  const char* best = nullptr;
  size_t best_distance = 3;
  for (const ControllerSetting& s : ControllerSettingTable()) {
    if (table != s.table) continue;
    const size_t distance = EditDistance(key, s.key);
    if (distance < best_distance) {
      best_distance = distance;
      best = s.key;
    }
  }
  return best ? std::string(" (did you mean ") + best + "?)" : std::string();
}

std::string KnownTables() {
  std::string tables;
  for (const ControllerSetting& s : ControllerSettingTable()) {
    const std::string name = s.table;
    if (tables.find("[controller." + name + "]") == std::string::npos) {
      tables += (tables.empty() ? "" : ", ") + ("[controller." + name + "]");
    }
  }
  return tables;
}

}  // namespace

const std::vector<ControllerSetting>& ControllerSettingTable() {
  static const std::vector<ControllerSetting> table = MakeTable();
  return table;
}

void ApplyControllerSettings(const std::vector<ControllerSettingValue>& values,
                             WalkingControllerSettings* settings) {
  for (const ControllerSettingValue& v : values) {
    const std::string name = "controller." + v.table + "." + v.key;
    const ControllerSetting* found = nullptr;
    bool table_known = false;
    for (const ControllerSetting& s : ControllerSettingTable()) {
      if (v.table != s.table) continue;
      table_known = true;
      if (v.key == s.key) found = &s;
    }
    if (!table_known) {
      throw InputError(v.file, v.line, "controller." + v.table,
                       "unknown table; the tables are " + KnownTables());
    }
    if (!found) {
      throw InputError(v.file, v.line, name,
                       "unknown key" + Suggestion(v.table, v.key) +
                           "; docs/controller_settings.md lists every key");
    }
    void* field = found->field(*settings);
    using ValueKind = SettingKind;
    if (found->kind == Kind::kBoolean) {
      if (v.kind != ValueKind::kBoolean)
        throw InputError(v.file, v.line, name, "expected true or false");
      *static_cast<bool*>(field) = v.boolean;
      continue;
    }
    if (v.kind == ValueKind::kBoolean ||
        (found->kind == Kind::kInteger && v.kind != ValueKind::kInteger)) {
      throw InputError(v.file, v.line, name,
                       found->kind == Kind::kInteger ? "expected an integer" : "expected a number");
    }
    if (!std::isfinite(v.number) || v.number < found->min || v.number > found->max) {
      std::ostringstream what;
      what << "expected " << (found->kind == Kind::kInteger ? "an integer" : "a number") << " in ["
           << found->min << ", " << found->max << "], found " << v.number;
      throw InputError(v.file, v.line, name, what.str());
    }
    if (found->kind == Kind::kInteger) {
      *static_cast<int*>(field) = static_cast<int>(v.number);
    } else {
      *static_cast<double*>(field) = v.number;
    }
  }
}

nlohmann::json ControllerSettingsJson(const WalkingControllerSettings& settings) {
  WalkingControllerSettings copy = settings;  // the fields are reached through non-const pointers
  nlohmann::json j = nlohmann::json::object();
  for (const ControllerSetting& s : ControllerSettingTable()) {
    void* field = s.field(copy);
    nlohmann::json& value = j[s.table][s.key];
    switch (s.kind) {
      case Kind::kBoolean:
        value = *static_cast<bool*>(field);
        break;
      case Kind::kInteger:
        value = *static_cast<int*>(field);
        break;
      case Kind::kNumber:
        value = *static_cast<double*>(field);
        break;
    }
  }
  return j;
}

}  // namespace stonewalk
