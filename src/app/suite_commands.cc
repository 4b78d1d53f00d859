// `stonewalk suite FILE --out DIR` and `stonewalk suite merge SHARD_DIR... --out DIR`.
// The runs go through RunAll, the worker pool `stonewalk demo` uses, in this process:
// each run owns its model, data and files, so threads need no process per run and see
// the same signals; the summary is then read from the run directories, as merge does.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "app/command_registry.h"
#include "app/commands.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/json_file.h"
#include "core/run_directory.h"
#include "suite/suite_file.h"
#include "suite/suite_pages.h"
#include "suite/suite_summary.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

struct SuiteCommandOptions {
  std::string file;
  std::string out;
  unsigned jobs = 0;  // 0: the number of cores
  std::string shard;  // "K/N", empty for the whole suite
  bool video = true;
  bool report = true;
};

struct MergeCommandOptions {
  std::vector<std::string> shard_dirs;
  std::string out;
};

std::string Clock(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  }
  return text;
}

// Counts finished runs; on a terminal, one stderr line rewritten in place: runs done
// of total, failures so far and the time left at the pace so far.
class SuiteProgress {
 public:
  SuiteProgress(std::string label, size_t total)
      : label_(std::move(label)),
        total_(total),
        terminal_(isatty(STDERR_FILENO) == 1),
        start_(std::chrono::steady_clock::now()) {
    Show();
  }

  // One line per run on stdout (for logs); the progress line below it on a terminal.
  void Done(const nlohmann::json& entry) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    const bool passed = entry["passed"].get<bool>();
    failed_ += !passed;
    if (terminal_) std::fputs("\r\033[K", stderr);
    std::printf("[%zu/%zu] %s: %s%s%s (%.1f s)\n", done_, total_,
                entry["name"].get<std::string>().c_str(), passed ? "pass" : "FAIL",
                passed ? "" : ", ", passed ? "" : FailureText(entry["failure"]).c_str(),
                entry["wall_s"].get<double>());
    std::fflush(stdout);
    Show();
  }

  void Finish() {
    if (terminal_) std::fputs("\r\033[K", stderr);
  }

 private:
  void Show() {
    if (!terminal_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::string eta =
        done_ > 0
            ? Clock(elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_))
            : "?";
    std::fprintf(stderr, "\r\033[K%s: %zu/%zu runs done, %zu failed, ETA %s", label_.c_str(), done_,
                 total_, failed_, eta.c_str());
    std::fflush(stderr);
  }

  std::mutex mutex_;
  std::string label_;
  size_t total_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  size_t done_ = 0;
  size_t failed_ = 0;
};

void PrintTotals(const nlohmann::json& summary, const std::string& out_dir) {
  const nlohmann::json& totals = summary["totals"];
  std::printf("suite %s: %d/%d passed, %d failed -> %s\n",
              summary["suite"].get<std::string>().c_str(), totals["passed"].get<int>(),
              totals["runs"].get<int>(), totals["failed"].get<int>(),
              (fs::path(out_dir) / "index.html").c_str());
}

// --out may exist; else its parent must (as for `run`: a typo makes no directory tree).
void CreateOutDirectory(const std::string& out) {
  std::error_code ec;
  const fs::path parent = fs::absolute(out).parent_path();
  if (!fs::is_directory(out, ec) && !fs::is_directory(parent, ec)) {
    throw InputError(out, 0, "--out", "parent directory does not exist");
  }
  fs::create_directory(out, ec);
  if (ec || !fs::is_directory(out)) {
    throw InputError(out, 0, "--out", "cannot create the directory: " + ec.message());
  }
}

int SuiteCommand(const SuiteCommandOptions& options) {
  // Everything is read and checked before the first file is written.
  const Suite suite = LoadSuite(options.file);
  // Each scenario's controller too (its [controller.<table>] settings, a gait file).
  std::set<std::string> checked;
  for (const SuiteRun& run : suite.runs) {
    if (checked.insert(run.scenario).second) DefaultController(LoadScenario(run.scenario));
  }
  const std::optional<Shard> shard =
      options.shard.empty() ? std::nullopt : std::optional<Shard>(ParseShard(options.shard));
  const std::vector<SuiteRun> runs = shard ? ShardRuns(suite.runs, *shard) : suite.runs;
  if (options.out.empty()) throw InputError("<command line>", 0, "--out", "give --out DIR");
  CreateOutDirectory(options.out);

  std::vector<RunCommandOptions> commands;
  for (const SuiteRun& run : runs) {
    RunCommandOptions command;
    command.scenario = run.scenario;
    command.seed = run.seed;
    command.steps = run.steps;
    command.out = (fs::path(options.out) / run.name).string();
    command.video = options.video;
    command.report = options.report;
    command.quiet = true;
    commands.push_back(command);
  }
  const unsigned jobs =
      options.jobs > 0 ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::string label = "suite " + suite.name;
  if (shard) label += " shard " + options.shard;
  SuiteProgress progress(label, runs.size());
  std::vector<nlohmann::json> entries(runs.size());
  RunAll(commands, jobs, [&](size_t i, const RunResult& result) {
    if (result.status == 130) return;  // interrupted: no summary is written
    try {
      entries[i] = result.status <= 1 ? RunEntry(runs[i], commands[i].out, result.wall_s)
                                      : ErrorEntry(runs[i], result.error, result.wall_s);
    } catch (const std::exception& e) {
      entries[i] = ErrorEntry(runs[i], e.what(), result.wall_s);
    }
    progress.Done(entries[i]);
  });
  progress.Finish();
  ThrowIfInterrupted();
  const nlohmann::json summary = SuiteSummary(suite, shard, nlohmann::json(entries));
  WriteSuitePages(options.out, summary);
  PrintTotals(summary, options.out);
  return SuiteExitStatus(summary);
}

int MergeCommand(const MergeCommandOptions& options) {
  std::vector<nlohmann::json> shards;
  std::vector<std::string> files;
  for (const std::string& dir : options.shard_dirs) {
    files.push_back((fs::path(dir) / "summary.json").string());
    shards.push_back(ReadJson(files.back()));
  }
  const nlohmann::json merged = MergeSummaries(shards, files);
  // Every run directory a summary names must be there before anything is copied.
  for (size_t i = 0; i < shards.size(); ++i) {
    for (const nlohmann::json& run : shards[i]["runs"]) {
      const fs::path dir = fs::path(options.shard_dirs[i]) / run["name"].get<std::string>();
      std::error_code ec;
      if (run["status"] != "error" && !fs::is_directory(dir, ec)) {
        throw InputError(files[i], 0, "runs", "its run directory " + dir.string() + " is missing");
      }
    }
  }
  const bool created = !fs::exists(options.out);
  CreateOutDirectory(options.out);
  // The run directories come along, so the merged index links as an unsharded one does.
  // Each is staged first (StagedDirectory refuses to replace a directory stonewalk did
  // not write), so a refusal leaves nothing behind; then copied and renamed into place.
  std::vector<std::unique_ptr<StagedDirectory>> staged;
  std::vector<fs::path> sources;
  try {
    for (size_t i = 0; i < shards.size(); ++i) {
      for (const nlohmann::json& run : shards[i]["runs"]) {
        const std::string name = run["name"].get<std::string>();
        const fs::path from = fs::path(options.shard_dirs[i]) / name;
        const fs::path to = fs::path(options.out) / name;
        std::error_code ec;
        if (!fs::is_directory(from, ec) || fs::equivalent(from, to, ec)) continue;
        staged.push_back(std::make_unique<StagedDirectory>(to.string()));
        sources.push_back(from);
      }
    }
  } catch (...) {
    staged.clear();
    std::error_code ec;
    if (created) fs::remove(options.out, ec);  // only when still empty
    throw;
  }
  for (size_t i = 0; i < staged.size(); ++i) {
    ThrowIfInterrupted();
    fs::copy(sources[i], staged[i]->path(),
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }
  for (const auto& run : staged) run->Commit();
  WriteSuitePages(options.out, merged);
  PrintTotals(merged, options.out);
  return SuiteExitStatus(merged);
}

}  // namespace

void AddSuiteCommands(CLI::App& app, CommandAction* selected) {
  auto suite = std::make_shared<SuiteCommandOptions>();
  auto no_video = std::make_shared<bool>(false);
  auto no_report = std::make_shared<bool>(false);
  CLI::App* suite_cmd = app.add_subcommand(
      "suite", "Run every (scenario, seed) of a suite file, with a summary, junit.xml and index");
  suite_cmd->footer(
      "Each run goes into DIR/<scenario>-s<seed>/; DIR gets summary.json, summary.csv,\n"
      "junit.xml and index.html. Exit 0 when every run passed, 1 when one failed, 2 for a\n"
      "bad suite file (nothing written), 3 when a run stopped with an internal error.\n"
      "Suite file: [suite] name; [[run]] scenario, seeds = [..] or {from, to}, steps\n"
      "(docs/suites.md).");
  suite_cmd->add_option("FILE", suite->file,
                        "suite .toml file, or a built-in suite: paper (case1-3, seeds "
                        "1001-1020, 30 steps), demo");
  suite_cmd->add_option("--out", suite->out, "output directory (required)");
  suite_cmd->add_option("--jobs", suite->jobs, "runs at a time (default: the number of cores)")
      ->check(CLI::Range(1u, 256u));
  suite_cmd->add_option("--shard", suite->shard,
                        "run only the K-th of N deterministic slices (K from 1); join the "
                        "slices with `suite merge`");
  suite_cmd->add_flag("--no-video", *no_video, "do not render video.mp4 and strip.png");
  suite_cmd->add_flag("--no-report", *no_report, "do not write figures/ and report.html");
  suite_cmd->require_subcommand(0, 1);

  auto merge = std::make_shared<MergeCommandOptions>();
  CLI::App* merge_cmd = suite_cmd->add_subcommand(
      "merge", "Merge the output directories of a suite's --shard K/N runs into one");
  merge_cmd->add_option("SHARD_DIR", merge->shard_dirs, "the shards' --out directories")
      ->required();
  merge_cmd->add_option("--out", merge->out, "merged output directory")->required();
  merge_cmd->callback([=] { *selected = [merge] { return MergeCommand(*merge); }; });

  suite_cmd->callback([=] {
    if (merge_cmd->parsed()) return;
    suite->video = !*no_video;
    suite->report = !*no_report;
    *selected = [suite] {
      if (suite->file.empty()) throw InputError("<command line>", 0, "FILE", "give a suite file");
      return SuiteCommand(*suite);
    };
  });
}

}  // namespace stonewalk
