#include "core/scenario.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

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
    const double value =
        node->is_integer() ? static_cast<double>(*node->value<int64_t>()) : *node->value<double>();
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

constexpr size_t kMaxPushes = 1000;
constexpr double kMaxPushForce = 5000.0;  // [N], about six body weights

// [[push]] tables: t, force = [fx, fy, fz], duration.
std::vector<Push> ReadPushes(const toml::node& node, const std::string& file) {
  const toml::array* list = node.as_array();
  if (!list || !list->is_array_of_tables() || list->size() > kMaxPushes) {
    throw InputError(file, LineOf(node), "push",
                     "expected [[push]] tables (at most " + std::to_string(kMaxPushes) + ")");
  }
  std::vector<Push> pushes;
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string prefix = "push[" + std::to_string(i) + "].";
    const toml::node& item = (*list)[i];
    TableReader r(*item.as_table(), prefix, file, {"t", "force", "duration"});
    Push p;
    p.t = r.number("t", p.t, 0.0, 1e5);
    p.duration = r.number("duration", p.duration, 1e-3, 10.0);
    const toml::node* force = r.find("force");
    const toml::array* xyz = force ? force->as_array() : nullptr;
    if (!force) r.fail(item, "force", "missing: expected [fx, fy, fz] in N");
    if (!xyz || xyz->size() != 3) r.fail(*force, "force", "expected [fx, fy, fz] in N");
    for (size_t k = 0; k < 3; ++k) {
      const toml::node& v = (*xyz)[k];
      const double value = v.is_integer()          ? static_cast<double>(*v.value<int64_t>())
                           : v.is_floating_point() ? *v.value<double>()
                                                   : NAN;
      if (!std::isfinite(value) || std::abs(value) > kMaxPushForce) {
        r.fail(v, "force", "expected three finite numbers of at most 5000 N each");
      }
      p.force[k] = value;
    }
    pushes.push_back(p);
  }
  std::sort(pushes.begin(), pushes.end(), [](const Push& a, const Push& b) { return a.t < b.t; });
  return pushes;
}

constexpr size_t kMaxInjections = 100;

// [[inject]] tables: t, state = "qpos" | "qvel", index, value (any float).
std::vector<Injection> ReadInjections(const toml::node& node, const std::string& file) {
  const toml::array* list = node.as_array();
  if (!list || !list->is_array_of_tables() || list->size() > kMaxInjections) {
    throw InputError(file, LineOf(node), "inject",
                     "expected [[inject]] tables (at most " + std::to_string(kMaxInjections) + ")");
  }
  std::vector<Injection> injections;
  for (size_t i = 0; i < list->size(); ++i) {
    const toml::node& item = (*list)[i];
    TableReader r(*item.as_table(), "inject[" + std::to_string(i) + "].", file,
                  {"t", "state", "index", "value"});
    Injection injection;
    injection.t = r.number("t", injection.t, 0.0, 1e5);
    const toml::node* state = r.find("state");
    if (!state) r.fail(item, "state", "missing: expected \"qpos\" or \"qvel\"");
    injection.state = state->value_or(std::string());
    if (injection.state != "qpos" && injection.state != "qvel") {
      r.fail(*state, "state", "expected \"qpos\" or \"qvel\"");
    }
    if (!r.find("index")) r.fail(item, "index", "missing: expected an integer");
    injection.index = static_cast<int>(r.integer("index", 0, 0, 1000));
    const toml::node* value = r.find("value");
    if (!value) r.fail(item, "value", "missing: expected a number, nan or inf");
    if (!value->is_number()) r.fail(*value, "value", "expected a number, nan or inf");
    injection.value = value->is_integer() ? static_cast<double>(*value->value<int64_t>())
                                          : *value->value<double>();
    injections.push_back(injection);
  }
  std::stable_sort(injections.begin(), injections.end(),
                   [](const Injection& a, const Injection& b) { return a.t < b.t; });
  return injections;
}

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
    const bool length_ok =
        std::isfinite(target[0]) && target[0] >= kMinLength && target[0] <= kMaxLength;
    const bool width_ok =
        std::isfinite(target[1]) && target[1] >= kMinWidth && target[1] <= kMaxWidth;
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

// The scenario's name from its path; it names the default run directory, so it is
// never empty, "." or "..".
std::string StemOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = base.rfind('.');
  std::string stem = dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
  return stem.empty() || stem == "." || stem == ".." ? "scenario" : stem;
}

std::string Trim(const std::string& text) {
  const size_t begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const size_t end = text.find_last_not_of(" \t\r");
  return text.substr(begin, end - begin + 1);
}

bool IsBareKey(const std::string& text) {
  if (text.empty()) return false;
  for (const char c : text) {
    const bool ok =
        std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ' ';
    if (!ok) return false;
  }
  return true;
}

std::string JoinKey(const std::string& table, const std::string& key) {
  std::string joined = table.empty() ? key : key.empty() ? table : table + "." + key;
  joined.erase(std::remove(joined.begin(), joined.end(), ' '), joined.end());
  return joined;
}

// The line of the first byte that is not part of valid UTF-8 (RFC 3629: no overlong
// forms, no surrogates, nothing above U+10FFFF), or 0 when the text is valid.
int FirstInvalidUtf8Line(const std::string& text) {
  int line = 1;
  for (size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b == '\n') ++line;
    if (b < 0x80) {
      ++i;
      continue;
    }
    size_t n = 0;
    unsigned lo = 0x80, hi = 0xbf;  // allowed range of the second byte
    if (b >= 0xc2 && b <= 0xdf) {
      n = 1;
    } else if (b >= 0xe0 && b <= 0xef) {
      n = 2;
      if (b == 0xe0) lo = 0xa0;
      if (b == 0xed) hi = 0x9f;
    } else if (b >= 0xf0 && b <= 0xf4) {
      n = 3;
      if (b == 0xf0) lo = 0x90;
      if (b == 0xf4) hi = 0x8f;
    } else {
      return line;
    }
    if (i + n >= text.size()) return line;
    for (size_t k = 1; k <= n; ++k) {
      const auto c = static_cast<unsigned char>(text[i + k]);
      if (c < (k == 1 ? lo : 0x80u) || c > (k == 1 ? hi : 0xbfu)) return line;
    }
    i += n + 1;
  }
  return 0;
}

// The key a TOML syntax error sits in, as far as the text shows it: the table of the
// last [header] before `line`, and the bare key before '=' on that line ("" if none).
std::string KeyAtLine(const std::string& text, int line) {
  std::istringstream in(text);
  std::string row, table;
  for (int n = 1; n <= line && std::getline(in, row); ++n) {
    const std::string trimmed = Trim(row);
    const bool header = !trimmed.empty() && trimmed[0] == '[';
    std::string name;
    if (header) {
      const size_t open = trimmed.find_first_not_of('[');
      const size_t close = trimmed.find(']', open);
      name = Trim(trimmed.substr(open == std::string::npos ? trimmed.size() : open,
                                 close == std::string::npos ? std::string::npos : close - open));
    }
    if (n < line) {
      if (header) table = IsBareKey(name) ? name : "";
      continue;
    }
    if (header) return IsBareKey(name) ? JoinKey("", name) : "";
    const size_t eq = trimmed.find('=');
    const std::string key = eq == std::string::npos ? "" : Trim(trimmed.substr(0, eq));
    return JoinKey(table, IsBareKey(key) ? key : "");
  }
  return JoinKey(table, "");
}

// The values of the [controller.<table>] tables (each a plain value; names are checked
// later, by the controller's settings).
std::vector<ControllerSettingValue> ReadControllerSettings(const toml::table& controller,
                                                           const std::string& file) {
  std::vector<ControllerSettingValue> values;
  for (const auto& [table, node] : controller) {
    if (!node.is_table()) continue;
    for (const auto& [key, value] : *node.as_table()) {
      ControllerSettingValue v;
      v.table = std::string(table.str());
      v.key = std::string(key.str());
      v.file = file;
      v.line = LineOf(value);
      if (value.is_boolean()) {
        v.kind = SettingKind::kBoolean;
        v.boolean = *value.value<bool>();
      } else if (value.is_integer()) {
        v.kind = SettingKind::kInteger;
        v.number = static_cast<double>(*value.value<int64_t>());
      } else if (value.is_floating_point()) {
        v.number = *value.value<double>();
      } else {
        throw InputError(file, v.line, "controller." + v.table + "." + v.key,
                         "expected a number or true/false");
      }
      values.push_back(v);
    }
  }
  return values;
}

// The TOML document of a scenario file: InputError for text that is not UTF-8, not TOML,
// or empty.
toml::table ParseScenarioToml(const std::string& toml_text, const std::string& file) {
  if (const int line = FirstInvalidUtf8Line(toml_text)) {
    throw InputError(file, line, KeyAtLine(toml_text, line),
                     "malformed TOML: not valid UTF-8 text");
  }
  toml::table root;
  try {
    root = toml::parse(toml_text, file);
  } catch (const toml::parse_error& e) {
    const int line = std::max(1, static_cast<int>(e.source().begin.line));
    throw InputError(file, line, KeyAtLine(toml_text, line),
                     "malformed TOML: " + std::string(e.description()));
  }
  // An empty file is a truncated or mistaken one, not a request for the defaults.
  if (root.empty()) {
    throw InputError(file, 1, "walk", "empty scenario: expected [walk], [terrain] or [render]");
  }
  return root;
}

// [walk]: speed and number of steps.
void ReadWalk(const toml::table& walk, const std::string& file, Scenario* s) {
  TableReader r(walk, "walk.", file, {"speed", "steps"});
  s->walk.speed = r.number("speed", s->walk.speed, 0.05, 2.0);
  s->walk.steps = static_cast<int>(r.integer("steps", s->walk.steps, 1, kMaxSteps));
}

// [terrain]: the course's seed and window tolerance, and either ranges of step lengths
// and widths or explicit targets (which then also set the number of steps).
void ReadTerrain(const toml::table& terrain, const std::string& file, Scenario* s) {
  TableReader r(terrain, "terrain.", file, {"seed", "tolerance", "length", "width", "targets"});
  s->terrain.seed = static_cast<std::uint64_t>(
      r.integer("seed", static_cast<int64_t>(s->terrain.seed), 0, INT64_MAX));
  // A window wider than 10 cm cannot be held by a stone the foot still fits on.
  s->terrain.tolerance = r.number("tolerance", s->terrain.tolerance, 1e-4, 0.10);
  s->terrain.length = r.range("length", s->terrain.length, kMinLength, kMaxLength);
  s->terrain.width = r.range("width", s->terrain.width, kMinWidth, kMaxWidth);
  s->terrain.targets = ReadTargets(r);
  if (!s->terrain.targets.empty()) {
    if (r.find("length") || r.find("width")) {
      r.fail(*r.find("targets"), "targets", "give either targets or length/width ranges");
    }
    s->walk.steps = static_cast<int>(s->terrain.targets.size());
  }
}

// [render]: the video's frame size and rate.
void ReadRender(const toml::table& render, const std::string& file, Scenario* s) {
  TableReader r(render, "render.", file, {"width", "height", "fps"});
  s->render.width = static_cast<int>(r.integer("width", s->render.width, 16, 3840));
  s->render.height = static_cast<int>(r.integer("height", s->render.height, 16, 2160));
  // The video encoder (yuv420p) needs even frame sizes.
  for (const auto& [key, value] : {std::pair<const char*, int>{"width", s->render.width},
                                   std::pair<const char*, int>{"height", s->render.height}}) {
    if (value % 2 != 0) {
      r.fail(*r.find(key), key,
             "expected an even number of pixels, found " + std::to_string(value));
    }
  }
  s->render.fps = r.number("fps", s->render.fps, 1.0, 120.0);
}

// [controller]: the reference and its file, the switches, and the values of its
// [controller.<table>] tables.
void ReadController(const toml::table& table, const std::string& file, Scenario* s) {
  std::set<std::string> known{"reference",        "gait",         "library",
                              "barriers",         "dcm_feedback", "swing_placement",
                              "phase_from_entry", "early_unload", "transition_blend",
                              "monotone_phase",   "step_preview"};
  for (const auto& [name, node] : table) {
    if (node.is_table()) known.insert(std::string(name.str()));
  }
  TableReader r(table, "controller.", file, known);
  ControllerChoice& controller = s->controller;
  controller.settings = ReadControllerSettings(table, file);
  if (const toml::node* reference = r.find("reference")) {
    const std::string value = reference->value_or(std::string());
    if (!reference->is_string() || (value != "planned" && value != "gait" && value != "library")) {
      r.fail(*reference, "reference", "expected \"planned\", \"gait\" or \"library\"");
    }
    controller.reference = value == "gait"      ? ReferenceKind::kGait
                           : value == "library" ? ReferenceKind::kLibrary
                                                : ReferenceKind::kPlanned;
  }
  const auto read_path = [&](const char* key, ReferenceKind needs, const char* what,
                             std::string* out) {
    const toml::node* node = r.find(key);
    if (!node) return;
    if (!node->is_string() || node->value_or(std::string()).empty()) {
      r.fail(*node, key, std::string("expected the path of a ") + what);
    }
    if (controller.reference != needs) {
      r.fail(*node, key,
             std::string("a ") + what + " is read only with reference = \"" + key + "\"");
    }
    const std::filesystem::path path(node->value_or(std::string()));
    *out = (path.is_absolute() ? path : std::filesystem::path(file).parent_path() / path).string();
  };
  read_path("gait", ReferenceKind::kGait, "gait file", &controller.gait);
  read_path("library", ReferenceKind::kLibrary, "gait library", &controller.library);
  const auto read_bool = [&](const char* key, bool* out) {
    const toml::node* node = r.find(key);
    if (!node) return;
    if (!node->is_boolean()) r.fail(*node, key, "expected true or false");
    *out = node->value_or(*out);
  };
  read_bool("barriers", &controller.barriers);
  read_bool("dcm_feedback", &controller.dcm_feedback);
  read_bool("swing_placement", &controller.swing_placement);
  // The library's additions are read only with its reference.
  for (const char* key :
       {"phase_from_entry", "early_unload", "transition_blend", "monotone_phase", "step_preview"}) {
    if (const toml::node* node = r.find(key);
        node && controller.reference != ReferenceKind::kLibrary) {
      r.fail(*node, key, "read only with reference = \"library\"");
    }
  }
  read_bool("phase_from_entry", &controller.phase_from_entry);
  read_bool("early_unload", &controller.early_unload);
  read_bool("transition_blend", &controller.transition_blend);
  read_bool("monotone_phase", &controller.monotone_phase);
  read_bool("step_preview", &controller.step_preview);
}

// [model]: the simulated robot's mismatch from the controller's model.
void ReadModel(const toml::table& model, const std::string& file, Scenario* s) {
  TableReader r(model, "model.", file,
                {"mass_scale", "friction", "spring_stiffness_scale", "torque_limit_scale"});
  // Lower bounds just above 0: a massless torso, frictionless soles, springs without
  // stiffness or motors without torque are not a model mismatch but another robot.
  ModelMismatch& w = s->model;
  w.mass_scale = r.number("mass_scale", w.mass_scale, 0.1, 3.0);
  w.friction = r.number("friction", w.friction, 0.05, 3.0);
  w.spring_stiffness_scale = r.number("spring_stiffness_scale", w.spring_stiffness_scale, 0.1, 5.0);
  w.torque_limit_scale = r.number("torque_limit_scale", w.torque_limit_scale, 0.1, 2.0);
}

// [sensing]: latency and noise of the controller's measurements.
void ReadSensing(const toml::table& sensing, const std::string& file, Scenario* s) {
  TableReader r(sensing, "sensing.", file, {"latency_ticks", "joint_noise", "imu_noise"});
  SensingSettings& k = s->sensing;
  k.latency_ticks = static_cast<int>(r.integer("latency_ticks", k.latency_ticks, 0, 100));
  k.joint_noise = r.number("joint_noise", k.joint_noise, 0.0, 0.1);
  k.imu_noise = r.number("imu_noise", k.imu_noise, 0.0, 0.1);
}

}  // namespace

const std::vector<std::string>& BuiltinScenarioNames() {
  static const std::vector<std::string> names = {"flat", "case1", "case2", "case3"};
  return names;
}

Scenario ParseScenario(const std::string& toml_text, const std::string& file) {
  const toml::table root = ParseScenarioToml(toml_text, file);
  Scenario s;
  s.name = StemOf(file);
  s.source = file;
  TableReader top(
      root, "", file,
      {"walk", "terrain", "render", "controller", "model", "sensing", "push", "inject"});
  for (const char* section : {"walk", "terrain", "render", "controller", "model", "sensing"}) {
    const toml::node* node = top.find(section);
    if (node && !node->is_table()) top.fail(*node, section, "expected a table");
  }
  if (const toml::node* walk = top.find("walk")) ReadWalk(*walk->as_table(), file, &s);
  if (const toml::node* terrain = top.find("terrain")) {
    ReadTerrain(*terrain->as_table(), file, &s);
  }
  if (const toml::node* render = top.find("render")) ReadRender(*render->as_table(), file, &s);
  if (const toml::node* controller = top.find("controller")) {
    ReadController(*controller->as_table(), file, &s);
  }
  if (const toml::node* model = top.find("model")) ReadModel(*model->as_table(), file, &s);
  if (const toml::node* sensing = top.find("sensing")) {
    ReadSensing(*sensing->as_table(), file, &s);
  }
  if (const toml::node* push = top.find("push")) s.pushes = ReadPushes(*push, file);
  if (const toml::node* inject = top.find("inject")) s.injections = ReadInjections(*inject, file);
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
    throw InputError(name_or_path, 0, "",
                     "unknown scenario (built-in: " + known + "; or a path to a .toml file)");
  }
  std::error_code ec;
  if (std::filesystem::is_directory(name_or_path, ec)) {
    throw InputError(name_or_path, 0, "", "is a directory, expected a scenario .toml file");
  }
  std::ifstream in(name_or_path, std::ios::binary);
  if (!in) throw InputError(name_or_path, 0, "", "cannot open scenario file");
  // Reads at most one byte more than the limit, so /dev/zero or a huge file fails fast.
  constexpr std::streamsize kMaxBytes = 1 << 20;
  std::string text(static_cast<size_t>(kMaxBytes) + 1, '\0');
  in.read(text.data(), kMaxBytes + 1);
  text.resize(static_cast<size_t>(in.gcount()));
  if (in.bad()) throw InputError(name_or_path, 0, "", "cannot read scenario file");
  if (static_cast<std::streamsize>(text.size()) > kMaxBytes) {
    throw InputError(name_or_path, 0, "", "larger than 1 MiB; not a scenario file");
  }
  return ParseScenario(text, name_or_path);
}

}  // namespace stonewalk
