#include "suite/suite_summary.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/error.h"
#include "run_files/run_paths.h"
#include "suite/run_verdict.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json BaseEntry(const SuiteRun& run, double wall_s) {
  return {{"index", run.index},
          {"name", run.name},
          {"scenario", run.scenario_name},
          {"scenario_source", run.scenario_key},
          {"seed", run.seed},
          {"steps", run.steps ? nlohmann::json(*run.steps) : nullptr},
          {"tolerance", run.tolerance},
          {"wall_s", wall_s}};
}

bool IsFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

// One scenario's runs pooled: counts summed, the lowest barrier minimum, the barrier-active
// share over all their single-support ticks, and the per-run effort figures averaged.
struct ScenarioTotals {
  int runs = 0, passed = 0;
  long touchdowns = 0, within_tolerance = 0;
  long single_support_ticks = 0, active_ticks = 0;
  double barrier_min = NAN;  // fmin skips the runs without an active barrier (NaN)
  double torque_norm_sum = 0.0, cost_of_transport_sum = 0.0;
  int effort_runs = 0;
  std::int64_t seed_first = 0, seed_last = 0;

  void Add(const nlohmann::json& e) {
    const std::int64_t seed = e["seed"].get<std::int64_t>();
    seed_first = runs == 0 ? seed : std::min(seed_first, seed);
    seed_last = runs == 0 ? seed : std::max(seed_last, seed);
    ++runs;
    passed += e["passed"].get<bool>();
    touchdowns += e["touchdowns"].get<long>();
    within_tolerance += e["within_tolerance"].get<long>();
    if (e["barrier_min"].is_number())
      barrier_min = std::fmin(barrier_min, e["barrier_min"].get<double>());
    // Summaries written before these keys existed (a merge of old shards) have neither.
    const nlohmann::json activity = e.value("barrier_activity", nlohmann::json::object());
    single_support_ticks += activity.value("single_support_ticks", 0L);
    active_ticks += activity.value("active_ticks", 0L);
    const nlohmann::json effort = e.value("effort", nlohmann::json(nullptr));
    if (effort.is_object()) {
      torque_norm_sum += effort["mean_torque_norm"].get<double>();
      cost_of_transport_sum += effort["cost_of_transport"].get<double>();
      ++effort_runs;
    }
  }

  nlohmann::json Json() const {
    const auto mean = [&](double sum) {
      return effort_runs > 0 ? nlohmann::json(sum / effort_runs) : nlohmann::json(nullptr);
    };
    return {{"runs", runs},
            {"passed", passed},
            {"touchdowns", touchdowns},
            {"within_tolerance", within_tolerance},
            {"barrier_min", NumberOrNull(barrier_min)},
            {"barrier_active_fraction",
             single_support_ticks > 0
                 ? nlohmann::json(static_cast<double>(active_ticks) / single_support_ticks)
                 : nlohmann::json(nullptr)},
            {"mean_torque_norm", mean(torque_norm_sum)},
            {"cost_of_transport", mean(cost_of_transport_sum)},
            {"seed_range", {seed_first, seed_last}}};
  }
};

}  // namespace

nlohmann::json RunEntry(const SuiteRun& run, const std::string& run_dir, double wall_s) {
  using run_files::RunFilePath;
  const run_files::RunJson summary =
      run_files::RunJson::Read(RunFilePath(run_dir, run_files::kRunJson));
  const std::vector<run_files::StepRow> steps =
      run_files::ReadStepsCsv(RunFilePath(run_dir, run_files::kStepsCsv));
  const RunVerdict verdict = JudgeRun(summary, steps, [&] { return FirstBarrierBreach(run_dir); });
  double length_max = NAN, width_max = NAN;
  for (const run_files::StepRow& step : steps) {
    const double l = std::abs(step.length_error);
    const double w = std::abs(step.width_error);
    length_max = std::isnan(length_max) ? l : std::max(length_max, l);
    width_max = std::isnan(width_max) ? w : std::max(width_max, w);
  }
  double barrier_min = NAN;  // fmin skips the barriers never active (NaN)
  for (const double h : summary.barrier_min()) barrier_min = std::fmin(barrier_min, h);
  const run_files::RunCounts counts = summary.counts();
  nlohmann::json entry = BaseEntry(run, wall_s);
  entry["status"] = summary.status();
  entry["passed"] = verdict.passed;
  entry["steps_planned"] = counts.steps_planned;
  entry["touchdowns"] = counts.touchdowns;
  entry["on_stone"] = counts.on_stone;
  entry["within_tolerance"] = counts.within_tolerance;
  entry["qp_failures"] = summary.qp_failures();
  entry["barrier_min"] = NumberOrNull(barrier_min);
  entry["placement_error_max"] = {{"length", NumberOrNull(length_max)},
                                  {"width", NumberOrNull(width_max)}};
  entry["simulated_time_s"] = summary.simulated_time_s();
  const run_files::BarrierActivity activity = summary.barrier_activity();
  entry["barrier_activity"] = {{"single_support_ticks", activity.single_support_ticks},
                               {"active_ticks", activity.active_ticks}};
  const run_files::RunEffort effort = summary.effort();
  entry["effort"] = {{"mean_torque_norm", effort.mean_torque_norm},
                     {"cost_of_transport", effort.cost_of_transport}};
  entry["failure"] =
      verdict.passed
          ? nlohmann::json(nullptr)
          : nlohmann::json{
                {"reason", verdict.reason},
                {"step", verdict.step ? nlohmann::json(*verdict.step) : nlohmann::json(nullptr)},
                {"t", verdict.t ? NumberOrNull(*verdict.t) : nlohmann::json(nullptr)}};
  const fs::path dir(run_dir);
  entry["files"] = {{"report", IsFile(dir / "report.html")},
                    {"video", IsFile(dir / "video.mp4")},
                    {"strip", IsFile(dir / "strip.png")}};
  return entry;
}

nlohmann::json ErrorEntry(const SuiteRun& run, const std::string& error, double wall_s) {
  nlohmann::json entry = BaseEntry(run, wall_s);
  entry["status"] = "error";
  entry["passed"] = false;
  entry["steps_planned"] = 0;
  entry["touchdowns"] = 0;
  entry["on_stone"] = 0;
  entry["within_tolerance"] = 0;
  entry["qp_failures"] = 0;
  entry["barrier_min"] = nullptr;
  entry["placement_error_max"] = {{"length", nullptr}, {"width", nullptr}};
  entry["simulated_time_s"] = 0.0;
  entry["barrier_activity"] = {{"single_support_ticks", 0}, {"active_ticks", 0}};
  entry["effort"] = nullptr;  // no run: left out of the scenario's means
  entry["failure"] = {{"reason", "internal error: " + error}, {"step", nullptr}, {"t", nullptr}};
  entry["files"] = {{"report", false}, {"video", false}, {"strip", false}};
  return entry;
}

nlohmann::json SuiteSummary(const Suite& suite, const std::optional<Shard>& shard,
                            nlohmann::json entries) {
  std::sort(entries.begin(), entries.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a["index"].get<int>() < b["index"].get<int>();
  });
  int passed = 0, errors = 0;
  long touchdowns = 0, within = 0;
  double wall = 0.0;
  std::map<std::string, ScenarioTotals> per_scenario;
  for (const nlohmann::json& e : entries) {
    const bool ok = e["passed"].get<bool>();
    passed += ok;
    errors += e["status"] == "error";
    touchdowns += e["touchdowns"].get<long>();
    within += e["within_tolerance"].get<long>();
    wall += e["wall_s"].get<double>();
    per_scenario[e["scenario"].get<std::string>()].Add(e);
  }
  nlohmann::json scenarios = nlohmann::json::object();
  for (const auto& [name, totals] : per_scenario) scenarios[name] = totals.Json();
  const int runs = static_cast<int>(entries.size());
  return {{"format", kSuiteSummaryFormat},
          {"suite", suite.name},
          {"suite_file", suite.file},
          {"suite_runs", suite.runs.size()},
          {"shard", shard ? nlohmann::json{{"index", shard->index}, {"count", shard->count}}
                          : nlohmann::json(nullptr)},
          {"runs", entries},
          {"totals",
           {{"runs", runs},
            {"passed", passed},
            {"failed", runs - passed},
            {"errors", errors},
            {"pass_rate", runs > 0 ? static_cast<double>(passed) / runs : 0.0},
            {"touchdowns", touchdowns},
            {"within_tolerance", within},
            {"wall_s", wall},
            {"scenarios", scenarios}}}};
}

nlohmann::json MergeSummaries(const std::vector<nlohmann::json>& shards,
                              const std::vector<std::string>& files) {
  if (shards.empty()) throw InputError("<command line>", 0, "SHARD_DIR", "no shard directories");
  Suite suite;
  int count = 0;
  std::vector<bool> seen_shard;
  std::vector<bool> seen_run;
  nlohmann::json entries = nlohmann::json::array();
  for (size_t i = 0; i < shards.size(); ++i) {
    const nlohmann::json& s = shards[i];
    const auto fail = [&](const std::string& key, const std::string& what) {
      throw InputError(files[i], 0, key, what);
    };
    if (!s.is_object() || s.value("format", "") != kSuiteSummaryFormat) {
      fail("format", std::string("not a suite summary (expected \"") + kSuiteSummaryFormat + "\")");
    }
    if (!s["shard"].is_object()) fail("shard", "not a shard's summary (run with --shard K/N)");
    const int k = s["shard"].value("index", 0), n = s["shard"].value("count", 0);
    if (i == 0) {
      suite.name = s.value("suite", "");
      suite.file = s.value("suite_file", "");
      suite.runs.resize(s.value("suite_runs", size_t{0}));
      count = n;
      seen_shard.assign(static_cast<size_t>(std::max(n, 0)) + 1, false);
      seen_run.assign(suite.runs.size(), false);
    }
    if (s.value("suite", "") != suite.name || s.value("suite_file", "") != suite.file ||
        s.value("suite_runs", size_t{0}) != suite.runs.size()) {
      fail("suite", "a shard of another suite than " + files[0]);
    }
    if (n != count || k < 1 || k > n)
      fail("shard", "not one of " + std::to_string(count) + " shards");
    if (seen_shard[static_cast<size_t>(k)]) fail("shard", "shard " + std::to_string(k) + " twice");
    seen_shard[static_cast<size_t>(k)] = true;
    for (const nlohmann::json& e : s["runs"]) {
      const int index = e.value("index", -1);
      if (index < 0 || static_cast<size_t>(index) >= seen_run.size() ||
          seen_run[static_cast<size_t>(index)]) {
        fail("runs", "run " + e.value("name", std::string("?")) + " is not this suite's or twice");
      }
      seen_run[static_cast<size_t>(index)] = true;
      entries.push_back(e);
    }
  }
  for (int k = 1; k <= count; ++k) {
    if (!seen_shard[static_cast<size_t>(k)]) {
      throw InputError("<command line>", 0, "SHARD_DIR",
                       "shard " + std::to_string(k) + "/" + std::to_string(count) + " is missing");
    }
  }
  for (size_t index = 0; index < seen_run.size(); ++index) {
    if (!seen_run[index]) {
      throw InputError("<command line>", 0, "SHARD_DIR",
                       "the shards hold " + std::to_string(entries.size()) + " of the suite's " +
                           std::to_string(seen_run.size()) + " runs");
    }
  }
  return SuiteSummary(suite, std::nullopt, entries);
}

int SuiteExitStatus(const nlohmann::json& summary) {
  const nlohmann::json& totals = summary["totals"];
  if (totals["errors"].get<int>() > 0) return 3;
  return totals["failed"].get<int>() > 0 ? 1 : 0;
}

}  // namespace stonewalk
