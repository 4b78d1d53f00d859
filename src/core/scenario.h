// A scenario: what the robot walks over, how fast, and how the run is rendered.
// Filled from a TOML file (docs/method.md §7 keys) or from a built-in name; every field has a
// default, unknown keys and out-of-range values are InputErrors naming file:line:key.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/walking_terms.h"

namespace stonewalk {

struct Range {
  double min = 0.0;
  double max = 0.0;
};

struct WalkSettings {
  double speed = 0.6;  // desired forward hip velocity vd [m/s] (paper §VI)
  int steps = 20;      // number of steps, one stone each
};

struct TerrainSettings {
  std::uint64_t seed = 1;      // seed of the course generator
  double tolerance = 0.025;    // half-size of the foothold window [m], eq. (37)
  Range length{0.366, 0.366};  // per-step length ld, uniform in [min, max] [m]
  Range width{0.233, 0.233};   // per-step width wd, uniform in [min, max] [m]
  // Explicit (length, width) per step; when non-empty it replaces the ranges and
  // sets the number of steps.
  std::vector<std::array<double, 2>> targets;
};

// What a controller setting holds: a number, an integer or a boolean.
enum class SettingKind { kNumber, kInteger, kBoolean };

// One value of a [controller.<table>] table, as the scenario file gives it.
struct ControllerSettingValue {
  std::string table;  // e.g. "planned"
  std::string key;    // e.g. "samples"
  SettingKind kind = SettingKind::kNumber;
  double number = 0.0;  // kNumber and kInteger
  bool boolean = false;
  std::string file;
  int line = 0;
};

struct ControllerChoice {
  // "planned": each step planned by the linear inverted pendulum; "gait": the optimised
  // HZD gait models/durus/gait_nominal.json after the planned first steps; "library": per
  // step the gait interpolated from the gait library models/durus/gait_library.json for
  // that step's length and width.
  ReferenceKind reference = ReferenceKind::kPlanned;
  // "gait": the gait file to track instead of the shipped one; "library": the library
  // file. A relative path is read from the scenario file's directory. Empty: shipped.
  std::string gait;
  std::string library;
  // The step barriers h1..h4 (ECBF rows, eq. (16) with (24)) on every step.
  bool barriers = true;
  // "gait", "library": the additions to the paper's tracking, each switchable for
  // ablation. dcm_feedback: the ξ feedback on the stance centre of pressure (y1 and the
  // stance ankle roll leave the CLF); swing_placement: the swing landing moved onto the
  // stone (and by a share of the ξ error) through the swing slope and leg roll.
  // "library" only (an error with another reference): phase_from_entry: each gait
  // domain's τ runs from the δp_hip measured when it begins; early_unload: the swing
  // begins once the hip has passed the double support's end; transition_blend: each swing
  // goes from the gait of the step just made to the gait of the step ahead; monotone_phase:
  // within a domain τ never goes back (where δp_hip falls behind the furthest τ reached,
  // the desired outputs hold there); step_preview: each single support steers ξ across
  // toward what the next step's width asks for at its impact (one step of preview).
  bool dcm_feedback = true;
  bool swing_placement = true;
  bool phase_from_entry = false;
  bool early_unload = true;
  bool transition_blend = true;
  bool monotone_phase = false;
  bool step_preview = true;
  // The keys of the [controller.<table>] tables, in file order: each sets one of the
  // walking controller's settings (docs/controller_settings.md). Their names and ranges
  // are checked where the settings are made (ApplyControllerSettings), not here.
  std::vector<ControllerSettingValue> settings;
};

// [model]: how the simulated robot differs from the model the controller uses (which
// stays nominal). Each 1 (friction 1.0, the soles' own) is the nominal model.
struct ModelMismatch {
  double mass_scale = 1.0;              // the torso's mass and inertia
  double friction = 1.0;                // the soles' sliding friction coefficient
  double spring_stiffness_scale = 1.0;  // both foot springs
  double torque_limit_scale = 1.0;      // every motor's torque limit (the QP keeps its own)
  bool nominal() const {
    return mass_scale == 1.0 && friction == 1.0 && spring_stiffness_scale == 1.0 &&
           torque_limit_scale == 1.0;
  }
};

// [sensing]: what the controller sees of the simulated state.
struct SensingSettings {
  int latency_ticks = 0;     // the state the controller reads is this many control ticks old
  double joint_noise = 0.0;  // σ of Gaussian noise on every hinge angle [rad], seeded
  double imu_noise = 0.0;    // σ of a random pelvis rotation about each axis [rad], seeded
  bool exact() const { return latency_ticks == 0 && joint_noise == 0.0 && imu_noise == 0.0; }
};

struct RenderSettings {
  int width = 1280;   // video and snapshot width [px]
  int height = 720;   // video and snapshot height [px]
  double fps = 30.0;  // video frames per simulated second
};

// A push on the pelvis (a scripted disturbance): a constant world-frame force applied
// at the pelvis origin from time t for `duration` seconds.
struct Push {
  double t = 0.0;                 // start [s]
  std::array<double, 3> force{};  // [N], world x, y, z
  double duration = 0.1;          // [s]
};

// A scripted corruption of the simulated state ([[inject]], a testing aid for the
// fault handling): at the first control tick at or after t, entry `index` of qpos or
// qvel is overwritten with `value` (NaN and infinities allowed), once.
struct Injection {
  double t = 0.0;     // [s]
  std::string state;  // "qpos" or "qvel"
  int index = 0;      // checked against the model when the run starts
  double value = 0.0;
};

struct Scenario {
  std::string name;    // built-in name or file stem
  std::string source;  // "builtin:<name>" or the file path
  WalkSettings walk;
  TerrainSettings terrain;
  RenderSettings render;
  ControllerChoice controller;        // [controller]
  ModelMismatch model;                // [model]
  SensingSettings sensing;            // [sensing]
  std::vector<Push> pushes;           // [[push]] tables, in time order
  std::vector<Injection> injections;  // [[inject]] tables, in time order
};

// Names of the built-in scenarios, in demo order.
const std::vector<std::string>& BuiltinScenarioNames();

// Parses TOML text; `file` is used in error messages only.
Scenario ParseScenario(const std::string& toml_text, const std::string& file);

// A built-in name (flat, case1, ...) or a path to a .toml file.
Scenario LoadScenario(const std::string& name_or_path);

}  // namespace stonewalk
