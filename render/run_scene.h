// A run posed at any row of its trace, with what the video's overlays need per row:
// swing phases, the swing foot's sampled path and the lowest barrier value so far.
// The trace may still be growing (a video made while the run is simulated): Extend
// takes in the rows appended since its last call, and every quantity of a row depends
// only on that row, the rows before it and the one after it, so a frame comes out the
// same whether the trace was complete from the start or arrived piece by piece.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "render/camera.h"
#include "render/frame_renderer.h"
#include "render/overlays.h"
#include "render/run_files.h"

namespace stonewalk {

class RunScene {
 public:
  // `run` must outlive the scene; its trace and touchdowns may grow between calls.
  explicit RunScene(const RunFiles& run);

  // Takes in the rows appended to run.trace since the last call. `complete`: no more
  // rows will come (the last row then closes its swing phase).
  void Extend(bool complete);

  const RunFiles& run() const { return run_; }
  const mjModel* model() const { return run_.model.get(); }
  const mjData* data() const { return data_.get(); }
  double start_time() const { return run_.start_time(); }

  // Sets the pose of a trace row and computes positions (mj_forward).
  void Pose(size_t row);
  // The pelvis position at a row (kinematics only).
  Vec3 PelvisAt(size_t row);
  bool IsRobotGeom(int geom_id) const;
  int TouchdownsBy(double time) const;

  // Windows of the stones not stepped on yet, the next one highlighted.
  void AddUpcomingWindows(mjvScene& scene, int touchdowns) const;
  void AddAllWindows(mjvScene& scene) const;
  // The path of the latest swing phase that began at or before `row`, up to `row`.
  void AddSwingPath(mjvScene& scene, size_t row) const;
  HudText Hud(double time, size_t row) const;

 private:
  // One swing phase: consecutive "ss" rows [begin, end] with the same stance foot.
  struct SwingPhase {
    size_t begin = 0;
    size_t end = 0;
    int sole_site = -1;
  };

  void SetQpos(size_t row);
  void AddToPhases(size_t row);
  void SamplePath(size_t row);

  const RunFiles& run_;
  DataPtr data_;
  int pelvis_body_ = 0;
  int robot_root_ = 0;
  int left_sole_ = -1;
  int right_sole_ = -1;
  size_t rows_seen_ = 0;     // rows taken into phases and barrier minima
  size_t rows_sampled_ = 0;  // rows whose path sample is decided
  double next_sample_time_;
  std::vector<SwingPhase> phases_;
  std::vector<std::pair<size_t, std::array<std::array<double, 3>, 2>>> path_samples_;
  std::vector<double> barrier_min_so_far_;
};

// A video-style frame: chase camera, windows, swing path, HUD.
cv::Mat RenderRunFrame(RunScene& scene, FrameRenderer& renderer, const mjvCamera& camera,
                       double time);

}  // namespace stonewalk
