// A suite file: the runs `stonewalk suite` makes, as (scenario, seed) pairs.
//
//   [suite]
//   name = "regression"
//   [[run]]
//   scenario = "case1"          # built-in, or a path relative to the suite file
//   seeds = [1001, 1002]        # or { from = 1001, to = 1020 }; default: the scenario's
//   steps = 30                  # optional override
//
// Every scenario is loaded while the file is read, so a bad suite file (unknown key,
// missing scenario, bad seed range) is an InputError naming file, line and key before
// anything runs or is written.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace stonewalk {

struct SuiteRun {
  int index = 0;              // position in the suite, from 0
  std::string name;           // "<scenario>-s<seed>": its directory under the suite's --out
  std::string scenario;       // built-in name or the scenario file's path
  std::string scenario_key;   // the suite file's `scenario` value, as written
  std::string scenario_name;  // the scenario's name (built-in name or file stem)
  std::uint64_t seed = 0;
  std::optional<int> steps;  // overrides [walk] steps
  double tolerance = 0.0;    // the scenario's foothold half-window [m]
};

struct Suite {
  std::string name;
  std::string source;  // "builtin:<name>" or the file's path
  std::string file;    // "builtin:<name>" or the file's name (without its directory)
  std::vector<SuiteRun> runs;
};

// Names of the built-in suites: "paper" (case1-3 on the held-out seeds 1001-1020, 30
// steps) and "demo" (the four built-in scenarios on their own seeds).
const std::vector<std::string>& BuiltinSuiteNames();

// Parses suite TOML text; `file` names it in errors and anchors relative scenario paths.
Suite ParseSuite(const std::string& toml_text, const std::string& file);

// A built-in suite name or a path to a suite .toml file.
Suite LoadSuite(const std::string& name_or_path);

struct Shard {
  int index = 1;  // K, from 1
  int count = 1;  // N
};

// "K/N" with 1 <= K <= N <= 10000; InputError (key --shard) otherwise.
Shard ParseShard(const std::string& text);

// The K-th of N deterministic slices: the runs whose index is K-1 modulo N, in order.
std::vector<SuiteRun> ShardRuns(const std::vector<SuiteRun>& runs, const Shard& shard);

}  // namespace stonewalk
