// The gait file (format stonewalk-gait-1, e.g. models/durus/gait_nominal.json): one
// optimised HZD step, written by `stonewalk gait optimize` (GaitFileJson) and read into the
// controller's GaitReference (ReadGaitFile, ParseGait).
//
// The file's outputs are those of src/gait/gait_outputs.h; the controller's are those of
// control/virtual_constraints.h. Both use the same row order, the same δp_hip and
// swing slope and a left stance foot (the controller relabels a right one), but the
// swing-sole orientation rows differ in scale: the file writes raw differences of sole
// points (roll: inner − outer height over the sole's width 2·half_width; pitch and yaw:
// toe − heel height and lateral offset over its length 2·half_length), the controller
// the same differences per metre of separation. ReadGaitFile divides those rows of α by
// the separations. tests/gait/gait_reference_test.cc checks both definitions agree at every
// node of the shipped file.
#pragma once

#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "control/virtual_constraints.h"
#include "model/joint_map.h"

namespace stonewalk {

// The sole the orientation outputs are measured on (the model's left_foot box).
struct SoleSize {
  double half_length = 0.0;  // [m]
  double half_width = 0.0;   // [m]
};

// One domain's collocation nodes as the file stores them (MuJoCo coordinates, left
// stance, the stance sole at the origin).
struct GaitNodes {
  std::vector<double> t;              // time from the domain's start [s]
  std::vector<Eigen::VectorXd> qpos;  // nq each
  std::vector<Eigen::VectorXd> qvel;  // nv each
  // The contact wrench on each sole in contact, [f; m] in world axes about the sole
  // centre: 12 in ds (the stance sole, then the trailing one), 6 in ss.
  std::vector<Eigen::VectorXd> wrench;
};

struct GaitFile {
  GaitReference reference;         // PhaseSource::kHipPosition, the controller's output scaling
  LegLengths legs;                 // the file's leg_geometry
  double step_length = 0.0;        // achieved, sole to sole [m]
  double step_width = 0.0;         // [m]
  double step_time = 0.0;          // ds + ss duration [s]
  std::array<GaitNodes, 2> nodes;  // by Domain
  Eigen::VectorXd fixed_point_qpos, fixed_point_qvel;  // the ds start (post-impact) state
};

// One domain of a gait as the optimiser hands it to the file (left stance, MuJoCo
// coordinates, the sole-point scaling of the swing-sole rows).
struct GaitDomainRecord {
  double duration = 0.0;                        // [s]
  std::vector<std::string> outputs;             // output names in row order
  std::vector<Eigen::VectorXd> alpha;           // one row of 8 Bézier coefficients per output
  double hip_start = 0.0, hip_end = 0.0;        // δp_hip where τ is 0 and 1 [m]
  std::vector<double> t;                        // node times from the step's start [s]
  std::vector<Eigen::VectorXd> qpos, qvel;      // per node
  std::vector<Eigen::VectorXd> ctrl;            // per node, the 15 motor torques [N·m]
  std::vector<Eigen::VectorXd> wrench;          // per node, as GaitNodes::wrench
  std::vector<double> swing_spring_stop_force;  // per node; empty: not written [N]
};

// Everything a gait file holds, as `stonewalk gait optimize` writes it.
struct GaitRecord {
  double vd = 0.0;                                     // [m/s]
  LegLengths legs;                                     // ankle, calf, thigh [m]
  double step_time = 0.0;                              // ds + ss [s]
  std::array<GaitDomainRecord, 2> domains;             // by Domain
  Eigen::VectorXd fixed_point_qpos, fixed_point_qvel;  // the ds start (post-impact) state
  Eigen::VectorXd pre_impact_qpos, pre_impact_qvel;    // the ss end
  Eigen::VectorXd post_impact_qvel;                    // after the plastic impact
  Eigen::VectorXd impact_impulse;                      // 12: both soles' [f; m] impulses
  double step_length = 0.0, step_width = 0.0;          // achieved, sole to sole [m]
  double speed = 0.0;                                  // step_length / step_time [m/s]
  double cost_of_transport = 0.0;
  double max_abs_torque = 0.0;        // over every node [N·m]
  nlohmann::json optimizer_settings;  // the settings the gait was optimised with
};

// The gait file's JSON for `gait` (ParseGait reads it back).
nlohmann::json GaitFileJson(const GaitRecord& gait);

// Divides the swing-sole rows of a single-support α written as sole-point differences
// (src/gait) by the points' separations, giving the controller's per-metre rows.
void ScaleSwingFootRows(const SoleSize& sole, Eigen::MatrixXd* single_support_alpha);

// Reads and checks a gait file. Throws InputError naming the file and the key (e.g.
// "domains.ss.alpha") for a missing, mistyped, wrongly sized or non-finite entry, a
// format other than stonewalk-gait-1, a Bézier order other than 7, a stance other than
// left, or outputs not in the controller's order; nq, nv size the node states.
GaitFile ReadGaitFile(const std::string& path, const SoleSize& sole, int nq, int nv);

// The same for a gait already parsed from `path`, at `key` inside it ("" for the whole
// file, e.g. "gaits[3]" in a gait library); errors name path and key.key.
GaitFile ParseGait(const nlohmann::json& gait, const std::string& path, const std::string& key,
                   const SoleSize& sole, int nq, int nv);

// Sets each domain's hip_velocity (control/virtual_constraints.h) to the least-squares
// 7th-order Bézier through δṗ_hip at the nodes against their τ: the optimiser holds the
// hip velocity only within a band about vd. `map` gives the nodes' joint addresses.
void FitHipVelocity(const JointMap& map, GaitFile* gait);

// The shipped gait, models/durus/gait_nominal.json in the source tree.
std::string DefaultGaitPath();

}  // namespace stonewalk
