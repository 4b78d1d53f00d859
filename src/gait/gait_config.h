// Settings of the HZD gait optimisation (docs/method.md §4), one struct per TOML table of
// models/durus/gait_config.toml. Every field has the shipped default; LoadGaitConfig
// reads a file, rejecting unknown keys and out-of-range values with an InputError that
// names file:line:key.
#pragma once

#include <toml++/toml.h>

#include <limits>
#include <set>
#include <string>

namespace stonewalk::gait {

struct TargetSettings {
  double speed = 0.6;          // vd, forward speed of the gait [m/s]
  double step_length = 0.366;  // stance sole to landed sole, forward [m]
  double step_width = 0.233;   // stance sole to landed sole, lateral [m]
};

struct DomainSettings {
  double ds_duration = 0.1;  // double support time; single support = step time − this [s]
  int ds_intervals = 4;      // Hermite–Simpson intervals in ds (2n+1 nodes)
  int ss_intervals = 10;     // Hermite–Simpson intervals in ss
};

inline constexpr double kNoBound = std::numeric_limits<double>::infinity();

struct BoundSettings {
  double torque = 250.0;                    // |u| limit per motor [N·m]
  double friction = 0.6;                    // friction pyramid |fx|, |fy| ≤ μ fz
  double cop_margin = 0.8;                  // CoP within this fraction of the sole half-sizes
  double yaw_moment = 0.05;                 // |mz| ≤ this · fz [m]
  double min_normal_force = 20.0;           // stance normal force in single support [N]
  double torso_angle = 0.2;                 // |pelvis roll|, |pitch|, |yaw| [rad]
  double impact_velocity_down = 0.6;        // swing sole vertical speed at touchdown [m/s]
  double impact_velocity_tangential = 0.3;  // swing sole horizontal speed at touchdown [m/s]
  double swing_clearance = 0.05;   // swing sole height at mid-swing, profile (4σ(1−σ))² [m]
  double hip_velocity_band = 0.3;  // |δṗ_hip − vd| at every node [m/s]
  // Bounds that keep the orbit an ordinary walk; absent from a file (infinite) they are off.
  double pelvis_yaw = kNoBound;    // |pelvis yaw|, where tighter than torso_angle [rad]
  double pelvis_pitch = kNoBound;  // |pelvis pitch|, where tighter than torso_angle [rad]
  double waist_angle = kNoBound;   // |waist yaw|, |roll|, |pitch|, inside the joint ranges [rad]
  double pelvis_forward_band =
      kNoBound;  // |x_pelvis − (−L/2 + vd·t)| from the stance sole, t from ds start [m]
  double pelvis_lateral_band = kNoBound;  // |y_pelvis + W/2| from the stance sole [m]
  double max_normal_force = kNoBound;     // per sole in contact, every node [N]
  double joint_rate = 20.0;               // |q̇| of the actuated joints [rad/s]
  double pelvis_vertical_rate = 20.0;     // |ż_pelvis| [m/s]
  double pelvis_height_max = kNoBound;    // pelvis origin above the stance sole, every node [m]
  double pelvis_height_min = -kNoBound;   // the same from below [m]
};

struct CostSettings {
  double power_smoothing = 1.0;         // ε in √(p² + ε²) ≈ |p| for joint power p [W]
  double torque_regularisation = 1e-4;  // weight of ∫|u|² dt / (m g L), numerical only
  // Weight of Σ h |a_m − (a_0 + a_1)/2|² / (m g L) over the intervals: damps the node-to-node
  // zig-zag of q̈, torques and forces that the defects cannot see (gait/collocation.h).
  double acceleration_smoothing = 0.0;
};

struct GuessSettings {
  double pelvis_height = 0.98;  // constant pelvis height of the pattern [m]
  double pelvis_offset = 0.0;   // pelvis ahead of the feet's midpoint [m]
  double lateral_sway = 0.03;   // pelvis sway toward the stance foot, amplitude [m]
  double swing_height = 0.06;   // swing sole apex of the pattern [m]
};

struct SolverSettings {
  int max_iterations = 3000;
  double tolerance = 1e-4;             // IPOPT tol (scaled NLP error)
  double constraint_tolerance = 1e-8;  // IPOPT constr_viol_tol (unscaled) [SI]
  double max_wall_time = 600.0;        // wall-clock limit, set-up included (per iteration) [s]
  int threads = 2;                     // Jacobian and constraint evaluation threads
  double fd_step = 1e-7;               // difference step in scaled variables
  bool central_differences = false;    // central (2 evaluations per variable) or forward
  int lbfgs_history = 20;              // IPOPT limited_memory_max_history
  int print_every = 10;                // progress line every this many iterations
};

struct GaitConfig {
  std::string model;  // MJCF path; empty = models/durus/durus.xml
  TargetSettings target;
  DomainSettings domains;
  BoundSettings bounds;
  CostSettings cost;
  GuessSettings guess;
  SolverSettings solver;
};

GaitConfig LoadGaitConfig(const std::string& path);

// The same from a parsed TOML document; the root tables named in other_tables belong to
// the caller (e.g. the gait library's [library]) and are skipped here.
GaitConfig ParseGaitConfig(const toml::table& root, const std::string& path,
                           const std::set<std::string>& other_tables);

// Parses a TOML file; InputError naming file and line for an unreadable or malformed one
// (`what` names the file's kind in the message).
toml::table ParseTomlFile(const std::string& path, const char* what);

}  // namespace stonewalk::gait
