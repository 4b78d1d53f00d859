#include "report/run_data.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/csv.h"
#include "core/error.h"
#include "core/json_file.h"

namespace stonewalk {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kActuatorCount = 15;

void RequireFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path.string(), 0, "", "missing file");
}

const std::string& Word(const CsvTable& table, size_t row, int col,
                        const std::set<std::string>& allowed) {
  const std::string& text = table.rows[row][static_cast<size_t>(col)];
  if (allowed.count(text) == 0) {
    std::string list;
    for (const auto& word : allowed) list += (list.empty() ? "" : ", ") + word;
    throw InputError(table.path, CsvTable::line_of(row), table.header[static_cast<size_t>(col)],
                     "expected one of {" + list + "}, found '" + text + "'");
  }
  return text;
}

bool Flag(const CsvTable& table, size_t row, int col) {
  const double value = table.number(row, col);
  if (value != 0 && value != 1) {
    throw InputError(table.path, CsvTable::line_of(row), table.header[static_cast<size_t>(col)],
                     "expected 0 or 1");
  }
  return value == 1;
}

int Integer(const CsvTable& table, size_t row, int col) {
  const double value = table.number(row, col);
  if (!std::isfinite(value) || value != std::floor(value)) {
    throw InputError(table.path, CsvTable::line_of(row), table.header[static_cast<size_t>(col)],
                     "expected an integer");
  }
  return static_cast<int>(value);
}

// --- JSON access that names the file and the key path on failure.

const json& Member(const json& object, const std::string& key, const std::string& file,
                   const std::string& where) {
  const std::string name = where.empty() ? key : where + "." + key;
  if (!object.is_object() || !object.contains(key)) throw InputError(file, 0, name, "missing key");
  return object.at(key);
}

double Number(const json& value, const std::string& file, const std::string& name) {
  if (!value.is_number()) throw InputError(file, 0, name, "expected a number");
  return value.get<double>();
}

std::string Text(const json& value, const std::string& file, const std::string& name) {
  if (!value.is_string()) throw InputError(file, 0, name, "expected a string");
  return value.get<std::string>();
}

std::int64_t WholeNumber(const json& value, const std::string& file, const std::string& name) {
  if (!value.is_number_integer()) throw InputError(file, 0, name, "expected an integer");
  return value.get<std::int64_t>();
}

void ReadTimings(const json& timings, const std::string& file, const std::string& prefix,
                 std::vector<std::pair<std::string, double>>& out) {
  if (!timings.is_object()) throw InputError(file, 0, prefix, "expected an object");
  for (const auto& [key, value] : timings.items()) {
    const std::string name = prefix + "." + key;
    if (value.is_object()) {
      ReadTimings(value, file, name, out);
    } else {
      out.emplace_back(name.substr(std::string("timings.").size()), Number(value, file, name));
    }
  }
}

std::string DirectoryName(const std::string& dir) {
  fs::path path = fs::absolute(dir).lexically_normal();
  if (!path.has_filename()) path = path.parent_path();
  return path.filename().string();
}

RunInfo ReadRunInfo(const fs::path& path, const std::string& run_dir, FigureData& figures) {
  const std::string file = path.string();
  const json run = ReadJson(file);
  if (!run.is_object()) throw InputError(file, 1, "", "expected a JSON object");
  RunInfo info;
  info.status = Text(Member(run, "status", file, ""), file, "status");
  info.seed = WholeNumber(Member(run, "seed", file, ""), file, "seed");
  info.scenario =
      run.contains("scenario") ? Text(run["scenario"], file, "scenario") : DirectoryName(run_dir);
  if (run.contains("vd")) figures.desired_velocity = Number(run["vd"], file, "vd");
  if (run.contains("timings")) ReadTimings(run["timings"], file, "timings", info.wall_times_s);
  if (run.contains("counts") && run["counts"].is_object() && run["counts"].contains("falls")) {
    info.falls_reported =
        static_cast<int>(WholeNumber(run["counts"]["falls"], file, "counts.falls"));
  } else if (run.contains("falls")) {
    info.falls_reported = static_cast<int>(WholeNumber(run["falls"], file, "falls"));
  }
  return info;
}

struct Stone {
  bool left_foot = true;
  double target_x = 0;
  double target_y = 0;
  double tolerance = 0;
};

std::map<int, Stone> ReadStones(const fs::path& path) {
  const std::string file = path.string();
  const json root = ReadJson(file);
  const json& stones = Member(root, "stones", file, "");
  if (!stones.is_array()) throw InputError(file, 0, "stones", "expected an array");
  std::map<int, Stone> out;
  for (size_t i = 0; i < stones.size(); ++i) {
    const std::string where = "stones[" + std::to_string(i) + "]";
    const json& entry = stones[i];
    const int index = static_cast<int>(
        WholeNumber(Member(entry, "index", file, where), file, where + ".index"));
    Stone stone;
    const std::string foot = Text(Member(entry, "foot", file, where), file, where + ".foot");
    if (foot != "left" && foot != "right") {
      throw InputError(file, 0, where + ".foot", "expected \"left\" or \"right\"");
    }
    stone.left_foot = foot == "left";
    const json& target = Member(entry, "target", file, where);
    if (!target.is_array() || target.size() != 2) {
      throw InputError(file, 0, where + ".target", "expected [x, y]");
    }
    stone.target_x = Number(target[0], file, where + ".target[0]");
    stone.target_y = Number(target[1], file, where + ".target[1]");
    stone.tolerance = Number(Member(entry, "tolerance", file, where), file, where + ".tolerance");
    if (!(stone.tolerance > 0)) throw InputError(file, 0, where + ".tolerance", "must be > 0");
    if (!out.emplace(index, stone).second) {
      throw InputError(file, 0, where + ".index", "duplicate index " + std::to_string(index));
    }
  }
  return out;
}

void ReadSteps(const fs::path& path, const std::map<int, Stone>& stones, RunData& run) {
  const CsvTable table = ReadCsv(path.string());
  const int step_col = table.column("step");
  const int foot_col = table.column("foot");
  const int time_col = table.column("t");
  const int target_length_col = table.column("target_length");
  const int target_width_col = table.column("target_width");
  const int length_col = table.column("length");
  const int width_col = table.column("width");
  const int length_error_col = table.column("length_error");
  const int width_error_col = table.column("width_error");
  const int within_col = table.column("within_tolerance");
  const int on_stone_col = table.column("on_stone");
  FigureData& figures = run.figures;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    StepRecord step;
    step.step = Integer(table, r, step_col);
    step.foot = Word(table, r, foot_col, {"left", "right"});
    step.time = table.number(r, time_col);
    step.target_length = table.number(r, target_length_col);
    step.target_width = table.number(r, target_width_col);
    step.length = table.number(r, length_col);
    step.width = table.number(r, width_col);
    step.length_error = table.number(r, length_error_col);
    step.width_error = table.number(r, width_error_col);
    step.within_tolerance = Flag(table, r, within_col);
    step.on_stone = Flag(table, r, on_stone_col);
    const auto stone = stones.find(step.step);
    if (stone == stones.end()) {
      throw InputError(table.path, CsvTable::line_of(r), "step",
                       "no stone with index " + std::to_string(step.step) + " in stones.json");
    }
    // Targets are measured from the actual stance foot (BRIEF §5), so the errors are
    // the touchdown's offset from the stone's target; width grows outward.
    Placement placement;
    placement.step = step.step;
    placement.left_foot = step.foot == "left";
    placement.target_x = stone->second.target_x;
    placement.target_y = stone->second.target_y;
    placement.tolerance = stone->second.tolerance;
    placement.achieved_x = placement.target_x + step.length_error;
    placement.achieved_y =
        placement.target_y + (placement.left_foot ? step.width_error : -step.width_error);
    figures.placements.push_back(placement);
    figures.touchdown_times.push_back(step.time);
    figures.length_error.push_back(step.length_error);
    figures.width_error.push_back(step.width_error);
    run.steps.push_back(step);
  }
}

void ReadTrace(const fs::path& path, RunData& run) {
  const CsvTable table = ReadCsv(path.string());
  const std::set<std::string> word_columns = {"domain", "stance", "qp_status"};
  std::vector<std::string> required = {"t",  "domain", "stance", "tau",         "h1",
                                       "h2", "h3",     "h4",     "B1",          "B2",
                                       "B3", "B4",     "V",      "delta",       "delta_gamma",
                                       "qp_status",    "qp_us",  "qpos12",      "qpos13",
                                       "qpos14",       "qpos20", "qvel0",       "qvel12",
                                       "qvel19"};
  for (int i = 0; i < kActuatorCount; ++i) required.push_back("ctrl" + std::to_string(i));
  for (const auto& name : required) table.column(name);

  // Every numeric column must parse, even the ones no figure shows.
  std::vector<int> numeric_cols;
  for (size_t c = 0; c < table.header.size(); ++c) {
    if (word_columns.count(table.header[c]) == 0) numeric_cols.push_back(static_cast<int>(c));
  }
  const int domain_col = table.column("domain");
  const int stance_col = table.column("stance");
  const int status_col = table.column("qp_status");
  for (size_t r = 0; r < table.rows.size(); ++r) {
    for (int c : numeric_cols) table.number(r, c);
    Word(table, r, domain_col, {"ds", "ss"});
    Word(table, r, stance_col, {"left", "right"});
    run.qp_status.push_back(
        Word(table, r, status_col, {"ok", "infeasible", "max_iter", "fallback", "none"}));
  }

  FigureData& figures = run.figures;
  figures.time = table.numbers("t");
  for (int i = 0; i < 4; ++i) figures.barrier[i] = table.numbers("h" + std::to_string(i + 1));
  figures.left_hip_pitch = table.numbers("qpos12");
  figures.left_knee_pitch = table.numbers("qpos13");
  figures.left_ankle_pitch = table.numbers("qpos14");
  figures.left_knee_rate = table.numbers("qvel12");
  figures.right_knee_pitch = table.numbers("qpos20");
  figures.right_knee_rate = table.numbers("qvel19");
  figures.hip_velocity = table.numbers("qvel0");
  figures.clf_value = table.numbers("V");
  figures.clf_relaxation = table.numbers("delta");

  figures.torque_norm.assign(table.rows.size(), 0.0);
  for (int i = 0; i < kActuatorCount; ++i) {
    const std::vector<double> torque = table.numbers("ctrl" + std::to_string(i));
    for (size_t r = 0; r < torque.size(); ++r) figures.torque_norm[r] += torque[r] * torque[r];
  }
  for (double& norm : figures.torque_norm) norm = std::sqrt(norm);

  const std::vector<double> qp_us = table.numbers("qp_us");
  for (size_t r = 0; r < qp_us.size(); ++r) {
    if (run.qp_status[r] == "none") continue;  // no QP was solved at this tick
    figures.qp_solve_us.push_back(qp_us[r]);
    figures.qp_solve_time.push_back(figures.time[r]);
  }
}

}  // namespace

RunData ReadRunData(const std::string& run_dir) {
  const fs::path dir(run_dir);
  const fs::path trace = dir / "trace.csv";
  const fs::path steps = dir / "steps.csv";
  const fs::path stones = dir / "stones.json";
  const fs::path run_json = dir / "run.json";
  for (const auto& path : {run_json, stones, steps, trace}) RequireFile(path);

  RunData run;
  run.run_dir = run_dir;
  run.info = ReadRunInfo(run_json, run_dir, run.figures);
  const std::map<int, Stone> stone_map = ReadStones(stones);
  run.info.planned_steps = static_cast<int>(stone_map.size());
  ReadSteps(steps, stone_map, run);
  ReadTrace(trace, run);
  return run;
}

}  // namespace stonewalk
