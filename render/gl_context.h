// An off-screen OpenGL context for headless rendering. It wraps an OSMesa (software,
// Mesa llvmpipe) context with a 24-bit depth, 8-bit stencil RGBA default framebuffer
// that it owns, so MuJoCo's renderer works with no display and no GPU. MuJoCo then
// draws into its own offscreen framebuffer object (mjFB_OFFSCREEN); this buffer only
// has to exist for the context to be current. Non-copyable; destroyed with its owner.
#pragma once

#include <memory>
#include <vector>

struct osmesa_context;  // OSMesa's opaque context (GL/osmesa.h: OSMesaContext)

namespace stonewalk {

class GlContext {
 public:
  // Creates the context and makes it current on the calling thread; throws
  // std::runtime_error when OSMesa cannot create or bind it.
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Binds this context to the calling thread (a context is used by one thread at a time).
  void MakeCurrent();

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct ContextDeleter {
    void operator()(osmesa_context* context) const;
  };
  std::unique_ptr<osmesa_context, ContextDeleter> context_;
  std::vector<unsigned char> buffer_;
  int width_;
  int height_;
};

}  // namespace stonewalk
