// `stonewalk gait library`: the HZD gait optimisation (gait/gait_optimizer.h) over a grid of
// step length × step width at one speed, each gait warm-started from a converged neighbour
// (continuation). The controller interpolates the grid per step (gait_files/gait_library.h).
//
// The config is a gait config (gait/gait_config.h, every table but [target]'s step) plus a
// [library] table:
//   step_lengths = [...]   grid [m], strictly increasing
//   step_widths  = [...]   grid [m], strictly increasing
//   continuation           start from a converged neighbour (true) or the walking pattern
//   warm_start_barrier     IPOPT mu_init for the warm-started solves
//   max_torso_lean         accept a gait only if the torso stays this close to upright [rad]
//   max_violation          ... and IPOPT's final constraint violation is at most this [SI]
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gait/gait_config.h"
#include "gait/gait_optimizer.h"

namespace stonewalk::gait {

struct GaitLibraryConfig {
  GaitConfig gait;                   // settings of every gait; target step set per grid node
  std::vector<double> step_lengths;  // [m]
  std::vector<double> step_widths;   // [m]
  // Start each node from a converged neighbour's solution (continuation); false: from the
  // walking pattern of its own step (gait/initial_guess.h).
  bool continuation = true;
  double warm_start_barrier = 1e-3;
  double max_torso_lean = 0.15;  // [rad]
  double max_violation = 1e-6;   // [SI]
};

// InputError naming file, line and key for an unknown key, a value out of range, or a grid
// that is not strictly increasing.
GaitLibraryConfig LoadGaitLibraryConfig(const std::string& path);

// One grid node in the continuation order: its indices and the earlier node of the order
// (an index into it) whose solution starts it; -1 starts from the walking pattern.
struct ContinuationNode {
  int length_index = 0;
  int width_index = 0;
  int parent = -1;
};

// Breadth-first over the grid from the node nearest the config's own target step, so that
// every node after the first has a grid neighbour solved before it.
std::vector<ContinuationNode> ContinuationOrder(const GaitLibraryConfig& config);

// The config of one grid node.
GaitConfig NodeConfig(const GaitLibraryConfig& config, int length_index, int width_index);

// What a library gait must be beyond converging: the torso's largest angle from upright
// over the nodes (world z of the torso body against the vertical) and the smallest knee
// angle (negative is hyperextension), both measured on the model.
struct GaitPosture {
  double max_torso_lean = 0.0;  // [rad]
  double min_knee = 0.0;        // [rad]
};
GaitPosture MeasurePosture(const nlohmann::json& gait, const std::string& model_path);

// Empty when `result` is fit for the library: Solve_Succeeded, violation ≤ max_violation,
// the achieved step within 1 mm of the target, torso within max_torso_lean, no knee
// hyperextension; otherwise why not.
std::string RejectionReason(const GaitLibraryConfig& config, const GaitConfig& node,
                            const GaitResult& result, const GaitPosture& posture);

}  // namespace stonewalk::gait
