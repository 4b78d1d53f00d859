#include "suite/suite_file.h"

#include <toml++/toml.h>

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/builtin_scenarios.h"
#include "core/error.h"
#include "core/scenario.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

constexpr size_t kMaxRuns = 100000;

// The built-in suites' text, in the suite file format.
const char* BuiltinSuiteText(const std::string& name) {
  if (name == "paper") {
    return R"toml(# The paper's three cases on the held-out seeds, 30 steps each (README, Status).
[suite]
name = "paper"
[[run]]
scenario = "case1"
seeds = { from = 1001, to = 1020 }
steps = 30
[[run]]
scenario = "case2"
seeds = { from = 1001, to = 1020 }
steps = 30
[[run]]
scenario = "case3"
seeds = { from = 1001, to = 1020 }
steps = 30
)toml";
  }
  if (name == "demo") {
    return R"toml(# The four built-in scenarios on their own seeds, as `stonewalk demo` runs them.
[suite]
name = "demo"
[[run]]
scenario = "flat"
[[run]]
scenario = "case1"
[[run]]
scenario = "case2"
[[run]]
scenario = "case3"
)toml";
  }
  return nullptr;
}

int LineOf(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const toml::node& node, const std::string& key,
                         const std::string& what) const {
    throw InputError(file_, LineOf(node), key, what);
  }

  void CheckKeys(const toml::table& table, const std::string& prefix,
                 const std::set<std::string>& known) const {
    for (const auto& [key, node] : table) {
      if (!known.count(std::string(key.str()))) {
        Fail(node, prefix + std::string(key.str()), "unknown key");
      }
    }
  }

  std::int64_t Integer(const toml::node& node, const std::string& key, std::int64_t lo,
                       std::int64_t hi) const {
    if (!node.is_integer()) Fail(node, key, "expected an integer");
    const std::int64_t value = *node.value<std::int64_t>();
    if (value < lo || value > hi) {
      Fail(node, key,
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
               "], found " + std::to_string(value));
    }
    return value;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// seeds = [a, b, ...] or { from = a, to = b }.
std::vector<std::uint64_t> ReadSeeds(const Reader& r, const toml::node& node,
                                     const std::string& key) {
  std::vector<std::uint64_t> seeds;
  if (const toml::array* list = node.as_array()) {
    if (list->empty() || list->size() > kMaxRuns) {
      r.Fail(node, key, "expected 1 to " + std::to_string(kMaxRuns) + " seeds");
    }
    for (size_t i = 0; i < list->size(); ++i) {
      seeds.push_back(static_cast<std::uint64_t>(
          r.Integer((*list)[i], key + "[" + std::to_string(i) + "]", 0, INT64_MAX)));
    }
    return seeds;
  }
  const toml::table* range = node.as_table();
  if (!range) r.Fail(node, key, "expected [seed, ...] or { from = .., to = .. }");
  r.CheckKeys(*range, key + ".", {"from", "to"});
  const toml::node* from = range->get("from");
  const toml::node* to = range->get("to");
  if (!from || !to) r.Fail(node, key, "needs both from and to");
  const std::int64_t lo = r.Integer(*from, key + ".from", 0, INT64_MAX);
  const std::int64_t hi = r.Integer(*to, key + ".to", 0, INT64_MAX);
  if (lo > hi) r.Fail(node, key, "from is greater than to");
  if (static_cast<std::uint64_t>(hi - lo) >= kMaxRuns) {
    r.Fail(node, key, "more than " + std::to_string(kMaxRuns) + " seeds");
  }
  for (std::int64_t s = lo; s <= hi; ++s) seeds.push_back(static_cast<std::uint64_t>(s));
  return seeds;
}

// A built-in scenario name, or a path relative to the suite file's directory.
std::string ResolveScenario(const Reader& r, const toml::node& node, const std::string& key,
                            bool builtin_suite) {
  const std::string value = node.value_or(std::string());
  if (!node.is_string() || value.empty()) r.Fail(node, key, "expected a scenario name or path");
  if (BuiltinScenarioText(value)) return value;
  std::string known;
  for (const auto& n : BuiltinScenarioNames()) known += (known.empty() ? "" : ", ") + n;
  const fs::path path(value);
  const fs::path resolved =
      path.is_absolute() || builtin_suite ? path : fs::path(r.file()).parent_path() / path;
  std::error_code ec;
  if (builtin_suite || !fs::is_regular_file(resolved, ec)) {
    r.Fail(node, key, "no built-in scenario (" + known + ") or file '" + resolved.string() + "'");
  }
  return resolved.string();
}

}  // namespace

const std::vector<std::string>& BuiltinSuiteNames() {
  static const std::vector<std::string> names = {"paper", "demo"};
  return names;
}

Suite ParseSuite(const std::string& toml_text, const std::string& file) {
  const Reader r(file);
  toml::table root;
  try {
    root = toml::parse(toml_text, file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, std::max(1, static_cast<int>(e.source().begin.line)), "",
                     "malformed TOML: " + std::string(e.description()));
  }
  if (root.empty()) throw InputError(file, 1, "run", "empty suite: expected [[run]] tables");
  r.CheckKeys(root, "", {"suite", "run"});
  const bool builtin_suite = file.rfind("builtin:", 0) == 0;
  Suite suite;
  suite.source = file;
  suite.file = builtin_suite ? file : fs::path(file).filename().string();
  suite.name = fs::path(file).stem().string();
  if (builtin_suite) suite.name = file.substr(8);
  if (const toml::node* header = root.get("suite")) {
    const toml::table* table = header->as_table();
    if (!table) r.Fail(*header, "suite", "expected a table");
    r.CheckKeys(*table, "suite.", {"name"});
    if (const toml::node* name = table->get("name")) {
      const std::string value = name->value_or(std::string());
      if (!name->is_string() || value.empty() || value.size() > 100) {
        r.Fail(*name, "suite.name", "expected a name of 1 to 100 characters");
      }
      suite.name = value;
    }
  }
  const toml::node* run_node = root.get("run");
  if (!run_node) throw InputError(file, 1, "run", "no [[run]] tables");
  const toml::array* list = run_node->as_array();
  if (!list || !list->is_array_of_tables() || list->empty()) {
    r.Fail(*run_node, "run", "expected [[run]] tables");
  }
  std::set<std::string> names;
  for (size_t i = 0; i < list->size(); ++i) {
    const toml::node& item = (*list)[i];
    const toml::table& table = *item.as_table();
    const std::string prefix = "run[" + std::to_string(i) + "].";
    r.CheckKeys(table, prefix, {"scenario", "seeds", "steps"});
    const toml::node* scenario_node = table.get("scenario");
    if (!scenario_node) r.Fail(item, prefix + "scenario", "missing: expected a scenario");
    SuiteRun run;
    run.scenario = ResolveScenario(r, *scenario_node, prefix + "scenario", builtin_suite);
    run.scenario_key = scenario_node->value_or(std::string());
    // Loaded now, so a bad scenario file stops the suite before anything runs.
    const Scenario scenario = LoadScenario(run.scenario);
    run.scenario_name = scenario.name;
    run.tolerance = scenario.terrain.tolerance;
    if (const toml::node* steps = table.get("steps")) {
      run.steps = static_cast<int>(r.Integer(*steps, prefix + "steps", 1, 10000));
      if (!scenario.terrain.targets.empty()) {
        r.Fail(*steps, prefix + "steps",
               "the scenario lists explicit targets; their count sets the steps");
      }
    }
    const toml::node* seeds_node = table.get("seeds");
    const std::vector<std::uint64_t> seeds =
        seeds_node ? ReadSeeds(r, *seeds_node, prefix + "seeds")
                   : std::vector<std::uint64_t>{scenario.terrain.seed};
    for (const std::uint64_t seed : seeds) {
      run.seed = seed;
      run.name = run.scenario_name + "-s" + std::to_string(seed);
      run.index = static_cast<int>(suite.runs.size());
      if (!names.insert(run.name).second) {
        r.Fail(seeds_node ? *seeds_node : item, prefix + "seeds", "run " + run.name + " twice");
      }
      if (suite.runs.size() >= kMaxRuns) {
        r.Fail(item, prefix + "seeds", "more than " + std::to_string(kMaxRuns) + " runs");
      }
      suite.runs.push_back(run);
    }
  }
  return suite;
}

Suite LoadSuite(const std::string& name_or_path) {
  if (const char* text = BuiltinSuiteText(name_or_path)) {
    return ParseSuite(text, "builtin:" + name_or_path);
  }
  std::error_code ec;
  if (!fs::is_regular_file(name_or_path, ec)) {
    std::string known;
    for (const auto& n : BuiltinSuiteNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError(name_or_path, 0, "",
                     "no suite file of that name (built-in suites: " + known + ")");
  }
  std::ifstream in(name_or_path, std::ios::binary);
  constexpr std::streamsize kMaxBytes = 1 << 20;
  std::string text(static_cast<size_t>(kMaxBytes) + 1, '\0');
  in.read(text.data(), kMaxBytes + 1);
  text.resize(static_cast<size_t>(in.gcount()));
  if (!in.eof() && !in) throw InputError(name_or_path, 0, "", "cannot read suite file");
  if (static_cast<std::streamsize>(text.size()) > kMaxBytes) {
    throw InputError(name_or_path, 0, "", "larger than 1 MiB; not a suite file");
  }
  return ParseSuite(text, name_or_path);
}

Shard ParseShard(const std::string& text) {
  Shard shard;
  const size_t slash = text.find('/');
  const auto whole = [](const std::string& part, int* out) {
    const char* end = part.data() + part.size();
    const auto [ptr, ec] = std::from_chars(part.data(), end, *out);
    return !part.empty() && ec == std::errc() && ptr == end;
  };
  if (slash == std::string::npos || !whole(text.substr(0, slash), &shard.index) ||
      !whole(text.substr(slash + 1), &shard.count) || shard.count < 1 || shard.count > 10000 ||
      shard.index < 1 || shard.index > shard.count) {
    throw InputError("<command line>", 0, "--shard",
                     "expected K/N with 1 <= K <= N <= 10000, got '" + text + "'");
  }
  return shard;
}

std::vector<SuiteRun> ShardRuns(const std::vector<SuiteRun>& runs, const Shard& shard) {
  std::vector<SuiteRun> slice;
  for (const SuiteRun& run : runs) {
    if (run.index % shard.count == shard.index - 1) slice.push_back(run);
  }
  return slice;
}

}  // namespace stonewalk
