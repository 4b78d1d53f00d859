// `stonewalk robustness SCENARIO --out DIR`: the robustness envelope of the default
// controller on a scenario. Per seed a nominal run gives the course and the step times;
// then, each as one task on the workers, (a) per push direction and phase the largest
// impulse on the pelvis that still passes (FindEdge to 1 N·s), beside the pendulum's
// bound for that push on those stones (control/push_bound.h), and (b) per [model] or
// [sensing] key how far below and above nominal it may go and still pass. A run passes as
// a suite's does (suite/run_verdict.h). Everything is written into DIR.partial-<pid> and
// renamed into place at the end.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/command_registry.h"
#include "app/commands.h"
#include "control/push_bound.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/json_file.h"
#include "core/run_directory.h"
#include "core/scenario.h"
#include "model/model.h"
#include "report/robustness_page.h"
#include "run_files/run_paths.h"
#include "run_files/steps_csv.h"
#include "run_files/stones_json.h"
#include "run_files/trace_csv.h"
#include "sim/walking_settings.h"
#include "suite/envelope_search.h"
#include "suite/run_verdict.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

struct RobustnessOptions {
  std::string scenario;
  std::string out;
  std::string seeds = "1001";
  int steps = 10;
  int push_step = 4;
  double push_duration = 0.1;
  int directions = 8;
  std::vector<double> phases{0.0, 0.25, 0.5, 0.75};
  double max_impulse = 120.0;
  unsigned jobs = 1;
  std::string only;               // "", "push" or "mismatch"
  std::vector<std::string> keys;  // the mismatch keys searched; empty: all
  bool keep_runs = false;         // keep every run directory under DIR/cases
};

// The unit vector of a push direction [deg], exact along the axes: cos 90° is 6e-17 in
// floating point, and near the edge a run is sensitive enough that a 7e-15 N force across
// a sideways push of 110 N turned a pass into a fall.
Eigen::Vector2d DirectionOf(double degrees) {
  const double angle = degrees * kPi / 180.0;
  const auto exact = [](double v) { return std::abs(v) < 1e-12 ? 0.0 : v; };
  return {exact(std::cos(angle)), exact(std::sin(angle))};
}

InputError Bad(const std::string& key, const std::string& what) {
  return InputError("<command line>", 0, key, what);
}

// "1001", "1001,1003" or "1001-1005" (and mixtures: "1,5-7").
std::vector<std::uint64_t> ParseSeeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    const size_t dash = item.find('-', 1);
    const std::uint64_t first = ParseSeed(item.substr(0, dash));
    const std::uint64_t last = dash == std::string::npos ? first : ParseSeed(item.substr(dash + 1));
    if (last < first || last - first > 1000) throw Bad("--seeds", "bad range '" + item + "'");
    for (std::uint64_t s = first; s <= last; ++s) seeds.push_back(s);
  }
  if (seeds.empty()) throw Bad("--seeds", "give at least one seed");
  return seeds;
}

// One key of [model] or [sensing]: the nominal value and how far the search goes.
struct MismatchKey {
  const char* name;
  double nominal, low, high, resolution;  // low == nominal: searched upwards only
  void (*set)(Scenario*, double);
};

const std::vector<MismatchKey>& MismatchKeys() {
  // The limits stay inside the scenario file's ranges (core/scenario.cc).
  static const std::vector<MismatchKey> keys = {
      {"model.mass_scale", 1.0, 0.5, 2.0, 0.01,
       [](Scenario* s, double v) { s->model.mass_scale = v; }},
      {"model.friction", 1.0, 0.1, 2.0, 0.01, [](Scenario* s, double v) { s->model.friction = v; }},
      {"model.spring_stiffness_scale", 1.0, 0.3, 3.0, 0.01,
       [](Scenario* s, double v) { s->model.spring_stiffness_scale = v; }},
      {"model.torque_limit_scale", 1.0, 0.3, 2.0, 0.01,
       [](Scenario* s, double v) { s->model.torque_limit_scale = v; }},
      {"sensing.latency_ticks", 0.0, 0.0, 40.0, 1.0,
       [](Scenario* s, double v) { s->sensing.latency_ticks = static_cast<int>(std::lround(v)); }},
      {"sensing.joint_noise", 0.0, 0.0, 0.05, 0.0005,
       [](Scenario* s, double v) { s->sensing.joint_noise = v; }},
      {"sensing.imu_noise", 0.0, 0.0, 0.05, 0.0005,
       [](Scenario* s, double v) { s->sensing.imu_noise = v; }},
  };
  return keys;
}

// What a seed's nominal run tells the push cases.
struct SeedCourse {
  std::uint64_t seed = 0;
  bool passed = false;
  std::string reason;
  double ss_start = 0.0, ss_duration = 0.0;  // the pushed step's single support [s]
  std::string stance;                        // its stance foot
  std::vector<Eigen::Vector2d> steps;        // P_{k+1} − P_k from its stance stone on
  double mass = 0.0, com_height = 0.0;       // the pendulum's m and z0 there
};

// The settings of the pendulum the bound uses: the planned mode's CoP limits and step
// durations (sim/walking_settings.h), the scenario's window, the run's mass and z0.
PushBoundSettings PendulumOf(const Scenario& scenario, const SeedCourse& course) {
  const WalkingControllerSettings w = DefaultWalkingControllerSettings();
  PushBoundSettings s;
  s.gait = w.gait;
  s.gait.com_height = course.com_height;
  s.mass = course.mass;
  s.window = scenario.terrain.tolerance;
  s.single_shortest = w.timing.shortest;
  s.single_longest = w.timing.longest;
  s.double_shortest = w.load_timing.shortest;
  s.double_longest = w.load_timing.longest;
  s.tail_steps = 0;  // the course ends at its last stone: the robot stops there
  return s;
}

// Reads the nominal run: the pushed step's single support from trace.csv (the ss ticks
// up to its touchdown), the stones after its stance stone, and m and z0 from scene.xml
// at the single support's start.
SeedCourse ReadSeedCourse(const std::string& dir, int push_step, SeedCourse course) {
  using namespace run_files;
  const std::vector<StepRow> steps = ReadStepsCsv(RunFilePath(dir, kStepsCsv));
  const TraceData trace = ReadTraceCsv(RunFilePath(dir, kTraceCsv));
  const terrain::Course stones = ReadStonesJson(RunFilePath(dir, kStonesJson));
  if (static_cast<int>(steps.size()) <= push_step) {
    throw std::runtime_error("the nominal run has no touchdown of step " +
                             std::to_string(push_step));
  }
  const double touchdown = steps[push_step].t;
  size_t row = 0;
  while (row + 1 < trace.rows() && trace.t[row + 1] <= touchdown) ++row;
  size_t first = row;
  while (first > 0 && trace.domain[first - 1] == "ss") --first;
  course.ss_start = trace.t[first];
  course.ss_duration = trace.t[row] - trace.t[first];
  course.stance = trace.stance[first];
  for (size_t k = push_step; k < stones.stones.size(); ++k) {
    course.steps.push_back(stones.stones[k].target - stones.stones[k - 1].target);
  }
  const ModelPtr model = LoadModel(RunFilePath(dir, kSceneXml));
  const DataPtr data = MakeData(model.get());
  std::copy_n(trace.qpos_row(first), model->nq, data->qpos);
  mj_forward(model.get(), data.get());
  int root = -1;  // the robot's free body: its subtree is the whole robot
  for (int j = 0; j < model->njnt && root < 0; ++j) {
    if (model->jnt_type[j] == mjJNT_FREE) root = model->jnt_bodyid[j];
  }
  if (root < 0) throw std::runtime_error(dir + "/scene.xml has no free joint");
  course.mass = model->body_subtreemass[root];
  course.com_height = data->subtree_com[3 * root + 2] - stones.stones[push_step - 1].top_z;
  return course;
}

// Runs one case into `dir` and judges it; a case that throws (a run the simulator could
// not go on with) fails.
bool Passes(const RobustnessOptions& options, std::uint64_t seed, const std::string& dir,
            std::function<void(Scenario*)> adjust, std::string* reason = nullptr) {
  RunCommandOptions run;
  run.scenario = options.scenario;
  run.seed = seed;
  run.steps = options.steps;
  run.out = dir;
  run.video = false;
  run.report = false;
  run.render_beside = false;
  run.quiet = true;
  run.adjust = std::move(adjust);
  bool passed = false;
  try {
    RunCommand(run);
    const RunVerdict verdict = JudgeRunDirectory(dir);
    passed = verdict.passed;
    if (reason) *reason = verdict.reason;
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    if (reason) *reason = e.what();
  }
  if (reason == nullptr && !options.keep_runs) {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  return passed;
}

// The workers: each takes the next task and runs it. An exception (an interrupt too) stops
// the others taking new tasks and is thrown again once all have joined.
void RunTasks(std::vector<std::function<void()>>& tasks, unsigned jobs) {
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::exception_ptr first;
  const auto worker = [&] {
    for (size_t i = next++; i < tasks.size() && !stop; i = next++) {
      try {
        tasks[i]();
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!first) first = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> workers;
  const size_t count = std::min<size_t>(std::max(1u, jobs), tasks.size());
  for (size_t w = 0; w < count; ++w) workers.emplace_back(worker);
  for (auto& t : workers) t.join();
  ThrowIfInterrupted();
  if (first) std::rethrow_exception(first);
}

class Progress {
 public:
  Progress(std::string label, size_t total)
      : label_(std::move(label)), total_(total), start_(std::chrono::steady_clock::now()) {}
  void Done(const std::string& line) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "%s [%zu/%zu, %.0f s, about %.0f s left] %s\n", label_.c_str(), done_,
                 total_, elapsed, elapsed / done_ * (total_ - done_), line.c_str());
    std::fflush(stderr);
  }

 private:
  std::mutex mutex_;
  std::string label_;
  size_t total_;
  std::chrono::steady_clock::time_point start_;
  size_t done_ = 0;
};

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[160];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

void Validate(const RobustnessOptions& o, const Scenario& scenario) {
  if (o.out.empty()) throw Bad("--out", "give --out DIR");
  if (o.steps < 2 || o.steps > 10000) throw Bad("--steps", "expected 2 to 10000");
  if (!scenario.terrain.targets.empty()) {
    throw Bad("--steps", "the scenario lists explicit targets; give one with length/width ranges");
  }
  if (o.push_step < 1 || o.push_step > o.steps - 2) {
    throw Bad("--push-step", "expected 1 to --steps − 2 (steps after the push to recover)");
  }
  if (!(o.push_duration >= 0.001 && o.push_duration <= 0.3)) {
    throw Bad("--push-duration", "expected 0.001 to 0.3 s");
  }
  if (o.directions < 1 || o.directions > 64) throw Bad("--directions", "expected 1 to 64");
  if (o.phases.empty()) throw Bad("--phases", "give at least one phase");
  for (double p : o.phases) {
    if (!(p >= 0.0 && p < 1.0)) throw Bad("--phases", "each phase in [0, 1)");
  }
  if (!(o.max_impulse >= 1.0 && o.max_impulse <= 1000.0)) {
    throw Bad("--max-impulse", "expected 1 to 1000 N·s");
  }
  if (!o.only.empty() && o.only != "push" && o.only != "mismatch") {
    throw Bad("--only", "expected push or mismatch");
  }
  for (const std::string& name : o.keys) {
    const auto& keys = MismatchKeys();
    if (std::none_of(keys.begin(), keys.end(),
                     [&](const MismatchKey& k) { return k.name == name; })) {
      throw Bad("--keys", "unknown key '" + name +
                              "' (model.mass_scale, model.friction, "
                              "model.spring_stiffness_scale, model.torque_limit_scale, "
                              "sensing.latency_ticks, sensing.joint_noise, sensing.imu_noise)");
    }
  }
}

int RobustnessCommand(const RobustnessOptions& options) {
  // Everything is read and checked before the first file is written.
  const Scenario scenario = LoadScenario(options.scenario);
  Validate(options, scenario);
  const std::vector<std::uint64_t> seeds = ParseSeeds(options.seeds);
  DefaultController(scenario);  // a bad [controller] table or gait file: exit 2 now
  const auto start = std::chrono::steady_clock::now();
  StagedDirectory staged(options.out);
  const fs::path cases = fs::path(staged.path()) / "cases";
  fs::create_directories(cases);
  const std::string label = "robustness " + scenario.name;

  // 1. The nominal runs.
  std::vector<SeedCourse> courses(seeds.size());
  std::vector<std::function<void()>> nominal;
  Progress nominal_progress(label + " nominal", seeds.size());
  std::atomic<int> runs{0};
  for (size_t i = 0; i < seeds.size(); ++i) {
    nominal.push_back([&, i] {
      SeedCourse& c = courses[i];
      c.seed = seeds[i];
      const std::string dir = (cases / ("nominal-s" + std::to_string(c.seed))).string();
      ++runs;
      c.passed = Passes(options, c.seed, dir, nullptr, &c.reason);
      if (c.passed) c = ReadSeedCourse(dir, options.push_step, c);
      std::error_code ec;
      if (!options.keep_runs) fs::remove_all(dir, ec);
      nominal_progress.Done("seed " + std::to_string(c.seed) + ": " +
                            (c.passed ? "passes" : "FAILS, " + c.reason));
    });
  }
  RunTasks(nominal, options.jobs);

  // 2. The push cells and the mismatch sides of every seed whose nominal run passes.
  struct Cell {
    size_t seed;
    double direction_deg, phase;
    PushBound bound;
    Edge edge;
  };
  struct Side {
    size_t seed, key;
    bool upward;
    Edge edge;
  };
  std::vector<Cell> cells;
  std::vector<Side> sides;
  for (size_t i = 0; i < courses.size(); ++i) {
    if (!courses[i].passed) continue;
    if (options.only != "mismatch") {
      const PushBoundSettings pendulum = PendulumOf(scenario, courses[i]);
      for (double phase : options.phases) {
        for (int d = 0; d < options.directions; ++d) {
          Cell cell{i, 360.0 * d / options.directions, phase, {}, {}};
          PushCase push;
          push.steps = courses[i].steps;
          push.elapsed = phase * courses[i].ss_duration;
          push.duration = options.push_duration;
          push.direction = DirectionOf(cell.direction_deg);
          cell.bound = MaxRecoverableImpulse(pendulum, push);
          cells.push_back(cell);
        }
      }
    }
    if (options.only != "push") {
      for (size_t k = 0; k < MismatchKeys().size(); ++k) {
        const MismatchKey& key = MismatchKeys()[k];
        if (!options.keys.empty() &&
            std::find(options.keys.begin(), options.keys.end(), key.name) == options.keys.end()) {
          continue;
        }
        if (key.low < key.nominal) sides.push_back({i, k, false, {}});
        sides.push_back({i, k, true, {}});
      }
    }
  }
  std::vector<std::function<void()>> tasks;
  Progress progress(label, cells.size() + sides.size());
  for (Cell& cell : cells) {
    tasks.push_back([&] {
      const SeedCourse& course = courses[cell.seed];
      const double t = course.ss_start + cell.phase * course.ss_duration;
      const Eigen::Vector2d direction = DirectionOf(cell.direction_deg);
      EdgeSearch search{0.0, options.max_impulse, 1.0,
                        std::clamp(std::round(cell.bound.impulse), 4.0, options.max_impulse)};
      cell.edge = FindEdge(search, [&](double impulse) {
        ++runs;
        const std::string dir =
            (cases / Format("s%.0f-d%03.0f-p%.2f", static_cast<double>(course.seed),
                            cell.direction_deg, cell.phase))
                .string() +
            Format("-J%.0f", impulse);
        return Passes(options, course.seed, dir, [&](Scenario* s) {
          const double force = impulse / options.push_duration;
          s->pushes.push_back(
              {t, {force * direction.x(), force * direction.y(), 0.0}, options.push_duration});
        });
      });
      progress.Done("seed " + std::to_string(course.seed) +
                    Format(": push %.0f° at phase %.2f: ", cell.direction_deg, cell.phase) +
                    Format("%.0f N·s survived (pendulum bound %.1f), %.0f runs", cell.edge.passed,
                           cell.bound.impulse, cell.edge.trials));
    });
  }
  for (Side& side : sides) {
    tasks.push_back([&] {
      const MismatchKey& key = MismatchKeys()[side.key];
      const std::uint64_t seed = courses[side.seed].seed;
      const double limit = side.upward ? key.high : key.low;
      side.edge = FindEdge({key.nominal, limit, key.resolution, limit}, [&](double value) {
        ++runs;
        const std::string dir =
            (cases / ("s" + std::to_string(seed) + "-" + key.name)).string() + Format("-%g", value);
        return Passes(options, seed, dir, [&](Scenario* s) { key.set(s, value); });
      });
      progress.Done("seed " + std::to_string(seed) + ": " + key.name +
                    (side.upward ? " up" : " down") +
                    Format(" to %g: passes at %g", limit, side.edge.passed) +
                    (side.edge.failed ? Format(", fails at %g", *side.edge.failed) : "") +
                    Format(", %.0f runs", side.edge.trials));
    });
  }
  RunTasks(tasks, options.jobs);

  // 3. robustness.json, the figure and the page.
  json doc;
  doc["scenario"] = scenario.name;
  doc["seeds"] = seeds;
  doc["steps"] = options.steps;
  doc["push"] = {{"step", options.push_step},
                 {"duration_s", options.push_duration},
                 {"directions", options.directions},
                 {"phases", options.phases},
                 {"max_impulse_Ns", options.max_impulse},
                 {"on", "pelvis"}};
  const WalkingControllerSettings w = DefaultWalkingControllerSettings();
  doc["pendulum"] = {{"zmp_limit_m", {w.gait.zmp_limit.x(), w.gait.zmp_limit.y()}},
                     {"window_m", scenario.terrain.tolerance},
                     {"single_support_s", {w.timing.shortest, w.timing.longest}},
                     {"double_support_s", {w.load_timing.shortest, w.load_timing.longest}},
                     {"gravity", w.gait.gravity}};
  json nominal_runs = json::array();
  for (const SeedCourse& c : courses) {
    json entry = {{"seed", c.seed}, {"passed", c.passed}};
    if (!c.passed) entry["reason"] = c.reason;
    if (c.passed) {
      entry["single_support_start_s"] = c.ss_start;
      entry["single_support_s"] = c.ss_duration;
      entry["stance"] = c.stance;
      entry["mass_kg"] = c.mass;
      entry["com_height_m"] = c.com_height;
    }
    nominal_runs.push_back(entry);
  }
  doc["nominal"] = nominal_runs;
  json pushes = json::array();
  for (const Cell& cell : cells) {
    const SeedCourse& c = courses[cell.seed];
    json entry = {{"seed", c.seed},
                  {"direction_deg", cell.direction_deg},
                  {"phase", cell.phase},
                  {"t_s", c.ss_start + cell.phase * c.ss_duration},
                  {"survived_Ns", cell.edge.passed},
                  {"failed_Ns", cell.edge.failed ? json(*cell.edge.failed) : json(nullptr)},
                  {"bound_Ns", cell.bound.impulse},
                  {"bound_axis", cell.bound.limiting_axis == 0   ? "x"
                                 : cell.bound.limiting_axis == 1 ? "y"
                                                                 : "none"},
                  {"bound_single_support_s", cell.bound.single_support},
                  {"ratio", cell.bound.impulse > 0 ? json(cell.edge.passed / cell.bound.impulse)
                                                   : json(nullptr)},
                  {"runs", cell.edge.trials}};
    pushes.push_back(entry);
  }
  doc["pushes"] = pushes;
  json mismatch = json::array();
  for (const Side& side : sides) {
    const MismatchKey& key = MismatchKeys()[side.key];
    mismatch.push_back({{"seed", courses[side.seed].seed},
                        {"key", key.name},
                        {"nominal", key.nominal},
                        {"side", side.upward ? "high" : "low"},
                        {"limit", side.upward ? key.high : key.low},
                        {"passes_to", side.edge.passed},
                        {"fails_at", side.edge.failed ? json(*side.edge.failed) : json(nullptr)},
                        {"runs", side.edge.trials}});
  }
  doc["mismatch"] = mismatch;
  doc["runs"] = runs.load();
  doc["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::error_code ec;
  if (!options.keep_runs) fs::remove_all(cases, ec);
  doc = SummariseRobustness(doc);
  WriteJson((fs::path(staged.path()) / "robustness.json").string(), doc);
  WriteRobustnessPage(staged.path(), doc);
  staged.Commit();
  std::printf("robustness %s: %d runs -> %s\n", scenario.name.c_str(), runs.load(),
              (fs::path(staged.final_path()) / "index.html").c_str());
  return 0;
}

}  // namespace

void AddRobustnessCommands(CLI::App& app, CommandAction* selected) {
  auto o = std::make_shared<RobustnessOptions>();
  CLI::App* cmd = app.add_subcommand(
      "robustness", "The largest pushes and model/sensing mismatches a scenario still passes");
  cmd->footer(
      "Per seed: a nominal run; then per push direction (0 deg = +x, forward; 90 = +y, left)\n"
      "and phase of the pushed step's single support, the largest impulse on the pelvis\n"
      "(a constant force for --push-duration) that still passes, by bisection to 1 N*s, beside\n"
      "the linear inverted pendulum's bound for that push on those stones; and per [model] or\n"
      "[sensing] key (mass_scale, friction, spring_stiffness_scale, torque_limit_scale,\n"
      "latency_ticks, joint_noise, imu_noise) the farthest value below and above nominal that\n"
      "still passes. A run passes as in a suite: completed, every touchdown on its stone within\n"
      "the window, no QP failure, barriers >= -1 mm. Writes DIR/robustness.json, DIR/index.html\n"
      "and DIR/envelope.{png,svg}. Exit 0 when written, 2 bad input (nothing written), 3\n"
      "internal error, 130 interrupted (nothing written).");
  cmd->add_option("SCENARIO", o->scenario, "flat, case1, case2, case3 or a .toml file")->required();
  cmd->add_option("--out", o->out, "output directory (required; its parent must exist)");
  cmd->add_option("--seeds,--seed", o->seeds, "terrain seeds: N, N,M or N-M (default 1001)");
  cmd->add_option("--steps", o->steps, "steps per run (default 10)");
  cmd->add_option("--push-step", o->push_step,
                  "the step whose single support is pushed (default 4; 1 to steps-2)");
  cmd->add_option("--push-duration", o->push_duration, "push duration [s] (default 0.1)");
  cmd->add_option("--directions", o->directions,
                  "push directions, evenly spaced from 0 deg (default 8)");
  cmd->add_option("--phases", o->phases,
                  "shares of the single support at which the push begins (default 0 0.25 0.5 "
                  "0.75)")
      ->delimiter(',');
  cmd->add_option("--max-impulse", o->max_impulse, "largest impulse tried [N*s] (default 120)");
  cmd->add_option("--jobs,--workers", o->jobs, "runs at a time (default 1)")
      ->check(CLI::Range(1u, 256u));
  cmd->add_option("--only", o->only, "push or mismatch: only that part");
  cmd->add_flag("--keep-runs", o->keep_runs,
                "keep every run's directory in DIR/cases/ (no video or report; large)");
  cmd->add_option("--keys", o->keys, "only these mismatch keys, e.g. model.friction (default all)")
      ->delimiter(',');
  cmd->callback([=] { *selected = [o] { return RobustnessCommand(*o); }; });
}

}  // namespace stonewalk
