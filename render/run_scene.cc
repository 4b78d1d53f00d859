#include "render/run_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stonewalk {
namespace {

const Rgba kNextWindow = {0.15f, 0.95f, 0.25f, 0.6f};
const Rgba kLaterWindow = {0.2f, 0.6f, 1.0f, 0.45f};
const Rgba kSwingPath = {1.0f, 0.45f, 0.05f, 0.9f};
constexpr double kSwingPathRadius = 0.006;
// Spacing of the swing path's samples, s.
constexpr double kPathSampleInterval = 0.01;

}  // namespace

RunScene::RunScene(const RunFiles& run)
    : run_(run),
      data_(MakeData(run.model.get())),
      next_sample_time_(-std::numeric_limits<double>::infinity()) {
  const mjModel* m = run_.model.get();
  pelvis_body_ = mj_name2id(m, mjOBJ_BODY, "pelvis");
  if (pelvis_body_ < 0) pelvis_body_ = m->nbody > 1 ? 1 : 0;
  robot_root_ = m->body_rootid[pelvis_body_];
  left_sole_ = mj_name2id(m, mjOBJ_SITE, "left_sole");
  right_sole_ = mj_name2id(m, mjOBJ_SITE, "right_sole");
}

void RunScene::Extend(bool complete) {
  const size_t rows = run_.trace.rows();
  for (; rows_seen_ < rows; ++rows_seen_) {
    AddToPhases(rows_seen_);
    const double previous = barrier_min_so_far_.empty() ? std::numeric_limits<double>::infinity()
                                                        : barrier_min_so_far_.back();
    double lowest = previous;
    for (double h : run_.trace.barriers[rows_seen_]) {
      if (std::isfinite(h)) lowest = std::min(lowest, h);
    }
    barrier_min_so_far_.push_back(lowest);
  }
  // Whether a row ends its swing phase shows in the next row (or the end of the trace).
  const size_t decided = complete ? rows : (rows > 0 ? rows - 1 : 0);
  for (; rows_sampled_ < decided; ++rows_sampled_) SamplePath(rows_sampled_);
}

void RunScene::Pose(size_t row) {
  SetQpos(row);
  mj_forward(run_.model.get(), data_.get());
}

Vec3 RunScene::PelvisAt(size_t row) {
  SetQpos(row);
  mj_kinematics(run_.model.get(), data_.get());
  const mjtNum* p = data_->xpos + 3 * pelvis_body_;
  return {p[0], p[1], p[2]};
}

bool RunScene::IsRobotGeom(int geom_id) const {
  return geom_id >= 0 && run_.model->body_rootid[run_.model->geom_bodyid[geom_id]] == robot_root_;
}

int RunScene::TouchdownsBy(double time) const {
  return static_cast<int>(std::count_if(run_.touchdowns.begin(), run_.touchdowns.end(),
                                        [&](const Touchdown& td) { return td.t <= time + 1e-9; }));
}

void RunScene::AddUpcomingWindows(mjvScene& scene, int touchdowns) const {
  for (const StoneWindow& stone : run_.stones) {
    if (stone.index < touchdowns) continue;
    AddFootholdWindow(scene, stone.target, stone.tolerance, stone.top_z,
                      stone.index == touchdowns ? kNextWindow : kLaterWindow);
  }
}

void RunScene::AddAllWindows(mjvScene& scene) const {
  for (const StoneWindow& stone : run_.stones) {
    AddFootholdWindow(scene, stone.target, stone.tolerance, stone.top_z, kLaterWindow);
  }
}

void RunScene::AddSwingPath(mjvScene& scene, size_t row) const {
  const SwingPhase* phase = nullptr;
  for (const SwingPhase& candidate : phases_) {
    if (candidate.begin <= row) phase = &candidate;
  }
  if (phase == nullptr || phase->sole_site < 0) return;
  std::vector<std::array<double, 3>> points;
  const size_t last = std::min(row, phase->end);
  for (const auto& [sample_row, position] : path_samples_) {
    if (sample_row < phase->begin || sample_row > last) continue;
    points.push_back(position[phase->sole_site == left_sole_ ? 0 : 1]);
  }
  AddPolyline(scene, points, kSwingPathRadius, kSwingPath);
}

HudText RunScene::Hud(double time, size_t row) const {
  HudText hud;
  hud.title = run_.title;
  hud.step = TouchdownsBy(time);
  hud.steps = static_cast<int>(run_.stones.size());
  hud.time = time;
  hud.barriers_ok = true;
  for (double h : run_.trace.barriers[row]) {
    if (std::isfinite(h) && h < 0.0) hud.barriers_ok = false;
  }
  hud.barrier_min = barrier_min_so_far_[row];
  hud.barrier_min_known = std::isfinite(hud.barrier_min);
  return hud;
}

void RunScene::SetQpos(size_t row) {
  const mjModel* m = run_.model.get();
  std::copy_n(run_.trace.qpos_row(row), m->nq, data_->qpos);
  mju_zero(data_->qvel, m->nv);
}

void RunScene::AddToPhases(size_t row) {
  const TraceSamples& trace = run_.trace;
  if (trace.domain[row] != "ss") return;
  const bool continues = !phases_.empty() && phases_.back().end + 1 == row &&
                         trace.stance[phases_.back().end] == trace.stance[row];
  if (continues) {
    phases_.back().end = row;
    return;
  }
  SwingPhase phase;
  phase.begin = phase.end = row;
  phase.sole_site = trace.stance[row] == "left" ? right_sole_ : left_sole_;
  phases_.push_back(phase);
}

// A sample every kPathSampleInterval, and at the first and last row of every phase.
void RunScene::SamplePath(size_t row) {
  if (left_sole_ < 0 || right_sole_ < 0) return;
  const bool phase_edge = std::any_of(phases_.begin(), phases_.end(), [&](const SwingPhase& p) {
    return p.begin == row || p.end == row;
  });
  if (run_.trace.t[row] < next_sample_time_ && !phase_edge) return;
  next_sample_time_ = run_.trace.t[row] + kPathSampleInterval;
  PelvisAt(row);
  std::array<std::array<double, 3>, 2> soles{};
  for (int i = 0; i < 3; ++i) {
    soles[0][i] = data_->site_xpos[3 * left_sole_ + i];
    soles[1][i] = data_->site_xpos[3 * right_sole_ + i];
  }
  path_samples_.emplace_back(row, soles);
}

cv::Mat RenderRunFrame(RunScene& scene, FrameRenderer& renderer, const mjvCamera& camera,
                       double time) {
  const size_t row = scene.run().trace.RowAt(time);
  scene.Pose(row);
  renderer.UpdateScene(scene.data(), camera);
  scene.AddUpcomingWindows(renderer.scene(), scene.TouchdownsBy(time));
  scene.AddSwingPath(renderer.scene(), row);
  cv::Mat frame = renderer.Render();
  DrawHud(frame, scene.Hud(time, row));
  return frame;
}

}  // namespace stonewalk
