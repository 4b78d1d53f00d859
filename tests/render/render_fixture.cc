#include "tests/render/render_fixture.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "core/csv.h"
#include "core/json_file.h"
#include "model/model.h"
#include "model/scene.h"
#include "run_files/stones_json.h"
#include "sim/trace_writer.h"
#include "terrain/course.h"
#include "terrain/stones_mjcf.h"

namespace stonewalk::testing {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

int QposAddress(const mjModel* m, const std::string& joint) {
  const int id = mj_name2id(m, mjOBJ_JOINT, joint.c_str());
  if (id < 0) throw std::runtime_error("fixture: no joint " + joint);
  return m->jnt_qposadr[id];
}

}  // namespace

int WriteFixtureRun(const std::string& dir, const FixtureSpec& spec) {
  fs::create_directories(dir);
  terrain::CourseSpec course_spec;
  course_spec.seed = spec.seed;
  course_spec.steps = spec.steps;
  course_spec.length = {0.24, 0.47};
  course_spec.width = {0.20, 0.33};
  const terrain::Course course = terrain::GenerateCourse(course_spec);
  const terrain::MjcfFragments stones = terrain::StonesToMjcf(course);
  const std::string scene_path = (fs::path(dir) / "scene.xml").string();
  std::ofstream(scene_path, std::ios::binary)
      << ComposeSceneXml(DefaultModelPath(), stones.assets, stones.worldbody, false);
  WriteJson((fs::path(dir) / "stones.json").string(), run_files::StonesToJson(course));
  WriteJson((fs::path(dir) / "run.json").string(),
            {{"scenario", "fixture"},
             {"seed", spec.seed},
             {"render", {{"width", spec.width}, {"height", spec.height}, {"fps", spec.fps}}}});

  const ModelPtr model = LoadModel(scene_path);
  const mjModel* m = model.get();
  const int key = mj_name2id(m, mjOBJ_KEY, "stand");
  if (key < 0) throw std::runtime_error("fixture: no keyframe stand");
  const std::vector<double> stand(m->key_qpos + key * m->nq, m->key_qpos + (key + 1) * m->nq);

  CsvWriter trace((fs::path(dir) / "trace.csv").string(), TraceColumns(m->nq, m->nv, m->nu));
  const int rows = static_cast<int>(std::lround(spec.duration / spec.row_interval)) + 1;
  for (int r = 0; r < rows; ++r) {
    const double t = r * spec.row_interval;
    const int phase = static_cast<int>(std::floor(t / spec.phase));
    const double s = t / spec.phase - phase;  // phase variable in [0, 1)
    // Step k is made by the left foot for even k, so the right foot stands.
    const std::string swing = phase % 2 == 0 ? "left" : "right";
    const std::string stance = phase % 2 == 0 ? "right" : "left";
    std::vector<double> qpos = stand;
    qpos[0] += spec.speed * t;
    const double lift = std::sin(kPi * s);
    qpos[QposAddress(m, swing + "_hip_pitch")] -= 0.5 * lift;
    qpos[QposAddress(m, swing + "_knee_pitch")] += 1.0 * lift;
    qpos[QposAddress(m, swing + "_ankle_pitch")] -= 0.5 * lift;

    trace.field(t);
    trace.field("ss");
    trace.field(stance);
    trace.field(s);
    for (double q : qpos) trace.field(q);
    for (int i = 0; i < m->nv; ++i) trace.field(i == 0 ? spec.speed : 0.0);
    for (int i = 0; i < m->nu; ++i) trace.field(0.0);
    // h1..h4 shrink toward touchdown but stay positive; B1..B4, V, delta, delta_gamma.
    for (int k = 0; k < 4; ++k) trace.field(0.05 * (1.0 - s) + 0.001 * (k + 1));
    for (int k = 0; k < 7; ++k) trace.field(0.0);
    trace.field(0.0);  // qp_status
    trace.field(0.0);  // qp_us
    trace.end_row();
  }
  trace.close();

  // Touchdowns end the phases that finish inside the trace.
  CsvWriter steps((fs::path(dir) / "steps.csv").string(), StepColumns());
  int touchdowns = 0;
  for (int k = 0; (k + 1) * spec.phase <= spec.duration + 1e-9 && k < spec.steps; ++k) {
    const terrain::Stone& stone = course.stones[static_cast<size_t>(k)];
    steps.field(k);
    steps.field(k % 2 == 0 ? "left" : "right");
    steps.field((k + 1) * spec.phase);
    steps.field(stone.target_length);
    steps.field(stone.target_width);
    steps.field(stone.target_length);
    steps.field(stone.target_width);
    for (int i = 0; i < 2; ++i) steps.field(0.0);  // errors
    for (int i = 0; i < 2; ++i) steps.field(1.0);  // within_tolerance, on_stone
    steps.end_row();
    ++touchdowns;
  }
  steps.close();
  return touchdowns;
}

std::string GoldenSnapshotDir() {
  return (fs::path(STONEWALK_SOURCE_DIR) / "tests" / "golden" / "snapshots").string();
}

}  // namespace stonewalk::testing
