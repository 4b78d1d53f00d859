#include "tests/render/render_fixture.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "core/json_file.h"
#include "core/walking_terms.h"
#include "model/model.h"
#include "model/scene.h"
#include "run_files/run_json.h"
#include "run_files/run_paths.h"
#include "run_files/steps_csv.h"
#include "run_files/stones_json.h"
#include "run_files/trace_csv.h"
#include "terrain/course.h"
#include "terrain/stones_mjcf.h"

namespace stonewalk::testing {
namespace {

namespace fs = std::filesystem;

int QposAddress(const mjModel* m, const std::string& joint) {
  const int id = mj_name2id(m, mjOBJ_JOINT, joint.c_str());
  if (id < 0) throw std::runtime_error("fixture: no joint " + joint);
  return m->jnt_qposadr[id];
}

}  // namespace

int WriteFixtureRun(const std::string& dir, const FixtureSpec& spec) {
  using run_files::RunFilePath;
  fs::create_directories(dir);
  terrain::CourseSpec course_spec;
  course_spec.seed = spec.seed;
  course_spec.steps = spec.steps;
  course_spec.length = {0.24, 0.47};
  course_spec.width = {0.20, 0.33};
  const terrain::Course course = terrain::GenerateCourse(course_spec);
  const terrain::MjcfFragments stones = terrain::StonesToMjcf(course);
  const std::string scene_path = RunFilePath(dir, run_files::kSceneXml);
  std::ofstream(scene_path, std::ios::binary)
      << ComposeSceneXml(DefaultModelPath(), stones.assets, stones.worldbody, false);
  run_files::WriteStonesJson(RunFilePath(dir, run_files::kStonesJson), course);

  const ModelPtr model = LoadModel(scene_path);
  const mjModel* m = model.get();
  const int key = mj_name2id(m, mjOBJ_KEY, "stand");
  if (key < 0) throw std::runtime_error("fixture: no keyframe stand");
  const std::vector<double> stand(m->key_qpos + key * m->nq, m->key_qpos + (key + 1) * m->nq);

  run_files::TraceCsvWriter trace(RunFilePath(dir, run_files::kTraceCsv), {m->nq, m->nv, m->nu});
  const std::vector<double> qvel = [&] {
    std::vector<double> v(static_cast<size_t>(m->nv), 0.0);
    v[0] = spec.speed;
    return v;
  }();
  const std::vector<double> ctrl(static_cast<size_t>(m->nu), 0.0);
  const int rows = static_cast<int>(std::lround(spec.duration / spec.row_interval)) + 1;
  for (int r = 0; r < rows; ++r) {
    const double t = r * spec.row_interval;
    const int phase = static_cast<int>(std::floor(t / spec.phase));
    const double s = t / spec.phase - phase;  // phase variable in [0, 1)
    // Step k is made by the left foot for even k, so the right foot stands.
    const std::string swing = phase % 2 == 0 ? "left" : "right";
    std::vector<double> qpos = stand;
    qpos[0] += spec.speed * t;
    const double lift = std::sin(kPi * s);
    qpos[QposAddress(m, swing + "_hip_pitch")] -= 0.5 * lift;
    qpos[QposAddress(m, swing + "_knee_pitch")] += 1.0 * lift;
    qpos[QposAddress(m, swing + "_ankle_pitch")] -= 0.5 * lift;

    run_files::TraceRow row;
    row.t = t;
    row.domain = "ss";
    row.stance = phase % 2 == 0 ? "right" : "left";
    row.tau = s;
    row.qpos = qpos.data();
    row.qvel = qvel.data();
    row.ctrl = ctrl.data();
    // h1..h4 shrink toward touchdown but stay positive; B1..B4, V, delta, delta_gamma 0.
    for (int k = 0; k < 4; ++k) row.h[k] = 0.05 * (1.0 - s) + 0.001 * (k + 1);
    row.B = {0.0, 0.0, 0.0, 0.0};
    row.V = row.delta = row.delta_gamma = 0.0;
    trace.Write(row);
  }
  trace.Close();

  // Touchdowns end the phases that finish inside the trace.
  std::vector<run_files::StepRow> steps;
  for (int k = 0; (k + 1) * spec.phase <= spec.duration + 1e-9 && k < spec.steps; ++k) {
    const terrain::Stone& stone = course.stones[static_cast<size_t>(k)];
    run_files::StepRow step;
    step.step = k;
    step.foot = k % 2 == 0 ? Foot::kLeft : Foot::kRight;
    step.t = (k + 1) * spec.phase;
    step.target_length = step.length = stone.target_length;
    step.target_width = step.width = stone.target_width;
    step.within_tolerance = step.on_stone = true;
    steps.push_back(step);
  }
  run_files::WriteStepsCsv(RunFilePath(dir, run_files::kStepsCsv), steps);

  run_files::RunJsonFields fields;
  fields.status = "completed";
  fields.scenario = "fixture";
  fields.seed = spec.seed;
  fields.render = {spec.width, spec.height, spec.fps};
  fields.counts = {spec.steps, static_cast<int>(steps.size()), static_cast<int>(steps.size()),
                   static_cast<int>(steps.size()), rows};
  fields.simulated_time_s = spec.duration;
  nlohmann::json run = nlohmann::json::object();
  run_files::SetRunJsonFields(fields, run);
  WriteJson(RunFilePath(dir, run_files::kRunJson), run);
  return static_cast<int>(steps.size());
}

std::string GoldenSnapshotDir() {
  return (fs::path(STONEWALK_SOURCE_DIR) / "tests" / "golden" / "snapshots").string();
}

}  // namespace stonewalk::testing
