#include "render/frame_renderer.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stonewalk {
namespace {

// Sky gradient, BGR: pale at the horizon (bottom), deeper blue at the top.
const cv::Vec3f kSkyTop(200.0f, 150.0f, 90.0f);
const cv::Vec3f kSkyHorizon(245.0f, 228.0f, 205.0f);

}  // namespace

FrameRenderer::FrameRenderer(const mjModel* model, int width, int height,
                             const FrameSettings& settings)
    : width_(width), height_(height), settings_(settings), gl_(width, height) {
  if (model == nullptr) throw std::runtime_error("FrameRenderer: null model");
  model_.reset(mj_copyModel(nullptr, model));
  scratch_.reset(mj_makeData(model_.get()));
  if (!model_ || !scratch_) throw std::runtime_error("FrameRenderer: cannot copy the model");

  mjModel* m = model_.get();
  m->vis.global.offwidth = width;
  m->vis.global.offheight = height;
  m->vis.global.fovy = static_cast<float>(settings.fovy_deg);
  m->vis.quality.offsamples = 0;
  m->vis.quality.shadowsize = settings.shadow_map_size;
  m->vis.map.shadowclip =
      static_cast<float>(settings.shadow_half_width / std::max(m->stat.extent, 1e-6));
  if (settings.soft_headlight) {
    const float ambient[3] = {0.25f, 0.25f, 0.25f};
    const float diffuse[3] = {0.45f, 0.45f, 0.45f};
    const float specular[3] = {0.15f, 0.15f, 0.15f};
    for (int i = 0; i < 3; ++i) {
      m->vis.headlight.ambient[i] = ambient[i];
      m->vis.headlight.diffuse[i] = diffuse[i];
      m->vis.headlight.specular[i] = specular[i];
    }
    m->vis.headlight.active = 1;
  }
  for (int i = 0; i < m->ntex; ++i) {
    if (m->tex_type[i] == mjTEXTURE_SKYBOX) has_skybox_ = true;
  }
  has_skybox_ = has_skybox_ && settings.skybox;
  for (int i = 0; i < m->nlight; ++i) {
    if (m->light_castshadow[i]) settings_.key_light = false;
  }

  mjv_defaultOption(&option_);
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  mjv_makeScene(m, &scene_, m->ngeom + settings.overlay_geom_capacity);
  mjr_makeContext(m, &context_, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN || context_.offWidth != width ||
      context_.offHeight != height) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw std::runtime_error("FrameRenderer: no offscreen buffer of " + std::to_string(width) +
                             "x" + std::to_string(height));
  }
  rgb_.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 3);
}

FrameRenderer::~FrameRenderer() {
  gl_.MakeCurrent();
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void FrameRenderer::UpdateScene(const mjData* data, const mjvCamera& camera) {
  // mjv_updateScene takes a mutable mjData (it uses the data's stack as scratch), so it
  // works on a private copy and the caller's data stays const.
  mj_copyData(scratch_.get(), model_.get(), data);
  mjvCamera camera_copy = camera;
  mjv_updateScene(model_.get(), scratch_.get(), &option_, nullptr, &camera_copy, mjCAT_ALL,
                  &scene_);
  scene_.flags[mjRND_SHADOW] = settings_.shadows;
  scene_.flags[mjRND_REFLECTION] = settings_.reflections;
  scene_.flags[mjRND_SKYBOX] = has_skybox_;
  if (settings_.key_light) AddKeyLight(camera);
}

void FrameRenderer::AddKeyLight(const mjvCamera& camera) {
  if (scene_.nlight >= mjMAXLIGHT) return;
  const double* d = settings_.key_light_direction;
  const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  mjvLight& light = scene_.lights[scene_.nlight++];
  light = mjvLight{};
  // A directional light's shadow map is centred on its position; put it above the
  // camera's target so the shadows near the robot are sharp.
  for (int i = 0; i < 3; ++i) {
    light.dir[i] = static_cast<float>(d[i] / norm);
    light.pos[i] = static_cast<float>(camera.lookat[i]) - 6.0f * light.dir[i];
    light.ambient[i] = 0.05f;
    light.diffuse[i] = 0.6f;
    light.specular[i] = 0.3f;
  }
  light.attenuation[0] = 1.0f;
  light.cutoff = 180.0f;
  light.directional = 1;
  light.castshadow = settings_.shadows;
}

void FrameRenderer::DrawAndRead() {
  gl_.MakeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(rgb_.data(), nullptr, viewport, &context_);
}

cv::Mat FrameRenderer::Render() {
  // Read BGR straight from the offscreen framebuffer (bound by mjr_setBuffer, single
  // sampled): no colour conversion on the way to OpenCV.
  gl_.MakeCurrent();
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  mjr_render(mjrRect{0, 0, width_, height_}, &scene_, &context_);
  if (!has_skybox_) DrawSkyBehindScene();
  cv::Mat bottom_up(height_, width_, CV_8UC3, rgb_.data());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_BGR, GL_UNSIGNED_BYTE, bottom_up.data);
  // OpenGL rows run bottom-up; images run top-down.
  cv::Mat bgr;
  cv::flip(bottom_up, bgr, 0);
  return bgr;
}

void FrameRenderer::DrawSkyBehindScene() {
  // A screen-filling quad on the far plane (window depth 1, where the depth buffer was
  // cleared): it covers exactly the pixels nothing was drawn on, as the GPU's depth test
  // decides, so no depth read-back. Colours interpolate from horizon (bottom) to top.
  glPushAttrib(GL_ALL_ATTRIB_BITS);
  glMatrixMode(GL_PROJECTION);
  glPushMatrix();
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glPushMatrix();
  glLoadIdentity();
  glViewport(0, 0, width_, height_);
  glDisable(GL_LIGHTING);
  glDisable(GL_TEXTURE_2D);
  glDisable(GL_BLEND);
  glDisable(GL_FOG);
  glDisable(GL_CULL_FACE);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_SCISSOR_TEST);
  for (int plane = 0; plane < 6; ++plane) glDisable(GL_CLIP_PLANE0 + plane);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glShadeModel(GL_SMOOTH);
  glBegin(GL_QUADS);
  glColor3ub(static_cast<GLubyte>(kSkyHorizon[2]), static_cast<GLubyte>(kSkyHorizon[1]),
             static_cast<GLubyte>(kSkyHorizon[0]));
  glVertex3f(-1.0f, -1.0f, 1.0f);
  glVertex3f(1.0f, -1.0f, 1.0f);
  glColor3ub(static_cast<GLubyte>(kSkyTop[2]), static_cast<GLubyte>(kSkyTop[1]),
             static_cast<GLubyte>(kSkyTop[0]));
  glVertex3f(1.0f, 1.0f, 1.0f);
  glVertex3f(-1.0f, 1.0f, 1.0f);
  glEnd();
  glMatrixMode(GL_PROJECTION);
  glPopMatrix();
  glMatrixMode(GL_MODELVIEW);
  glPopMatrix();
  glPopAttrib();
}

cv::Mat FrameRenderer::RenderGeomIds() {
  // With mjRND_IDCOLOR each abstract geom is drawn flat in colour segid + 1 (24 bits).
  scene_.flags[mjRND_SEGMENT] = 1;
  scene_.flags[mjRND_IDCOLOR] = 1;
  DrawAndRead();
  scene_.flags[mjRND_SEGMENT] = 0;
  scene_.flags[mjRND_IDCOLOR] = 0;

  cv::Mat ids(height_, width_, CV_32SC1);
  for (int row = 0; row < height_; ++row) {
    const unsigned char* src =
        rgb_.data() + static_cast<size_t>(height_ - 1 - row) * static_cast<size_t>(width_) * 3;
    int* dst = ids.ptr<int>(row);
    for (int col = 0; col < width_; ++col, src += 3) {
      const int segment = (src[0] | (src[1] << 8) | (src[2] << 16)) - 1;
      int geom_id = -1;
      if (segment >= 0 && segment < scene_.ngeom) {
        const mjvGeom& geom = scene_.geoms[segment];
        if (geom.objtype == mjOBJ_GEOM) geom_id = geom.objid;
      }
      dst[col] = geom_id;
    }
  }
  return ids;
}

}  // namespace stonewalk
