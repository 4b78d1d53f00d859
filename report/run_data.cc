#include "report/run_data.h"

#include <cmath>
#include <filesystem>
#include <limits>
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
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void RequireFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path.string(), 0, "", "missing file");
}

std::string Word(const CsvTable& table, size_t row, int col,
                 const std::set<std::string>& allowed) {
  std::string text(table.rows[row][static_cast<size_t>(col)]);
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
  if (run.contains("failure") && !run["failure"].is_null()) {
    info.failure_reason =
        Text(Member(run["failure"], "reason", file, "failure"), file, "failure.reason");
  }
  return info;
}

struct Stone {
  bool left_foot = true;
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
    const int index =
        static_cast<int>(WholeNumber(Member(entry, "index", file, where), file, where + ".index"));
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
    Number(target[0], file, where + ".target[0]");
    Number(target[1], file, where + ".target[1]");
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
    if ((step.foot == "left") != stone->second.left_foot) {
      throw InputError(
          table.path, CsvTable::line_of(r), "foot",
          "stones.json assigns stone " + std::to_string(step.step) + " to the other foot");
    }
    Placement placement;
    placement.step = step.step;
    placement.left_foot = step.foot == "left";
    placement.target_length = step.target_length;
    placement.target_width = step.target_width;
    placement.length = step.length;
    placement.width = step.width;
    placement.tolerance = stone->second.tolerance;
    figures.placements.push_back(placement);
    figures.touchdown_times.push_back(step.time);
    figures.length_error.push_back(step.length_error);
    figures.width_error.push_back(step.width_error);
    run.steps.push_back(step);
  }
}

// Controller quantities a controller may not compute (a joint-hold controller has no
// barriers): an empty field reads as NaN, anything else must be a number.
bool MayBeEmpty(const std::string& column) {
  static const std::set<std::string> names = {"h1", "h2",    "h3",          "h4",
                                              "B1", "B2",    "B3",          "B4",
                                              "V",  "delta", "delta_gamma", "qp_us"};
  return names.count(column) > 0;
}

double Value(const CsvTable& table, size_t row, int col) {
  const std::string_view text = table.rows[row][static_cast<size_t>(col)];
  if (text.empty() && MayBeEmpty(table.header[static_cast<size_t>(col)])) return kNaN;
  return table.number(row, col);
}

std::vector<double> Values(const CsvTable& table, const std::string& name) {
  const int col = table.column(name);
  std::vector<double> out(table.rows.size());
  for (size_t r = 0; r < table.rows.size(); ++r) out[r] = Value(table, r, col);
  return out;
}

void ReadTrace(const fs::path& path, RunData& run) {
  const CsvTable table = ReadCsv(path.string());
  const std::set<std::string> word_columns = {"domain", "stance", "qp_status"};
  std::vector<std::string> required = {
      "t",     "domain", "stance", "tau",    "h1",     "h2",    "h3",          "h4",
      "B1",    "B2",     "B3",     "B4",     "V",      "delta", "delta_gamma", "qp_status",
      "qp_us", "qpos12", "qpos13", "qpos14", "qpos20", "qvel0", "qvel12",      "qvel19"};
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
    for (int c : numeric_cols) Value(table, r, c);
    Word(table, r, domain_col, {"ds", "ss"});
    Word(table, r, stance_col, {"left", "right"});
    run.qp_status.push_back(Word(table, r, status_col,
                                 {"ok", "infeasible", "max_iter", "invalid", "fallback", "none"}));
  }

  FigureData& figures = run.figures;
  figures.time = Values(table, "t");
  for (int i = 0; i < 4; ++i) figures.barrier[i] = Values(table, "h" + std::to_string(i + 1));
  figures.left_hip_pitch = Values(table, "qpos12");
  figures.left_knee_pitch = Values(table, "qpos13");
  figures.left_ankle_pitch = Values(table, "qpos14");
  figures.left_knee_rate = Values(table, "qvel12");
  figures.right_knee_pitch = Values(table, "qpos20");
  figures.right_knee_rate = Values(table, "qvel19");
  figures.hip_velocity = Values(table, "qvel0");
  figures.clf_value = Values(table, "V");
  figures.clf_relaxation = Values(table, "delta");

  figures.torque_norm.assign(table.rows.size(), 0.0);
  for (int i = 0; i < kActuatorCount; ++i) {
    const std::vector<double> torque = Values(table, "ctrl" + std::to_string(i));
    for (size_t r = 0; r < torque.size(); ++r) figures.torque_norm[r] += torque[r] * torque[r];
  }
  for (double& norm : figures.torque_norm) norm = std::sqrt(norm);

  const std::vector<double> qp_us = Values(table, "qp_us");
  for (size_t r = 0; r < qp_us.size(); ++r) {
    if (run.qp_status[r] == "none" || !std::isfinite(qp_us[r])) continue;  // no measured solve
    figures.qp_solve_us.push_back(qp_us[r]);
    figures.qp_solve_time.push_back(figures.time[r]);
  }
}

// timing.csv (t, qp_status, qp_us): the measured solve times a run keeps out of
// trace.csv so that trace.csv is reproducible byte for byte. They replace the trace's.
void ReadTiming(const fs::path& path, RunData& run) {
  const CsvTable table = ReadCsv(path.string());
  const int status_col = table.column("qp_status");
  const std::vector<double> t = Values(table, "t");
  const std::vector<double> qp_us = Values(table, "qp_us");
  FigureData& figures = run.figures;
  figures.qp_solve_us.clear();
  figures.qp_solve_time.clear();
  for (size_t r = 0; r < table.rows.size(); ++r) {
    if (table.rows[r][static_cast<size_t>(status_col)] == "none") continue;
    figures.qp_solve_us.push_back(qp_us[r]);
    figures.qp_solve_time.push_back(t[r]);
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
  if (fs::exists(dir / "timing.csv")) ReadTiming(dir / "timing.csv", run);
  return run;
}

}  // namespace stonewalk
