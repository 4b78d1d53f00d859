#include "gait/gait_config.h"

#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"

namespace stonewalk::gait {
namespace {

int LineOf(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

// One table: checks its keys and reads numbers within limits.
class Table {
 public:
  Table(const toml::table& table, std::string name, const std::string& file,
        const std::set<std::string>& known)
      : table_(table), name_(std::move(name)), file_(file) {
    for (const auto& [key, node] : table_) {
      if (!known.count(std::string(key.str()))) {
        throw InputError(file_, LineOf(node), name_ + "." + std::string(key.str()), "unknown key");
      }
    }
  }

  void Number(const char* key, double lo, double hi, double* out) const {
    const toml::node* node = table_.get(key);
    if (!node) return;
    if (!node->is_number()) Fail(*node, key, "expected a number");
    const double value =
        node->is_integer() ? static_cast<double>(*node->value<int64_t>()) : *node->value<double>();
    if (!std::isfinite(value) || value < lo || value > hi) {
      std::ostringstream what;
      what << "expected a number in [" << lo << ", " << hi << "], found " << value;
      Fail(*node, key, what.str());
    }
    *out = value;
  }

  void Integer(const char* key, int lo, int hi, int* out) const {
    const toml::node* node = table_.get(key);
    if (!node) return;
    if (!node->is_integer()) Fail(*node, key, "expected an integer");
    const int64_t value = *node->value<int64_t>();
    if (value < lo || value > hi) {
      Fail(*node, key,
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
               "], found " + std::to_string(value));
    }
    *out = static_cast<int>(value);
  }

  void Boolean(const char* key, bool* out) const {
    const toml::node* node = table_.get(key);
    if (!node) return;
    if (!node->is_boolean()) Fail(*node, key, "expected true or false");
    *out = *node->value<bool>();
  }

  // Rejects `key` (present in the table) with `what` unless `ok`.
  void Require(bool ok, const char* key, const std::string& what) const {
    if (ok) return;
    const toml::node* node = table_.get(key);
    throw InputError(file_, node ? LineOf(*node) : 0, name_ + "." + key, what);
  }

  [[noreturn]] void Fail(const toml::node& node, const std::string& key,
                         const std::string& what) const {
    throw InputError(file_, LineOf(node), name_ + "." + key, what);
  }

 private:
  const toml::table& table_;
  std::string name_;
  const std::string& file_;
};

// The [bounds] keys, and their reading into `s`.
const std::set<std::string> kBoundKeys = {"torque",
                                          "friction",
                                          "cop_margin",
                                          "yaw_moment",
                                          "min_normal_force",
                                          "torso_angle",
                                          "impact_velocity_down",
                                          "impact_velocity_tangential",
                                          "swing_clearance",
                                          "hip_velocity_band",
                                          "pelvis_yaw",
                                          "pelvis_pitch",
                                          "waist_angle",
                                          "pelvis_forward_band",
                                          "pelvis_lateral_band",
                                          "max_normal_force",
                                          "joint_rate",
                                          "pelvis_vertical_rate",
                                          "pelvis_height_max",
                                          "pelvis_height_min"};

void ReadBounds(const Table& t, BoundSettings* bounds) {
  BoundSettings& s = *bounds;
  t.Number("torque", 1.0, 250.0, &s.torque);
  t.Number("friction", 0.05, 2.0, &s.friction);
  t.Number("cop_margin", 0.1, 1.0, &s.cop_margin);
  t.Number("yaw_moment", 0.0, 1.0, &s.yaw_moment);
  t.Number("min_normal_force", 0.0, 800.0, &s.min_normal_force);
  t.Number("torso_angle", 0.01, 1.0, &s.torso_angle);
  t.Number("impact_velocity_down", 0.0, 5.0, &s.impact_velocity_down);
  t.Number("impact_velocity_tangential", 0.0, 5.0, &s.impact_velocity_tangential);
  t.Number("swing_clearance", 0.0, 0.3, &s.swing_clearance);
  t.Number("hip_velocity_band", 0.01, 2.0, &s.hip_velocity_band);
  t.Number("pelvis_yaw", 0.001, 1.0, &s.pelvis_yaw);
  t.Number("pelvis_pitch", 0.001, 1.0, &s.pelvis_pitch);
  t.Number("waist_angle", 0.001, 1.0, &s.waist_angle);
  t.Number("pelvis_forward_band", 0.01, 1.0, &s.pelvis_forward_band);
  t.Number("pelvis_lateral_band", 0.01, 1.0, &s.pelvis_lateral_band);
  t.Number("max_normal_force", 100.0, 5000.0, &s.max_normal_force);
  t.Number("joint_rate", 0.5, 20.0, &s.joint_rate);
  t.Number("pelvis_vertical_rate", 0.01, 20.0, &s.pelvis_vertical_rate);
  t.Number("pelvis_height_max", 0.6, 1.3, &s.pelvis_height_max);
  t.Number("pelvis_height_min", 0.5, 1.3, &s.pelvis_height_min);
  t.Require(s.pelvis_height_min < s.pelvis_height_max, "pelvis_height_min",
            "must be below pelvis_height_max");
}

}  // namespace

toml::table ParseTomlFile(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", std::string("cannot read the ") + what);
  std::stringstream text;
  text << in.rdbuf();
  try {
    return toml::parse(text.str(), path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, static_cast<int>(e.source().begin.line), "",
                     "malformed TOML: " + std::string(e.description()));
  }
}

GaitConfig LoadGaitConfig(const std::string& path) {
  return ParseGaitConfig(ParseTomlFile(path, "gait config"), path, {});
}

GaitConfig ParseGaitConfig(const toml::table& root, const std::string& path,
                           const std::set<std::string>& other_tables) {
  std::set<std::string> tables = {"model", "target", "domains", "bounds",
                                  "cost",  "guess",  "solver"};
  tables.insert(other_tables.begin(), other_tables.end());
  for (const auto& [key, node] : root) {
    if (other_tables.count(std::string(key.str()))) continue;
    if (!tables.count(std::string(key.str()))) {
      throw InputError(path, LineOf(node), std::string(key.str()), "unknown key");
    }
    if (key.str() != "model" && !node.is_table()) {
      throw InputError(path, LineOf(node), std::string(key.str()), "expected a table");
    }
  }
  GaitConfig config;
  if (const toml::node* model = root.get("model")) {
    if (!model->is_string())
      throw InputError(path, LineOf(*model), "model", "expected a file name");
    config.model = *model->value<std::string>();
  }
  auto table = [&](const char* name, const std::set<std::string>& known) {
    static const toml::table empty;
    const toml::table* t = root.get_as<toml::table>(name);
    return Table(t ? *t : empty, name, path, known);
  };
  {
    auto& s = config.target;
    const Table t = table("target", {"speed", "step_length", "step_width"});
    t.Number("speed", 0.05, 2.0, &s.speed);
    t.Number("step_length", 0.05, 0.8, &s.step_length);
    t.Number("step_width", 0.05, 0.5, &s.step_width);
  }
  {
    auto& s = config.domains;
    const Table t = table("domains", {"ds_duration", "ds_intervals", "ss_intervals"});
    t.Number("ds_duration", 0.02, 1.0, &s.ds_duration);
    t.Integer("ds_intervals", 4, 50, &s.ds_intervals);
    t.Integer("ss_intervals", 4, 100, &s.ss_intervals);
  }
  ReadBounds(table("bounds", kBoundKeys), &config.bounds);
  {
    auto& s = config.cost;
    const Table t =
        table("cost", {"power_smoothing", "torque_regularisation", "acceleration_smoothing"});
    t.Number("power_smoothing", 1e-6, 100.0, &s.power_smoothing);
    t.Number("torque_regularisation", 0.0, 1.0, &s.torque_regularisation);
    t.Number("acceleration_smoothing", 0.0, 100.0, &s.acceleration_smoothing);
  }
  {
    auto& s = config.guess;
    const Table t =
        table("guess", {"pelvis_height", "pelvis_offset", "lateral_sway", "swing_height"});
    t.Number("pelvis_height", 0.7, 1.1, &s.pelvis_height);
    t.Number("pelvis_offset", -0.2, 0.2, &s.pelvis_offset);
    t.Number("lateral_sway", 0.0, 0.1, &s.lateral_sway);
    t.Number("swing_height", 0.0, 0.3, &s.swing_height);
  }
  {
    auto& s = config.solver;
    const Table t = table(
        "solver", {"max_iterations", "tolerance", "constraint_tolerance", "max_wall_time",
                   "threads", "fd_step", "central_differences", "lbfgs_history", "print_every"});
    t.Integer("max_iterations", 1, 100000, &s.max_iterations);
    t.Number("tolerance", 1e-12, 1.0, &s.tolerance);
    t.Number("constraint_tolerance", 1e-12, 1.0, &s.constraint_tolerance);
    t.Number("max_wall_time", 1.0, 1e5, &s.max_wall_time);
    t.Integer("threads", 1, 2, &s.threads);
    t.Number("fd_step", 1e-10, 1e-2, &s.fd_step);
    t.Integer("print_every", 1, 100000, &s.print_every);
    t.Integer("lbfgs_history", 1, 200, &s.lbfgs_history);
    t.Boolean("central_differences", &s.central_differences);
  }
  const double step_time = config.target.step_length / config.target.speed;
  if (config.domains.ds_duration >= 0.8 * step_time) {
    throw InputError(path, 0, "domains.ds_duration",
                     "must leave single support at least 20% of the step time");
  }
  return config;
}

}  // namespace stonewalk::gait
