#include "render/overlays.h"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace stonewalk {
namespace {

mjvGeom* NextGeom(mjvScene& scene) {
  if (scene.ngeom >= scene.maxgeom) return nullptr;
  return &scene.geoms[scene.ngeom++];
}

// Marks a geom as a decoration (no model object, not selectable, not segmented).
void MarkDecor(mjvGeom& geom) {
  geom.objtype = mjOBJ_UNKNOWN;
  geom.objid = -1;
  geom.category = mjCAT_DECOR;
  geom.segid = -1;
}

}  // namespace

bool AddFootholdWindow(mjvScene& scene, const std::array<double, 2>& target, double tolerance,
                       double top_z, const Rgba& rgba) {
  mjvGeom* geom = NextGeom(scene);
  if (geom == nullptr) return false;
  constexpr double kHalfThickness = 0.001;
  const mjtNum size[3] = {tolerance, tolerance, kHalfThickness};
  // Raised a little so it does not z-fight with the stone's top.
  const mjtNum pos[3] = {target[0], target[1], top_z + 2.0 * kHalfThickness};
  const mjtNum identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  mjv_initGeom(geom, mjGEOM_BOX, size, pos, identity, rgba.data());
  geom->emission = 0.4f;
  MarkDecor(*geom);
  return true;
}

int AddPolyline(mjvScene& scene, const std::vector<std::array<double, 3>>& points, double radius,
                const Rgba& rgba) {
  int added = 0;
  for (size_t i = 1; i < points.size(); ++i) {
    const auto& a = points[i - 1];
    const auto& b = points[i];
    if (a == b) continue;
    mjvGeom* geom = NextGeom(scene);
    if (geom == nullptr) break;
    mjv_initGeom(geom, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, rgba.data());
    mjv_makeConnector(geom, mjGEOM_CAPSULE, radius, a[0], a[1], a[2], b[0], b[1], b[2]);
    geom->emission = 0.3f;
    MarkDecor(*geom);
    ++added;
  }
  return added;
}

void DrawHud(cv::Mat& bgr, const HudText& hud) {
  const double scale = bgr.rows / 720.0;
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const double title_size = 0.9 * scale;
  const double text_size = 0.75 * scale;
  const int thickness = std::max(1, static_cast<int>(2.0 * scale + 0.5));
  const int margin = static_cast<int>(16 * scale + 0.5);
  const int line = static_cast<int>(36 * scale + 0.5);

  char step_time[96];
  std::snprintf(step_time, sizeof(step_time), "step %d/%d   t = %.2f s", hud.step, hud.steps,
                hud.time);
  char barrier[96];
  if (hud.barrier_min_known) {
    std::snprintf(barrier, sizeof(barrier), "%s   (min h = %.4f)",
                  hud.barriers_ok ? "h >= 0" : "h < 0", hud.barrier_min);
  } else {
    std::snprintf(barrier, sizeof(barrier), "%s", hud.barriers_ok ? "h >= 0" : "h < 0");
  }

  // A translucent dark box behind the text keeps it legible on any background.
  int text_width = 0;
  for (const std::string& text : {hud.title, std::string(step_time), std::string(barrier)}) {
    int baseline = 0;
    text_width =
        std::max(text_width, cv::getTextSize(text, font, title_size, thickness, &baseline).width);
  }
  const cv::Rect box =
      cv::Rect(margin / 2, margin / 2, text_width + margin, 3 * line + margin / 2) &
      cv::Rect(0, 0, bgr.cols, bgr.rows);
  cv::Mat band = bgr(box);
  cv::Mat dark(band.size(), band.type(), cv::Scalar(0, 0, 0));
  cv::addWeighted(band, 0.5, dark, 0.5, 0.0, band);

  const cv::Scalar white(255, 255, 255);
  const cv::Scalar green(60, 220, 60);
  const cv::Scalar red(40, 40, 235);
  cv::putText(bgr, hud.title, cv::Point(margin, margin + line - line / 4), font, title_size, white,
              thickness, cv::LINE_AA);
  cv::putText(bgr, step_time, cv::Point(margin, margin + 2 * line - line / 4), font, text_size,
              white, thickness, cv::LINE_AA);
  cv::putText(bgr, barrier, cv::Point(margin, margin + 3 * line - line / 4), font, text_size,
              hud.barriers_ok ? green : red, thickness, cv::LINE_AA);
}

}  // namespace stonewalk
