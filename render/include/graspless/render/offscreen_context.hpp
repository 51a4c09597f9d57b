#pragma once

#include <memory>
#include <string>

#include "graspless/render/gl_platform.hpp"
#include "graspless/render/image.hpp"

namespace graspless::render {

struct GlFunctions;  // the loaded GL entry points (private to the module)

// An off-screen OpenGL target: a platform context plus a multisampled framebuffer object that is
// resolved (blit) into a single-sample one and read back as an Image (row 0 at the top). With
// samples = 1 the frame is drawn single-sampled and read without the resolve pass, which on
// llvmpipe saves about 9 ms per 1280x720 frame. Not thread-safe; use one per thread.
class OffscreenContext {
 public:
  // Throws std::runtime_error when the context, the GL functions or the framebuffers are missing.
  explicit OffscreenContext(std::unique_ptr<GlPlatform> platform = make_osmesa_platform(),
                            int samples = 4);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  void make_current();
  const GlFunctions& gl() const { return *gl_; }

  // Makes the context current and binds a framebuffer of that size (reallocated only when the size
  // changes) for drawing. Throws std::invalid_argument for a size below 1 or above the GL limit.
  void begin_frame(int width, int height);
  // Resolves the samples and reads the frame into `image` (reusing its storage when the size fits).
  void finish_frame(Image& image);
  Image finish_frame();

  int samples() const { return samples_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void allocate_framebuffers(int width, int height);
  void release_framebuffers();

  std::unique_ptr<GlPlatform> platform_;
  std::unique_ptr<GlFunctions> gl_;
  int samples_ = 1;
  bool rows_top_first_ = false;  // read-back gives the top row first
  int max_size_ = 0;
  int width_ = 0;
  int height_ = 0;
  unsigned draw_framebuffer_ = 0;
  unsigned draw_color_ = 0;
  unsigned draw_depth_ = 0;
  unsigned resolve_framebuffer_ = 0;
  unsigned resolve_color_ = 0;
};

}  // namespace graspless::render
