#include "app/commands.h"

#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "app/command_registry.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/json_file.h"
#include "core/run_directory.h"
#include "core/scenario.h"
#include "model/model.h"
#include "render/live_media.h"
#include "render/run_media.h"
#include "report/html_report.h"
#include "sim/run_loop.h"
#include "sim/walking_controller.h"

namespace stonewalk {
namespace {

int ExitStatusFor(RunStatus status) { return status == RunStatus::kCompleted ? 0 : 1; }

// Progress on stderr when it is a terminal: one line, rewritten in place.
std::function<void(double, int, int)> ProgressPrinter(const std::string& label) {
  if (!isatty(STDERR_FILENO)) return nullptr;
  return [label](double t, int done, int planned) {
    std::fprintf(stderr, "\r%s: t = %5.2f s, step %d/%d", label.c_str(), t, done, planned);
    std::fflush(stderr);
  };
}

// Hands the simulated trace rows and touchdowns to the live video and strip.
class MediaObserver : public RunObserver {
 public:
  explicit MediaObserver(LiveRunMedia& media) : media_(media) {}
  void OnStart(const mjModel* m) override { media_.Start(m->nq); }
  void OnTouchdown(const run_files::StepRow& row) override {
    media_.AddTouchdown(row.step, ToString(row.foot), row.t);
  }
  void OnTick(const mjData* d, const StepContext& context, const TickRecord& record) override {
    media_.AddRow(d->time, d->qpos, ToString(context.domain), ToString(context.stance), record.h);
  }

 private:
  LiveRunMedia& media_;
};

// glibc keeps the memory a thread frees in that thread's arena for its later use, large
// blocks too once it has raised its mmap threshold (which it does as they are freed). A
// run hands it back at the end of each phase (simulation, video, report), or the demo's
// phases stacked up: each later video sat on 100-200 MB its other worker had freed.
void ReturnFreedMemory() { malloc_trim(0); }

// The lock of RunCommandOptions::video_turn (none without one).
std::unique_lock<std::mutex> TakeVideoTurn(std::mutex* turn) {
  return turn ? std::unique_lock<std::mutex>(*turn) : std::unique_lock<std::mutex>();
}

}  // namespace

ControllerFactory DefaultController(const Scenario& scenario) {
  WalkingControllerSettings settings = DefaultWalkingControllerSettings();
  settings.reference = scenario.controller.reference;
  settings.gait_path = scenario.controller.gait;
  settings.library_path = scenario.controller.library;
  settings.controller.step_barriers = scenario.controller.barriers;
  // The gait steps carry the barriers too (the paper's method); with barriers = false none.
  settings.gait_step_barriers = scenario.controller.barriers;
  if (!scenario.controller.dcm_feedback) settings.gait_dcm_feedback_rate = 0.0;
  settings.gait_swing_placement = scenario.controller.swing_placement;
  settings.gait_phase_from_entry = scenario.controller.phase_from_entry;
  settings.gait_early_unload = scenario.controller.early_unload;
  settings.gait_transition_blend = scenario.controller.transition_blend;
  settings.gait_monotone_phase = scenario.controller.monotone_phase;
  settings.gait_step_preview = scenario.controller.step_preview;
  // The [controller.<table>] values last: each sets its setting whatever the switches say.
  ApplyControllerSettings(scenario.controller.settings, &settings);
  return WalkingControllerFactory(scenario, settings);
}

// --seed as a whole decimal number in the scenario's range [0, 2^63 - 1].
std::uint64_t ParseSeed(const std::string& text) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end ||
      value > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    throw InputError("<command line>", 0, "--seed",
                     "expected a whole number from 0 to 9223372036854775807, got '" + text + "'");
  }
  return value;
}

int RunCommand(const RunCommandOptions& options) {
  Scenario scenario = LoadScenario(options.scenario);
  if (options.seed) scenario.terrain.seed = *options.seed;
  if (options.steps) {
    if (*options.steps < 1 || *options.steps > 10000) {
      throw InputError("<command line>", 0, "--steps", "expected 1 to 10000");
    }
    if (!scenario.terrain.targets.empty()) {
      throw InputError("<command line>", 0, "--steps",
                       "the scenario lists explicit targets; their count sets the steps");
    }
    scenario.walk.steps = *options.steps;
  }
  if (options.adjust) options.adjust(&scenario);
  const std::string out = options.out.empty() ? "output/" + scenario.name : options.out;
  // Before anything is written: a bad gait file (reference = "gait") is exit 2.
  const ControllerFactory controller = DefaultController(scenario);
  StagedDirectory staged(out);

  RunSettings settings;
  settings.robot_xml = DefaultModelPath();
  if (!options.quiet) settings.progress = ProgressPrinter("run " + scenario.name);
  settings.interrupted = InterruptRequested;
  const std::string dir = staged.path();
  std::unique_lock<std::mutex> video_turn;
  std::unique_ptr<LiveRunMedia> media;
  std::unique_ptr<MediaObserver> observer;
  if (options.video && options.render_beside) {
    video_turn = TakeVideoTurn(options.video_turn);
    media = std::make_unique<LiveRunMedia>(
        dir, RunTitle(scenario.name, static_cast<long long>(scenario.terrain.seed)),
        VideoFormat{scenario.render.width, scenario.render.height, scenario.render.fps});
    observer = std::make_unique<MediaObserver>(*media);
    settings.observer = observer.get();
  }
  const RunOutcome outcome = SimulateRun(scenario, settings, controller, dir);
  ReturnFreedMemory();
  if (settings.progress) std::fputc('\n', stderr);
  ThrowIfInterrupted();
  bool report_written = false;
  const auto write_report = [&](bool media_to_come) {
    if (!options.quiet) {
      std::fprintf(stderr, "%s: writing figures and report.html\n", scenario.name.c_str());
    }
    WriteRunReport(staged.path(), media_to_come);
    ReturnFreedMemory();
  };
  if (media) {
    if (!options.quiet) {
      std::fprintf(stderr, "%s: finishing video.mp4 and strip.png\n", scenario.name.c_str());
    }
    media->Finish();
  } else if (options.video) {
    // The report first, while another run may hold the video turn; it links the video and
    // strip written next (the run directory is complete only at its commit).
    if (options.report) {
      write_report(true);
      report_written = true;
    }
    video_turn = TakeVideoTurn(options.video_turn);
    ThrowIfInterrupted();  // the run holding the turn before may have stopped on a signal
    WriteRunVideo(dir, dir + "/video.mp4",
                  options.quiet ? nullptr : StderrFrameProgress(scenario.name + " video"));
  }
  if (options.video) ReturnFreedMemory();
  if (video_turn.owns_lock()) video_turn.unlock();
  // The strip after the turn: its renderer is small beside a video's, and the next run's
  // video need not wait for it.
  if (options.video && !media) WriteStrip(dir, dir + "/strip.png");
  if (options.report && !report_written) write_report(false);
  staged.Commit();
  const auto& counts = outcome.summary["counts"];
  if (!options.quiet) {
    std::printf("%s: %s, %d/%d touchdowns on their stones -> %s\n", scenario.name.c_str(),
                ToString(outcome.status), counts["on_stone"].get<int>(),
                counts["steps_planned"].get<int>(), staged.final_path().c_str());
  }
  return ExitStatusFor(outcome.status);
}

std::vector<RunResult> RunAll(std::vector<RunCommandOptions> runs, unsigned jobs,
                              const std::function<void(size_t, const RunResult&)>& on_done) {
  // The runs are independent: the workers take them in order. Each run owns its model,
  // data and files, so the files are those of a serial run. A run renders its video
  // after its simulation, one video at a time: a video's renderer and H.264 encoder hold
  // about 380 MB, and two at once took the demo to 1.05 GB, over its 1 GB budget.
  // Meanwhile another worker simulates its next run or writes a report.
  std::mutex video_turn;
  std::vector<RunResult> results(runs.size());
  std::atomic<size_t> next{0};
  const auto worker = [&] {
    for (size_t i = next++; i < runs.size(); i = next++) {
      RunCommandOptions& options = runs[i];
      options.render_beside = false;
      options.video_turn = &video_turn;
      const auto start = std::chrono::steady_clock::now();
      RunResult& result = results[i];
      try {
        result.status = InterruptRequested() ? 130 : RunCommand(options);
      } catch (const Interrupted&) {
        result.status = 130;
      } catch (const std::exception& e) {
        result.status = 3;
        result.error = e.what();
      }
      result.wall_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (on_done) on_done(i, result);
    }
  };
  std::vector<std::thread> workers;
  const size_t count = std::min<size_t>(std::max(1u, jobs), runs.size());
  for (size_t w = 0; w < count; ++w) workers.emplace_back(worker);
  for (auto& t : workers) t.join();
  return results;
}

int DemoCommand(const std::string& out_dir) {
  std::filesystem::create_directories(out_dir);
  const std::vector<std::string> names = BuiltinScenarioNames();
  std::vector<RunCommandOptions> runs(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    runs[i].scenario = names[i];
    runs[i].out = (std::filesystem::path(out_dir) / names[i]).string();
  }
  // Two workers: this machine's two cores.
  const std::vector<RunResult> results = RunAll(runs, 2);
  ThrowIfInterrupted();
  int worst = 0;
  for (size_t i = 0; i < names.size(); ++i) {
    if (!results[i].error.empty())
      std::fprintf(stderr, "stonewalk: %s: %s\n", names[i].c_str(), results[i].error.c_str());
    worst = std::max(worst, results[i].status);
  }
  if (worst > 1) return worst;  // a run is missing: no index that links to nothing
  WriteDemoIndex(out_dir, names);
  return worst;
}

void AddRunCommands(CLI::App& app, CommandAction* selected) {
  auto run = std::make_shared<RunCommandOptions>();
  auto seed = std::make_shared<std::string>();
  auto steps = std::make_shared<int>(0);
  CLI::App* run_cmd = app.add_subcommand("run", "Simulate one scenario into a run directory");
  run_cmd->add_option("SCENARIO", run->scenario, "flat, case1, case2, case3 or a .toml file")
      ->required();
  CLI::Option* seed_opt =
      run_cmd->add_option("--seed", *seed, "terrain seed (overrides the scenario)");
  CLI::Option* steps_opt =
      run_cmd->add_option("--steps", *steps, "number of steps (overrides the scenario)");
  run_cmd->add_option("--out", run->out, "run directory (default output/<scenario>)");
  auto no_video = std::make_shared<bool>(false);
  auto no_report = std::make_shared<bool>(false);
  run_cmd->add_flag("--no-video", *no_video, "do not render video.mp4 and strip.png");
  run_cmd->add_flag("--no-report", *no_report, "do not write figures/ and report.html");
  auto render_after = std::make_shared<bool>(false);
  run_cmd->add_flag("--render-after", *render_after,
                    "render the video after the simulation instead of beside it (same bytes)");
  run_cmd->callback([=] {
    if (*seed_opt) run->seed = ParseSeed(*seed);
    if (*steps_opt) run->steps = *steps;
    run->video = !*no_video;
    run->report = !*no_report;
    run->render_beside = !*render_after;
    *selected = [run] { return RunCommand(*run); };
  });

  auto demo_out = std::make_shared<std::string>("output");
  CLI::App* demo_cmd =
      app.add_subcommand("demo", "Run flat, case1, case2 and case3 with an index page");
  demo_cmd->add_option("--out", *demo_out, "output directory (default output)");
  demo_cmd->callback([=] { *selected = [demo_out] { return DemoCommand(*demo_out); }; });
}

}  // namespace stonewalk
