#include "render/run_files.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "run_files/run_json.h"
#include "run_files/run_paths.h"
#include "run_files/steps_csv.h"
#include "run_files/stones_json.h"
#include "run_files/trace_csv.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

// The rows the renderer replays: t, qpos, domain, stance and h1..h4 of trace.csv.
TraceSamples ReadTrace(const std::string& path, int nq) {
  run_files::TraceData data = run_files::ReadTraceCsv(path);
  if (data.rows() == 0) throw InputError(path, 0, "", "no rows");
  if (data.shape.nq != nq) {
    throw InputError(path, 1, "qpos" + std::to_string(data.shape.nq),
                     "the trace has " + std::to_string(data.shape.nq) +
                         " qpos columns, the scene's model nq = " + std::to_string(nq));
  }
  TraceSamples trace;
  trace.nq = nq;
  trace.t = std::move(data.t);
  trace.qpos = std::move(data.qpos);
  trace.domain = std::move(data.domain);
  trace.stance = std::move(data.stance);
  trace.barriers.resize(trace.t.size());
  for (size_t r = 0; r < trace.t.size(); ++r) {
    for (size_t k = 0; k < 4; ++k) trace.barriers[r][k] = data.h[k][r];
  }
  return trace;
}

std::vector<StoneWindow> ReadStones(const std::string& path) {
  const terrain::Course course = run_files::ReadStonesJson(path);
  std::vector<StoneWindow> stones;
  for (const terrain::Stone& stone : course.stones) {
    StoneWindow window;
    window.index = stone.index;
    window.foot = ToString(stone.foot);
    window.target = {stone.target.x(), stone.target.y()};
    window.tolerance = stone.tolerance;
    window.top_z = stone.top_z;
    window.center = {stone.center.x(), stone.center.y(), stone.center.z()};
    window.half_size = {stone.half_size.x(), stone.half_size.y(), stone.half_size.z()};
    stones.push_back(window);
  }
  return stones;
}

std::vector<Touchdown> ReadTouchdowns(const std::string& path) {
  std::vector<Touchdown> touchdowns;
  for (const run_files::StepRow& row : run_files::ReadStepsCsv(path)) {
    touchdowns.push_back(Touchdown{row.step, ToString(row.foot), row.t});
  }
  return touchdowns;
}

// Title and format from run.json, when the run has one.
void ReadRunJson(const std::string& run_dir, RunFiles& run) {
  const std::string path = run_files::RunFilePath(run_dir, run_files::kRunJson);
  std::string name = fs::path(run_dir).lexically_normal().filename().string();
  if (name.empty()) name = fs::path(run_dir).lexically_normal().parent_path().filename().string();
  run.title = name;
  if (!fs::exists(path)) return;
  const run_files::RunJson run_json = run_files::RunJson::Read(path);
  run.title = RunTitle(run_json.scenario(), run_json.seed());
  run.format = run_json.render();
  const VideoFormat& f = run.format;
  if (f.width <= 0 || f.height <= 0 || f.width % 2 != 0 || f.height % 2 != 0 || !(f.fps > 0.0) ||
      !std::isfinite(f.fps)) {
    throw InputError(path, 0, "render", "frame size must be positive and even, fps positive");
  }
}

}  // namespace

size_t TraceSamples::RowAt(double time) const {
  const auto after = std::upper_bound(t.begin(), t.end(), time + 1e-9);
  return after == t.begin() ? 0 : static_cast<size_t>(after - t.begin()) - 1;
}

std::string RunTitle(const std::string& scenario, long long seed) {
  return scenario + "  seed " + std::to_string(seed);
}

RunFiles LoadRunSetup(const std::string& run_dir) {
  if (!fs::is_directory(run_dir)) throw InputError(run_dir, 0, "", "not a run directory");
  RunFiles run;
  run.dir = run_dir;
  run.model = LoadModel(run_files::RunFilePath(run_dir, run_files::kSceneXml));
  run.trace.nq = run.model->nq;
  run.stones = ReadStones(run_files::RunFilePath(run_dir, run_files::kStonesJson));
  return run;
}

RunFiles LoadRun(const std::string& run_dir) {
  RunFiles run = LoadRunSetup(run_dir);
  run.trace = ReadTrace(run_files::RunFilePath(run_dir, run_files::kTraceCsv), run.model->nq);
  run.touchdowns = ReadTouchdowns(run_files::RunFilePath(run_dir, run_files::kStepsCsv));
  ReadRunJson(run_dir, run);
  return run;
}

}  // namespace stonewalk
