// summary.json of a suite: one entry per run (name, scenario, seed, status, passed,
// touchdowns, within tolerance, barrier minimum and activity, effort, failure
// reason/step/time, wall time) and the totals, overall and per scenario (runs, passed,
// touchdowns inside, the lowest barrier, the barrier-active share, mean ‖u‖ and cost of
// transport, the seed range). The entries come from the run directories alone, so shards
// run anywhere merge into the summary one unsharded run writes (wall times aside).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "suite/suite_file.h"

namespace stonewalk {

// summary.json's "format".
constexpr const char* kSuiteSummaryFormat = "stonewalk-suite-summary-1";

// The entry of a run that wrote its directory (run.json, steps.csv; run_verdict.h
// judges it). Throws InputError for a missing or malformed file.
nlohmann::json RunEntry(const SuiteRun& run, const std::string& run_dir, double wall_s);

// The entry of a run that stopped with an internal error (no run directory).
nlohmann::json ErrorEntry(const SuiteRun& run, const std::string& error, double wall_s);

// The summary of `entries` (sorted by their suite index) with its totals; `shard` is
// the slice this process ran (none for a whole or merged suite).
nlohmann::json SuiteSummary(const Suite& suite, const std::optional<Shard>& shard,
                            nlohmann::json entries);

// Merges the summaries of the N shards of one suite into the whole suite's summary.
// `files` name the summaries in errors: every summary must be a shard of the same
// suite and of the same N, each K once, and together hold every run once (InputError).
nlohmann::json MergeSummaries(const std::vector<nlohmann::json>& shards,
                              const std::vector<std::string>& files);

// 0 when every run passed, 1 when one failed, 3 when one stopped with an internal error.
int SuiteExitStatus(const nlohmann::json& summary);

}  // namespace stonewalk
