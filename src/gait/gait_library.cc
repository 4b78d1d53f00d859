#include "gait/gait_library.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <set>
#include <sstream>

#include "core/error.h"
#include "model/joint_map.h"
#include "model/model.h"

namespace stonewalk::gait {
namespace {

int LineOf(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

std::vector<double> ReadGrid(const toml::table& library, const char* key, double lo, double hi,
                             const std::string& path, int table_line) {
  const std::string name = std::string("library.") + key;
  const toml::node* node = library.get(key);
  if (!node) throw InputError(path, table_line, name, "missing (a list of numbers)");
  const toml::array* list = node->as_array();
  if (!list || list->size() < 2)
    throw InputError(path, LineOf(*node), name, "expected a list of at least two numbers");
  std::vector<double> grid;
  for (const toml::node& item : *list) {
    if (!item.is_number()) throw InputError(path, LineOf(item), name, "expected numbers");
    const double value =
        item.is_integer() ? static_cast<double>(*item.value<int64_t>()) : *item.value<double>();
    if (!std::isfinite(value) || value < lo || value > hi) {
      std::ostringstream what;
      what << "expected values in [" << lo << ", " << hi << "], found " << value;
      throw InputError(path, LineOf(item), name, what.str());
    }
    if (!grid.empty() && value <= grid.back())
      throw InputError(path, LineOf(item), name, "must be strictly increasing");
    grid.push_back(value);
  }
  return grid;
}

double ReadNumber(const toml::table& library, const char* key, double lo, double hi,
                  double fallback, const std::string& path) {
  const toml::node* node = library.get(key);
  if (!node) return fallback;
  const std::string name = std::string("library.") + key;
  if (!node->is_number()) throw InputError(path, LineOf(*node), name, "expected a number");
  const double value =
      node->is_integer() ? static_cast<double>(*node->value<int64_t>()) : *node->value<double>();
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream what;
    what << "expected a number in [" << lo << ", " << hi << "], found " << value;
    throw InputError(path, LineOf(*node), name, what.str());
  }
  return value;
}

}  // namespace

GaitLibraryConfig LoadGaitLibraryConfig(const std::string& path) {
  const toml::table root = ParseTomlFile(path, "gait library config");
  GaitLibraryConfig config;
  config.gait = ParseGaitConfig(root, path, {"library"});
  const toml::node* node = root.get("library");
  if (!node) throw InputError(path, 0, "library", "missing table [library] (the grid)");
  const toml::table* library = node->as_table();
  if (!library) throw InputError(path, LineOf(*node), "library", "expected a table");
  const std::set<std::string> known = {"step_lengths",       "step_widths",    "continuation",
                                       "warm_start_barrier", "max_torso_lean", "max_violation"};
  for (const auto& [key, value] : *library) {
    if (!known.count(std::string(key.str()))) {
      throw InputError(path, LineOf(value), "library." + std::string(key.str()), "unknown key");
    }
  }
  config.step_lengths = ReadGrid(*library, "step_lengths", 0.05, 0.8, path, LineOf(*node));
  config.step_widths = ReadGrid(*library, "step_widths", 0.05, 0.5, path, LineOf(*node));
  if (const toml::node* continuation = library->get("continuation")) {
    if (!continuation->is_boolean()) {
      throw InputError(path, LineOf(*continuation), "library.continuation",
                       "expected true or false");
    }
    config.continuation = *continuation->value<bool>();
  }
  config.warm_start_barrier =
      ReadNumber(*library, "warm_start_barrier", 1e-9, 1.0, config.warm_start_barrier, path);
  config.max_torso_lean =
      ReadNumber(*library, "max_torso_lean", 0.0, 1.0, config.max_torso_lean, path);
  config.max_violation =
      ReadNumber(*library, "max_violation", 1e-12, 1.0, config.max_violation, path);
  // Every grid step must leave single support at least 20 % of its step time (as in a gait config).
  const double shortest_step_time = config.step_lengths.front() / config.gait.target.speed;
  if (config.gait.domains.ds_duration >= 0.8 * shortest_step_time) {
    throw InputError(path, 0, "library.step_lengths",
                     "the shortest step leaves single support less than 20% of its step time");
  }
  return config;
}

GaitConfig NodeConfig(const GaitLibraryConfig& config, int length_index, int width_index) {
  GaitConfig node = config.gait;
  node.target.step_length = config.step_lengths.at(static_cast<size_t>(length_index));
  node.target.step_width = config.step_widths.at(static_cast<size_t>(width_index));
  return node;
}

std::vector<ContinuationNode> ContinuationOrder(const GaitLibraryConfig& config) {
  const int lengths = static_cast<int>(config.step_lengths.size());
  const int widths = static_cast<int>(config.step_widths.size());
  auto nearest = [](const std::vector<double>& grid, double value) {
    int best = 0;
    for (int i = 1; i < static_cast<int>(grid.size()); ++i) {
      if (std::abs(grid[static_cast<size_t>(i)] - value) <
          std::abs(grid[static_cast<size_t>(best)] - value))
        best = i;
    }
    return best;
  };
  std::vector<int> position(static_cast<size_t>(lengths * widths),
                            -1);  // node → index in the order
  std::vector<ContinuationNode> order;
  std::deque<int> queue;
  const int first = nearest(config.step_lengths, config.gait.target.step_length) * widths +
                    nearest(config.step_widths, config.gait.target.step_width);
  order.push_back({first / widths, first % widths, -1});
  position[static_cast<size_t>(first)] = 0;
  queue.push_back(first);
  // Width neighbours before length neighbours: a width change moves the gait less.
  const int moves[4][2] = {{0, 1}, {0, -1}, {1, 0}, {-1, 0}};
  while (!queue.empty()) {
    const int node = queue.front();
    queue.pop_front();
    for (const auto& move : moves) {
      const int i = node / widths + move[0], j = node % widths + move[1];
      if (i < 0 || i >= lengths || j < 0 || j >= widths) continue;
      const int next = i * widths + j;
      if (position[static_cast<size_t>(next)] >= 0) continue;
      position[static_cast<size_t>(next)] = static_cast<int>(order.size());
      order.push_back({i, j, position[static_cast<size_t>(node)]});
      queue.push_back(next);
    }
  }
  return order;
}

GaitPosture MeasurePosture(const nlohmann::json& gait, const std::string& model_path) {
  const ModelPtr model = LoadModel(model_path.empty() ? DefaultModelPath() : model_path);
  const DataPtr data = MakeData(model.get());
  const JointMap map = MakeJointMap(model.get());
  const int torso = mj_name2id(model.get(), mjOBJ_BODY, "torso");
  if (torso < 0) throw InputError(model_path, 0, "torso", "the model has no body named torso");
  GaitPosture posture;
  posture.min_knee = std::numeric_limits<double>::infinity();
  for (const char* domain : {"ds", "ss"}) {
    for (const auto& qpos : gait["domains"][domain]["nodes"]["qpos"]) {
      const std::vector<double> q = qpos.get<std::vector<double>>();
      std::copy(q.begin(), q.end(), data->qpos);
      mj_kinematics(model.get(), data.get());
      const double up = std::clamp(data->xmat[9 * torso + 8], -1.0, 1.0);  // R_zz
      posture.max_torso_lean = std::max(posture.max_torso_lean, std::acos(up));
      for (Joint knee : {kLeftKneePitch, kRightKneePitch}) {
        posture.min_knee = std::min(posture.min_knee, q[static_cast<size_t>(map.qpos[knee])]);
      }
    }
  }
  return posture;
}

std::string RejectionReason(const GaitLibraryConfig& config, const GaitConfig& node,
                            const GaitResult& result, const GaitPosture& posture) {
  std::ostringstream why;
  if (!result.converged) {
    why << "IPOPT " << result.status << " after " << result.iterations << " iterations";
    if (result.wall_time_exceeded) why << " (wall-time limit)";
    why << ", violation " << result.constraint_violation << " (" << result.worst_constraint << ")";
    return why.str();
  }
  if (result.constraint_violation > config.max_violation) {
    why << "constraint violation " << result.constraint_violation << " > " << config.max_violation
        << " (" << result.worst_constraint << ")";
    return why.str();
  }
  const double length = result.gait["achieved"]["step_length"].get<double>();
  const double width = result.gait["achieved"]["step_width"].get<double>();
  if (std::abs(length - node.target.step_length) > 1e-3 ||
      std::abs(width - node.target.step_width) > 1e-3) {
    why << "achieved step " << length << " x " << width << " m is not the target";
    return why.str();
  }
  if (posture.max_torso_lean > config.max_torso_lean) {
    why << "torso leans " << posture.max_torso_lean << " rad > " << config.max_torso_lean;
    return why.str();
  }
  if (posture.min_knee < -1e-6) {
    why << "knee hyperextended to " << posture.min_knee << " rad";
    return why.str();
  }
  return {};
}

}  // namespace stonewalk::gait
