// Overlays for run videos: extra abstract geoms appended to a mjvScene after
// mjv_updateScene (the model is not touched) and a 2-D text head-up display drawn on
// the finished image. Geoms: the ±tolerance foothold window of a stone, drawn as a
// thin translucent square on its top (paper eq. (37): the window the barriers h1..h4
// keep the swing foot in), and the swing foot's path as a chain of thin capsules.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace stonewalk {

using Rgba = std::array<float, 4>;

// Adds a flat square of half-width `tolerance` centred on `target` (x, y), lying just
// above z = top_z. Returns false (adding nothing) when the scene is full.
bool AddFootholdWindow(mjvScene& scene, const std::array<double, 2>& target, double tolerance,
                       double top_z, const Rgba& rgba);

// Adds capsules of `radius` joining consecutive points; returns how many were added
// (fewer than points.size() - 1 when the scene fills up).
int AddPolyline(mjvScene& scene, const std::vector<std::array<double, 3>>& points, double radius,
                const Rgba& rgba);

// Removes from the scene every geom for which keep(geom) is false.
template <class Keep>
void FilterSceneGeoms(mjvScene& scene, Keep keep) {
  int kept = 0;
  for (int i = 0; i < scene.ngeom; ++i) {
    if (keep(scene.geoms[i])) scene.geoms[kept++] = scene.geoms[i];
  }
  scene.ngeom = kept;
}

struct HudText {
  // Top-left title, e.g. "case3  seed 7".
  std::string title;
  // Touchdowns so far and steps in the course.
  int step = 0;
  int steps = 0;
  // Time, s.
  double time = 0.0;
  // Whether every active barrier h1..h4 is >= 0 now, and the smallest value so far.
  bool barriers_ok = true;
  double barrier_min = 0.0;
  bool barrier_min_known = false;
};

// Draws the HUD onto a BGR image in place; sizes scale with the image height.
// The barrier line is green ("h >= 0") when barriers_ok, red ("h < 0") otherwise.
void DrawHud(cv::Mat& bgr, const HudText& hud);

}  // namespace stonewalk
