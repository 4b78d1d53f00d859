// `stonewalk bench`: the performance figures of docs/method.md §7, measured on this machine.
// Each figure comes from real work: a real closed-loop run, real mj_step calls on the
// run's own scene, and the whole demo in a child process (wall time, peak memory).
// Timings are medians of many samples because the machine is shared and noisy.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "app/command_registry.h"
#include "app/commands.h"
#include "core/allocation_counter.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/json_file.h"
#include "core/scenario.h"
#include "core/statistics.h"
#include "gait/gait_config.h"
#include "gait/gait_optimizer.h"
#include "model/model.h"
#include "render/replay.h"
#include "sim/run_loop.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A scratch directory removed when the benchmark ends.
struct ScratchDir {
  fs::path path;
  ScratchDir() {
    path = fs::temp_directory_path() / ("stonewalk-bench-" + std::to_string(getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

struct ChildExit {
  int status = -1;  // exit status, -1 when it did not exit normally
  rusage usage{};   // its resource usage (peak RSS)
};

// Runs `path args...` in its own process group and waits for it, polling so that
// SIGINT/SIGTERM reach it: the group gets SIGTERM (SIGKILL after half a second), is
// reaped, and Interrupted is thrown.
ChildExit RunChild(const std::string& path, const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    setpgid(0, 0);
    execv(path.c_str(), argv.data());
    _exit(127);
  }
  setpgid(pid, pid);  // also here, so the group exists before any kill below
  ChildExit child;
  int status = 0;
  auto kill_deadline = Clock::time_point::max();
  for (;;) {
    const pid_t done = wait4(pid, &status, WNOHANG, &child.usage);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) throw std::runtime_error("wait4 failed");
    if (InterruptRequested() && kill_deadline == Clock::time_point::max()) {
      kill(-pid, SIGTERM);
      kill_deadline = Clock::now() + std::chrono::milliseconds(500);
    }
    if (Clock::now() > kill_deadline) kill(-pid, SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ThrowIfInterrupted();
  child.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return child;
}

// `command` through /bin/sh (RunChild): for the compile and the sample's redirections.
int RunShell(const std::string& command) {
  return RunChild("/bin/sh", {"sh", "-c", command}).status;
}

// A closed loop with rendering off, on this thread (one core): `name` for `steps` steps
// (0: the scenario's own) on `seed` (0: its own).
nlohmann::json SimulateForBench(const std::string& name, int steps, std::uint64_t seed,
                                const fs::path& run_dir) {
  Scenario scenario = LoadScenario(name);
  if (steps > 0) scenario.walk.steps = steps;
  if (seed > 0) scenario.terrain.seed = seed;
  RunSettings settings;
  settings.robot_xml = DefaultModelPath();
  settings.allocation_count = HeapAllocations;  // the closed loop runs alone here
  settings.interrupted = InterruptRequested;
  fs::create_directories(run_dir);
  const RunOutcome outcome = SimulateRun(scenario, settings, DefaultController(scenario), run_dir);
  ThrowIfInterrupted();
  return outcome.summary;
}

// The closed loop on flat (10 steps) and on case3 (seed 1001, 30 steps): simulated seconds
// per wall second of the run loop (and of all of SimulateRun on flat), and the controller's
// tick time, ticks over 1 ms and heap allocations per tick over each whole run.
nlohmann::json MeasureClosedLoop(const fs::path& flat_dir, const fs::path& case3_dir) {
  const nlohmann::json run = SimulateForBench("flat", 10, 0, flat_dir);
  const nlohmann::json& tick = run["control_tick"];
  const double simulated = run["simulated_time_s"].get<double>();
  nlohmann::json j = {
      // The loop alone (physics, controller, trace); setup (course, scene, model compile) apart.
      {"realtime_factor", simulated / run["timings"]["loop_wall_s"].get<double>()},
      {"realtime_factor_with_setup", simulated / run["timings"]["simulate_wall_s"].get<double>()},
      {"control_tick_us",
       {{"median", tick["median_us"]}, {"p99", tick["p99_us"]}, {"max", tick["max_us"]}}},
      {"ticks_over_1ms", tick["over_1ms"]},
      {"allocations_per_tick", tick["allocations_per_tick"]},
      {"closed_loop_simulated_s", run["simulated_time_s"]},
      {"closed_loop_status", run["status"]},
      {"controller", run["controller"]}};
  if (case3_dir.empty()) return j;
  const nlohmann::json stones = SimulateForBench("case3", 30, 1001, case3_dir);
  const nlohmann::json& stones_tick = stones["control_tick"];
  j["realtime_factor_case3"] =
      stones["simulated_time_s"].get<double>() / stones["timings"]["loop_wall_s"].get<double>();
  j["case3"] = {{"control_tick_us",
                 {{"median", stones_tick["median_us"]},
                  {"p99", stones_tick["p99_us"]},
                  {"max", stones_tick["max_us"]}}},
                {"ticks_over_1ms", stones_tick["over_1ms"]},
                {"allocations_per_tick", stones_tick["allocations_per_tick"]},
                {"simulated_s", stones["simulated_time_s"]},
                {"status", stones["status"]}};
  return j;
}

// mj_step alone on the run's own scene, from the `stand` keyframe with the motors
// holding their keyframe commands, so contacts are those of standing on the course.
nlohmann::json MeasurePhysicsStep(const fs::path& run_dir) {
  ModelPtr model = LoadModel((run_dir / "scene.xml").string());
  DataPtr data = MakeData(model.get());
  ResetToKeyframe(model.get(), data.get(), "stand");
  std::vector<double> us;
  const int steps = 4000;
  us.reserve(steps);
  for (int i = 0; i < steps; ++i) {
    if (i % 100 == 0) ThrowIfInterrupted();
    const auto start = Clock::now();
    mj_step(model.get(), data.get());
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
  }
  return {{"median", Percentile(us, 0.5)}, {"p99", Percentile(us, 0.99)}, {"samples", steps}};
}

// Our video pipeline on the closed-loop run at 1280×720, 30 fps: frames per second of
// rendering alone (the rendering thread's time) and of render + H.264 encode (wall).
nlohmann::json MeasureRender(const fs::path& run_dir, const fs::path& work) {
  const RunFiles run = LoadRun(run_dir.string());
  VideoOptions options;
  options.width = 1280;
  options.height = 720;
  options.fps = 30.0;
  const VideoSummary video = RenderVideo(run, (work / "bench.mp4").string(), options);
  return {{"render_fps", video.frames / video.timing.render_s},
          {"render_encode_fps", video.frames / video.timing.wall_s},
          {"render_frames", video.frames}};
}

// MuJoCo's own off-screen sample (record.cc from libmujoco-samples), compiled now with
// -DMJ_OSMESA, rendering the same scene at 1280×720 with the same pinned settings
// (no multisampling). It steps the physics between frames as the sample does; its raw
// RGB frames are counted by the size of the file it writes.
nlohmann::json MeasureRecordSample(const fs::path& run_dir, const fs::path& work) {
  const std::string samples = "/usr/share/doc/libmujoco-samples/examples";
  if (!fs::exists(samples + "/record.cc")) {
    return {{"record_sample_fps", nullptr}, {"record_sample_note", "libmujoco-samples missing"}};
  }
  const std::string exe = (work / "record").string();
  const std::string compile = "g++ -O2 -std=c++17 -DMJ_OSMESA -I" + samples + " " + samples +
                              "/record.cc -o " + exe +
                              " $(pkg-config --cflags --libs osmesa)"
                              " -lmujoco 2>" +
                              (work / "record_build.log").string();
  if (RunShell(compile) != 0) {
    return {{"record_sample_fps", nullptr}, {"record_sample_note", "record.cc did not compile"}};
  }
  // The scene with the sample's offscreen buffer at 1280×720 and no multisampling.
  std::string xml;
  {
    std::ifstream in(run_dir / "scene.xml");
    xml.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto set_attr = [&xml](const std::string& name, const std::string& value) {
    const size_t at = xml.find(name + "=\"");
    if (at == std::string::npos) return;
    const size_t end = xml.find('"', at + name.size() + 2);
    xml.replace(at, end - at + 1, name + "=\"" + value + "\"");
  };
  set_attr("offwidth", "1280");
  set_attr("offheight", "720");
  const size_t quality = xml.find("<quality ");
  if (quality != std::string::npos) xml.insert(quality + 9, "offsamples=\"0\" ");
  const fs::path scene = run_dir / "scene_record_sample.xml";
  std::ofstream(scene) << xml;
  const double duration = 4.0, fps = 30.0;
  const fs::path frames_file = work / "record.rgb";
  const std::string run = exe + " " + scene.string() + " " + std::to_string(duration) + " " +
                          std::to_string(fps) + " " + frames_file.string() + " >/dev/null 2>&1";
  const auto start = Clock::now();
  RunShell(run);  // the sample exits 1
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const double frames = fs::exists(frames_file)
                            ? static_cast<double>(fs::file_size(frames_file)) / (1280 * 720 * 3)
                            : 0.0;
  return {{"record_sample_fps", frames / wall}, {"record_sample_frames", frames}};
}

// The HZD gait optimisation's wall time. `stonewalk gait optimize` records it in the
// gait file it writes (optimizer.result.wall_time_s), so by default it is read from the
// shipped gait; with --gait it is measured now, with the shipped config and its limits
// (up to its max_wall_time), and reported with IPOPT's status whether it converged or not.
// The gait library's build wall time, as `stonewalk gait library` recorded it in the
// shipped library (build.wall_time_s), with its gait count.
nlohmann::json MeasureGaitLibrary() {
  const fs::path library = fs::path(DefaultModelPath()).parent_path() / "gait_library.json";
  if (!fs::exists(library)) {
    return {{"gait_library_wall_s", nullptr}, {"gait_library_source", "no " + library.string()}};
  }
  const nlohmann::json build = ReadJson(library.string()).value("build", nlohmann::json::object());
  return {{"gait_library_wall_s", build.value("wall_time_s", nlohmann::json(nullptr))},
          {"gait_library_gaits", build.value("gaits", nlohmann::json(nullptr))},
          {"gait_library_source", library.string()}};
}

nlohmann::json MeasureGait(bool run_now) {
  const fs::path models = fs::path(DefaultModelPath()).parent_path();
  const fs::path gait_file = models / "gait_nominal.json";
  if (!run_now) {
    if (!fs::exists(gait_file)) {
      return {{"gait_optimize_wall_s", nullptr},
              {"gait_optimize_source", "no " + gait_file.string() +
                                           " (the optimisation has "
                                           "not converged yet); measure with --gait"}};
    }
    const nlohmann::json gait = ReadJson(gait_file.string());
    const nlohmann::json result =
        gait.value("optimizer", nlohmann::json::object()).value("result", nlohmann::json::object());
    return {{"gait_optimize_wall_s", result.value("wall_time_s", nlohmann::json(nullptr))},
            {"gait_optimize_status", result.value("status", nlohmann::json(nullptr))},
            {"gait_optimize_iterations", result.value("iterations", nlohmann::json(nullptr))},
            {"gait_optimize_source", gait_file.string()}};
  }
  const fs::path config_path = models / "gait_config.toml";
  const gait::GaitConfig config = gait::LoadGaitConfig(config_path.string());
  const gait::GaitResult result =
      gait::OptimizeGait(config, [](const gait::IterationInfo&) { return !InterruptRequested(); });
  return {{"gait_optimize_wall_s", result.wall_time},
          {"gait_optimize_status", result.status},
          {"gait_optimize_converged", result.converged},
          {"gait_optimize_wall_time_exceeded", result.wall_time_exceeded},
          {"gait_optimize_iterations", result.iterations},
          {"gait_optimize_max_wall_s", config.solver.max_wall_time},
          {"gait_optimize_source", "measured now with " + config_path.string()}};
}

// The whole `stonewalk demo` in a child process: wall time and peak resident memory.
nlohmann::json MeasureDemo(const fs::path& out_dir) {
  const auto start = Clock::now();
  const ChildExit demo =
      RunChild("/proc/self/exe", {"stonewalk", "demo", "--out", out_dir.string()});
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  return {{"demo_wall_s", wall},
          {"demo_peak_rss_mb", static_cast<double>(demo.usage.ru_maxrss) / 1024.0},
          {"demo_exit_status", demo.status}};
}

int BenchCommand(const std::string& only, const std::string& json_path, bool with_demo,
                 bool run_gait) {
  if (!only.empty() && only != "physics" && only != "render" && only != "demo" && only != "gait") {
    throw InputError("<command line>", 0, "--only",
                     "expected physics, render, demo or gait, got '" + only + "'");
  }
  ScratchDir scratch;
  nlohmann::json j;
  const fs::path run_dir = scratch.path / "flat";
  if (only.empty() || only == "physics") {
    std::fprintf(stderr, "bench: closed loop on flat and case3 (rendering off)...\n");
    j.update(MeasureClosedLoop(run_dir, scratch.path / "case3"));
    std::fprintf(stderr, "bench: mj_step on the same scene...\n");
    j["physics_step_us"] = MeasurePhysicsStep(run_dir);
  }
  if (only.empty() || only == "render") {
    if (!fs::exists(run_dir / "run.json")) MeasureClosedLoop(run_dir, {});
    std::fprintf(stderr, "bench: rendering 1280x720 video, then MuJoCo's record.cc sample...\n");
    j.update(MeasureRender(run_dir, scratch.path));
    j.update(MeasureRecordSample(run_dir, scratch.path));
  }
  if ((only.empty() && with_demo) || only == "demo") {
    std::fprintf(stderr, "bench: the whole demo...\n");
    j.update(MeasureDemo(scratch.path / "demo"));
  }
  if (only.empty() || only == "gait") {
    if (run_gait) std::fprintf(stderr, "bench: the gait optimisation (minutes)...\n");
    j.update(MeasureGait(run_gait));
    j.update(MeasureGaitLibrary());
  }
  j["versions"] = {{"stonewalk", STONEWALK_VERSION}, {"mujoco", mj_versionString()}};
  const std::string text = j.dump(2);
  std::printf("%s\n", text.c_str());
  if (!json_path.empty()) WriteJson(json_path, j);
  return 0;
}

}  // namespace

void AddBenchCommands(CLI::App& app, CommandAction* selected) {
  auto only = std::make_shared<std::string>();
  auto json_path = std::make_shared<std::string>();
  auto no_demo = std::make_shared<bool>(false);
  auto run_gait = std::make_shared<bool>(false);
  CLI::App* bench = app.add_subcommand(
      "bench", "Measure physics, closed-loop real-time factor and the whole demo");
  bench->add_option("--only", *only, "measure one part: physics, render, demo or gait");
  bench->add_option("--json", *json_path, "also write the figures to this JSON file");
  bench->add_flag("--no-demo", *no_demo, "skip the whole-demo measurement (it takes minutes)");
  bench->add_flag("--gait", *run_gait,
                  "run the gait optimisation now for its wall time (else: the gait file's)");
  bench->callback(
      [=] { *selected = [=] { return BenchCommand(*only, *json_path, !*no_demo, *run_gait); }; });
}

}  // namespace stonewalk
