#include "render/gl_context.h"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>

namespace stonewalk {
namespace {

size_t BufferBytes(int width, int height) {
  if (width <= 0 || height <= 0) {
    throw std::runtime_error("GlContext: bad size " + std::to_string(width) + "x" +
                             std::to_string(height));
  }
  return static_cast<size_t>(width) * static_cast<size_t>(height) * 4;
}

}  // namespace

void GlContext::ContextDeleter::operator()(osmesa_context* context) const {
  OSMesaDestroyContext(context);
}

GlContext::GlContext(int width, int height)
    : buffer_(BufferBytes(width, height)), width_(width), height_(height) {
  // RGBA colour, 24-bit depth, 8-bit stencil, no accumulation buffer, no sharing.
  context_.reset(OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr));
  if (!context_) throw std::runtime_error("OSMesaCreateContextExt failed");
  MakeCurrent();
}

GlContext::~GlContext() = default;

void GlContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(context_.get(), buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
}

}  // namespace stonewalk
