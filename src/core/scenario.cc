#include "core/scenario.h"

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "core/builtin_scenarios.h"
#include "core/error.h"

namespace stonewalk {
namespace {

int LineOf(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

// Reads the keys of one TOML table, reporting unknown ones and wrong types.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string prefix, const std::string& file,
              std::set<std::string> known)
      : table_(table), prefix_(std::move(prefix)), file_(file) {
    for (const auto& [key, node] : table_) {
      if (!known.count(std::string(key.str()))) {
        throw InputError(file_, LineOf(node), prefix_ + std::string(key.str()), "unknown key");
      }
    }
  }

  const toml::node* find(const std::string& key) const { return table_.get(key); }

  double number(const std::string& key, double fallback, double lo, double hi) const {
    const toml::node* node = find(key);
    if (!node) return fallback;
    if (!node->is_number()) fail(*node, key, "expected a number");
    const double value = node->is_integer() ? static_cast<double>(*node->value<int64_t>())
                                            : *node->value<double>();
    if (!std::isfinite(value) || value < lo || value > hi) {
      std::ostringstream what;
      what << "expected a number in [" << lo << ", " << hi << "], found " << value;
      fail(*node, key, what.str());
    }
    return value;
  }

  int64_t integer(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const {
    const toml::node* node = find(key);
    if (!node) return fallback;
    if (!node->is_integer()) fail(*node, key, "expected an integer");
    const int64_t value = *node->value<int64_t>();
    if (value < lo || value > hi) {
      fail(*node, key,
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
               "], found " + std::to_string(value));
    }
    return value;
  }

  Range range(const std::string& key, Range fallback, double lo, double hi) const {
    const toml::node* node = find(key);
    if (!node) return fallback;
    if (!node->is_table()) fail(*node, key, "expected a table {min = .., max = ..}");
    TableReader sub(*node->as_table(), prefix_ + key + ".", file_, {"min", "max"});
    if (!sub.find("min") || !sub.find("max")) fail(*node, key, "needs both min and max");
    Range r{sub.number("min", 0, lo, hi), sub.number("max", 0, lo, hi)};
    if (r.min > r.max) fail(*node, key, "min is greater than max");
    return r;
  }

  [[noreturn]] void fail(const toml::node& node, const std::string& key,
                         const std::string& what) const {
    throw InputError(file_, LineOf(node), prefix_ + key, what);
  }

  const std::string& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }

 private:
  const toml::table& table_;
  std::string prefix_;
  const std::string& file_;
};

// Length and width limits: beyond them no stone layout or gait makes sense.
constexpr double kMinLength = 0.05, kMaxLength = 1.2;
constexpr double kMinWidth = 0.0, kMaxWidth = 0.6;
constexpr int64_t kMaxSteps = 10000;

std::vector<std::array<double, 2>> ReadTargets(const TableReader& terrain) {
  std::vector<std::array<double, 2>> targets;
  const toml::node* node = terrain.find("targets");
  if (!node) return targets;
  const std::string key = terrain.prefix() + "targets";
  if (!node->is_array()) throw InputError(terrain.file(), LineOf(*node), key, "expected an array");
  const toml::array& list = *node->as_array();
  if (list.empty() || list.size() > static_cast<size_t>(kMaxSteps)) {
    throw InputError(terrain.file(), LineOf(*node), key,
                     "expected 1 to " + std::to_string(kMaxSteps) + " [length, width] pairs");
  }
  for (size_t i = 0; i < list.size(); ++i) {
    const toml::node& item = list[i];
    const std::string item_key = key + "[" + std::to_string(i) + "]";
    const toml::array* pair = item.as_array();
    if (!pair || pair->size() != 2 || !(*pair)[0].is_number() || !(*pair)[1].is_number()) {
      throw InputError(terrain.file(), LineOf(item), item_key,
                       "expected [length, width] with two numbers");
    }
    std::array<double, 2> target{};
    for (int j = 0; j < 2; ++j) {
      const toml::node& v = (*pair)[static_cast<size_t>(j)];
      target[j] = v.is_integer() ? static_cast<double>(*v.value<int64_t>()) : *v.value<double>();
    }
    const bool length_ok = std::isfinite(target[0]) && target[0] >= kMinLength && target[0] <= kMaxLength;
    const bool width_ok = std::isfinite(target[1]) && target[1] >= kMinWidth && target[1] <= kMaxWidth;
    if (!length_ok || !width_ok) {
      std::ostringstream what;
      what << "length must be in [" << kMinLength << ", " << kMaxLength << "] and width in ["
           << kMinWidth << ", " << kMaxWidth << "]";
      throw InputError(terrain.file(), LineOf(item), item_key, what.str());
    }
    targets.push_back(target);
  }
  return targets;
}

std::string StemOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = base.rfind('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

}  // namespace

const std::vector<std::string>& BuiltinScenarioNames() {
  static const std::vector<std::string> names = {"flat", "case1", "case2", "case3"};
  return names;
}

Scenario ParseScenario(const std::string& toml_text, const std::string& file) {
  toml::table root;
  try {
    root = toml::parse(toml_text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, static_cast<int>(e.source().begin.line), "",
                     "malformed TOML: " + std::string(e.description()));
  }
  Scenario s;
  s.name = StemOf(file);
  s.source = file;
  TableReader top(root, "", file, {"walk", "terrain", "render"});
  for (const char* section : {"walk", "terrain", "render"}) {
    const toml::node* node = top.find(section);
    if (node && !node->is_table()) top.fail(*node, section, "expected a table");
  }
  if (const toml::node* walk = top.find("walk")) {
    TableReader r(*walk->as_table(), "walk.", file, {"speed", "steps"});
    s.walk.speed = r.number("speed", s.walk.speed, 0.05, 2.0);
    s.walk.steps = static_cast<int>(r.integer("steps", s.walk.steps, 1, kMaxSteps));
  }
  if (const toml::node* terrain = top.find("terrain")) {
    TableReader r(*terrain->as_table(), "terrain.", file,
                  {"seed", "tolerance", "length", "width", "targets"});
    s.terrain.seed = static_cast<std::uint64_t>(
        r.integer("seed", static_cast<int64_t>(s.terrain.seed), 0, INT64_MAX));
    // A window wider than 10 cm cannot be held by a stone the foot still fits on.
    s.terrain.tolerance = r.number("tolerance", s.terrain.tolerance, 1e-4, 0.10);
    s.terrain.length = r.range("length", s.terrain.length, kMinLength, kMaxLength);
    s.terrain.width = r.range("width", s.terrain.width, kMinWidth, kMaxWidth);
    s.terrain.targets = ReadTargets(r);
    if (!s.terrain.targets.empty()) {
      if (r.find("length") || r.find("width")) {
        r.fail(*r.find("targets"), "targets", "give either targets or length/width ranges");
      }
      s.walk.steps = static_cast<int>(s.terrain.targets.size());
    }
  }
  if (const toml::node* render = top.find("render")) {
    TableReader r(*render->as_table(), "render.", file, {"width", "height", "fps"});
    s.render.width = static_cast<int>(r.integer("width", s.render.width, 16, 3840));
    s.render.height = static_cast<int>(r.integer("height", s.render.height, 16, 2160));
    s.render.fps = r.number("fps", s.render.fps, 1.0, 120.0);
  }
  return s;
}

Scenario LoadScenario(const std::string& name_or_path) {
  if (const char* text = BuiltinScenarioText(name_or_path)) {
    Scenario s = ParseScenario(text, "builtin:" + name_or_path);
    s.name = name_or_path;
    return s;
  }
  const bool looks_like_file = name_or_path.find('/') != std::string::npos ||
                               name_or_path.find(".toml") != std::string::npos;
  if (!looks_like_file) {
    std::string known;
    for (const auto& n : BuiltinScenarioNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError(name_or_path, 0, "", "unknown scenario (built-in: " + known +
                                              "; or a path to a .toml file)");
  }
  std::ifstream in(name_or_path, std::ios::binary);
  if (!in) throw InputError(name_or_path, 0, "", "cannot open scenario file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseScenario(buffer.str(), name_or_path);
}

}  // namespace stonewalk
