// Renders MuJoCo scenes off-screen into OpenCV images. A FrameRenderer owns an OSMesa
// context, MuJoCo's abstract scene (mjvScene), its GPU-side context (mjrContext) and
// the visual options, and keeps a private copy of the model: the offscreen buffer size
// and multisampling live in mjModel::vis and must be set before mjr_makeContext, and
// the caller's model is const, so the constructor copies it with mj_copyModel and sets
// vis.global.offwidth/offheight = the frame size and vis.quality.offsamples = 0 (no
// multisampling, so equal inputs give equal pixels). The caller's model is not changed
// and need not outlive the renderer. Data passed in must come from a model with the
// same layout (in practice: the same model). One renderer is used by one thread.
//
// A frame is made in two steps so overlays can be added in between:
//   renderer.UpdateScene(data, camera);   // mjv_updateScene + the key light
//   AddFootholdWindow(renderer.scene(), ...) // optional extra mjvGeoms (overlays.h)
//   cv::Mat bgr = renderer.Render();      // mjr_render + mjr_readPixels, top-down BGR
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "render/gl_context.h"

namespace stonewalk {

struct FrameSettings {
  // Shadows from the key light.
  bool shadows = true;
  // Mirror reflections off reflective materials (the pit floor); off for a clean look.
  bool reflections = false;
  // Draw the model's skybox texture when it has one; without one the background is
  // a vertical sky gradient filled in where nothing was drawn.
  bool skybox = true;
  // Vertical field of view of the free camera, degrees.
  double fovy_deg = 45.0;
  // Side of the square shadow map, pixels: 1024 renders 7-8 % more frames per second
  // than 2048 in llvmpipe (4096 costs ~30 % more) and looks the same at 1280 x 720
  // (docs/performance.md).
  int shadow_map_size = 1024;
  // Half-width of the square region, centred on the camera's target, that receives
  // the key light's shadows, metres (sets vis.map.shadowclip of the copy).
  double shadow_half_width = 4.0;
  // Replace the model's headlight by a soft fill light (ambient, diffuse, specular).
  bool soft_headlight = true;
  // Add a directional key light with shadows from above, slightly front-left, when
  // the model has no shadow-casting light of its own.
  bool key_light = true;
  // Direction the key light shines along (world frame, normalised internally).
  double key_light_direction[3] = {0.35, 0.45, -1.0};
  // Extra abstract geoms reserved for overlays beyond the model's own.
  int overlay_geom_capacity = 4000;
};

class FrameRenderer {
 public:
  // Throws std::runtime_error when the GL context or the offscreen buffer cannot be made.
  FrameRenderer(const mjModel* model, int width, int height, const FrameSettings& settings = {});
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  // Builds the abstract scene of `data` (positions must be current, e.g. after
  // mj_forward) seen from `camera`, and adds the key light.
  void UpdateScene(const mjData* data, const mjvCamera& camera);

  // The abstract scene of the last UpdateScene, for adding overlay geoms.
  mjvScene& scene() { return scene_; }

  // Draws the scene and returns a width x height CV_8UC3 BGR image, row 0 at the top.
  // Leaves the GL context current on the calling thread.
  cv::Mat Render();

  // Draws the scene as segmentation and returns a CV_32SC1 image holding, per pixel,
  // the model geom id seen there, or -1 for background and decorative geoms.
  cv::Mat RenderGeomIds();

  // The renderer's private model copy (same layout as the caller's model).
  const mjModel* model() const { return model_.get(); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct ModelDeleter {
    void operator()(mjModel* model) const { mj_deleteModel(model); }
  };
  struct DataDeleter {
    void operator()(mjData* data) const { mj_deleteData(data); }
  };

  void DrawAndRead();
  void AddKeyLight(const mjvCamera& camera);
  void DrawSkyBehindScene();

  int width_;
  int height_;
  FrameSettings settings_;
  GlContext gl_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> scratch_;
  bool has_skybox_ = false;
  mjvScene scene_;
  mjvOption option_;
  mjrContext context_;
  std::vector<unsigned char> rgb_;
};

}  // namespace stonewalk
