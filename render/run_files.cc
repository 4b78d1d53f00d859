#include "render/run_files.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/csv.h"
#include "core/error.h"
#include "core/json_file.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;

TraceSamples ReadTrace(const std::string& path, int nq) {
  const CsvTable table = ReadCsv(path);
  TraceSamples trace;
  trace.nq = nq;
  trace.t = table.numbers("t");
  const size_t rows = table.rows.size();
  if (rows == 0) throw InputError(path, 0, "", "no rows");
  std::vector<int> qpos_columns;
  for (int i = 0; i < nq; ++i) qpos_columns.push_back(table.column("qpos" + std::to_string(i)));
  const int stance = table.column("stance");
  const int domain = table.column("domain");
  std::array<int, 4> barrier_columns{};
  for (int k = 0; k < 4; ++k) barrier_columns[k] = table.column("h" + std::to_string(k + 1));

  trace.qpos.resize(rows * static_cast<size_t>(nq));
  trace.stance.resize(rows);
  trace.domain.resize(rows);
  trace.barriers.resize(rows);
  for (size_t r = 0; r < rows; ++r) {
    if (r > 0 && !(trace.t[r] >= trace.t[r - 1])) {
      throw InputError(path, CsvTable::line_of(r), "t", "time does not increase");
    }
    for (int i = 0; i < nq; ++i) {
      trace.qpos[r * static_cast<size_t>(nq) + static_cast<size_t>(i)] =
          table.number(r, qpos_columns[static_cast<size_t>(i)]);
    }
    trace.stance[r] = std::string(table.rows[r][static_cast<size_t>(stance)]);
    trace.domain[r] = std::string(table.rows[r][static_cast<size_t>(domain)]);
    for (int k = 0; k < 4; ++k) {
      // An inactive barrier may be written as an empty field.
      const bool empty = table.rows[r][static_cast<size_t>(barrier_columns[k])].empty();
      trace.barriers[r][k] =
          empty ? std::numeric_limits<double>::quiet_NaN() : table.number(r, barrier_columns[k]);
    }
  }
  return trace;
}

std::array<double, 2> Pair(const nlohmann::json& value, const std::string& path,
                           const std::string& key) {
  if (!value.is_array() || value.size() < 2) throw InputError(path, 0, key, "expected [x, y]");
  return {value[0].get<double>(), value[1].get<double>()};
}

std::array<double, 3> Triple(const nlohmann::json& value, const std::string& path,
                             const std::string& key) {
  if (!value.is_array() || value.size() < 3) throw InputError(path, 0, key, "expected [x, y, z]");
  return {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
}

std::vector<StoneWindow> ReadStones(const std::string& path) {
  const nlohmann::json root = ReadJson(path);
  if (!root.is_object() || !root.contains("stones") || !root["stones"].is_array()) {
    throw InputError(path, 0, "stones", "expected an object with an array 'stones'");
  }
  std::vector<StoneWindow> stones;
  for (const auto& item : root["stones"]) {
    try {
      StoneWindow stone;
      stone.index = item.at("index").get<int>();
      stone.foot = item.at("foot").get<std::string>();
      stone.target = Pair(item.at("target"), path, "target");
      stone.tolerance = item.at("tolerance").get<double>();
      stone.top_z = item.at("top_z").get<double>();
      stone.center = Triple(item.at("center"), path, "center");
      stone.half_size = Triple(item.at("half_size"), path, "half_size");
      stones.push_back(stone);
    } catch (const nlohmann::json::exception& error) {
      throw InputError(path, 0, "stones[" + std::to_string(stones.size()) + "]", error.what());
    }
  }
  return stones;
}

std::vector<Touchdown> ReadTouchdowns(const std::string& path) {
  const CsvTable table = ReadCsv(path);
  const int step = table.column("step");
  const int foot = table.column("foot");
  const int t = table.column("t");
  std::vector<Touchdown> touchdowns;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    Touchdown touchdown;
    touchdown.step = static_cast<int>(table.number(r, step));
    touchdown.foot = std::string(table.rows[r][static_cast<size_t>(foot)]);
    touchdown.t = table.number(r, t);
    touchdowns.push_back(touchdown);
  }
  return touchdowns;
}

// Title and format from run.json, when the run has one.
void ReadRunJson(const std::string& run_dir, RunFiles& run) {
  const fs::path run_json = fs::path(run_dir) / "run.json";
  std::string name = fs::path(run_dir).lexically_normal().filename().string();
  if (name.empty()) name = fs::path(run_dir).lexically_normal().parent_path().filename().string();
  run.title = name;
  if (!fs::exists(run_json)) return;
  const std::string path = run_json.string();
  const nlohmann::json root = ReadJson(path);
  if (!root.is_object()) throw InputError(path, 0, "", "expected a JSON object");
  try {
    if (root.contains("scenario")) run.title = root["scenario"].get<std::string>();
    if (root.contains("seed")) run.title = RunTitle(run.title, root["seed"].get<long long>());
  } catch (const nlohmann::json::exception& error) {
    throw InputError(path, 0, "scenario/seed", error.what());
  }
  if (!root.contains("render")) return;
  try {
    const nlohmann::json& render = root.at("render");
    run.format.width = render.value("width", run.format.width);
    run.format.height = render.value("height", run.format.height);
    run.format.fps = render.value("fps", run.format.fps);
  } catch (const nlohmann::json::exception& error) {
    throw InputError(path, 0, "render", error.what());
  }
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
  const fs::path dir(run_dir);
  if (!fs::is_directory(dir)) throw InputError(run_dir, 0, "", "not a run directory");
  RunFiles run;
  run.dir = run_dir;
  run.model = LoadModel((dir / "scene.xml").string());
  run.trace.nq = run.model->nq;
  run.stones = ReadStones((dir / "stones.json").string());
  return run;
}

RunFiles LoadRun(const std::string& run_dir) {
  const fs::path dir(run_dir);
  RunFiles run = LoadRunSetup(run_dir);
  run.trace = ReadTrace((dir / "trace.csv").string(), run.model->nq);
  run.touchdowns = ReadTouchdowns((dir / "steps.csv").string());
  ReadRunJson(run_dir, run);
  return run;
}

}  // namespace stonewalk
