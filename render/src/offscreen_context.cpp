#include "graspless/render/offscreen_context.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "gl_functions.hpp"

namespace graspless::render {
namespace {

// GL_PACK_INVERT_MESA of GL_MESA_pack_invert, not in every GL header.
constexpr GLenum kPackInvertMesa = 0x8758;

const char* framebuffer_status_name(GLenum status) {
  switch (status) {
    case GL_FRAMEBUFFER_UNDEFINED:
      return "undefined";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT:
      return "incomplete attachment";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
      return "missing attachment";
    case GL_FRAMEBUFFER_UNSUPPORTED:
      return "unsupported format combination";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE:
      return "inconsistent multisampling";
    default:
      return "incomplete";
  }
}

void check_framebuffer(const GlFunctions& gl, const char* which) {
  const GLenum status = gl.check_framebuffer_status(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error(std::string("the ") + which +
                             " framebuffer is not complete: " + framebuffer_status_name(status));
  }
}

}  // namespace

OffscreenContext::OffscreenContext(std::unique_ptr<GlPlatform> platform, int samples)
    : platform_(std::move(platform)) {
  if (!platform_) {
    throw std::invalid_argument("OffscreenContext needs a GL platform");
  }
  platform_->make_current();
  gl_ = std::make_unique<GlFunctions>(GlFunctions::load(*platform_));
  GLint max_samples = 1;
  gl_->get_integerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::clamp(samples, 1, std::max(1, static_cast<int>(max_samples)));
  GLint max_size = 0;
  gl_->get_integerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  max_size_ = static_cast<int>(max_size);
  throw_on_gl_error(*gl_, "context set-up");
  // Mesa can read the rows top first (GL_MESA_pack_invert), which saves flipping every frame on
  // the CPU; where it cannot, the setting is an error, cleared here, and the frame is flipped.
  gl_->pixel_storei(kPackInvertMesa, GL_TRUE);
  rows_top_first_ = gl_->get_error() == GL_NO_ERROR;
}

OffscreenContext::~OffscreenContext() {
  // Deleting GL objects needs the context current; failure here cannot be reported, and the
  // context's destruction frees them anyway.
  try {
    platform_->make_current();
    release_framebuffers();
  } catch (...) {  // NOLINT(bugprone-empty-catch)
  }
}

void OffscreenContext::make_current() { platform_->make_current(); }

void OffscreenContext::begin_frame(int width, int height) {
  if (width < 1 || height < 1 || width > max_size_ || height > max_size_) {
    throw std::invalid_argument("frame size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is outside 1.." +
                                std::to_string(max_size_));
  }
  make_current();
  if (width != width_ || height != height_) {
    allocate_framebuffers(width, height);
  }
  gl_->bind_framebuffer(GL_FRAMEBUFFER, draw_framebuffer_);
  gl_->viewport(0, 0, width, height);
}

void OffscreenContext::allocate_framebuffers(int width, int height) {
  release_framebuffers();
  const GlFunctions& gl = *gl_;
  // Zero, not one, asks for an ordinary single-sample buffer, which can be read directly.
  const int storage_samples = samples_ > 1 ? samples_ : 0;
  gl.gen_renderbuffers(1, &draw_color_);
  gl.bind_renderbuffer(GL_RENDERBUFFER, draw_color_);
  gl.renderbuffer_storage_multisample(GL_RENDERBUFFER, storage_samples, GL_RGBA8, width, height);
  gl.gen_renderbuffers(1, &draw_depth_);
  gl.bind_renderbuffer(GL_RENDERBUFFER, draw_depth_);
  gl.renderbuffer_storage_multisample(GL_RENDERBUFFER, storage_samples, GL_DEPTH_COMPONENT24, width,
                                      height);
  gl.gen_framebuffers(1, &draw_framebuffer_);
  gl.bind_framebuffer(GL_FRAMEBUFFER, draw_framebuffer_);
  gl.framebuffer_renderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, draw_color_);
  gl.framebuffer_renderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, draw_depth_);
  check_framebuffer(gl, "drawing");

  if (samples_ > 1) {
    gl.gen_renderbuffers(1, &resolve_color_);
    gl.bind_renderbuffer(GL_RENDERBUFFER, resolve_color_);
    gl.renderbuffer_storage_multisample(GL_RENDERBUFFER, 0, GL_RGBA8, width, height);
    gl.gen_framebuffers(1, &resolve_framebuffer_);
    gl.bind_framebuffer(GL_FRAMEBUFFER, resolve_framebuffer_);
    gl.framebuffer_renderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                resolve_color_);
    check_framebuffer(gl, "resolve");
  }
  throw_on_gl_error(gl, "framebuffer allocation");
  width_ = width;
  height_ = height;
}

void OffscreenContext::release_framebuffers() {
  const GlFunctions& gl = *gl_;
  gl.bind_framebuffer(GL_FRAMEBUFFER, 0);
  for (unsigned* framebuffer : {&draw_framebuffer_, &resolve_framebuffer_}) {
    if (*framebuffer != 0) {
      gl.delete_framebuffers(1, framebuffer);
      *framebuffer = 0;
    }
  }
  for (unsigned* renderbuffer : {&draw_color_, &draw_depth_, &resolve_color_}) {
    if (*renderbuffer != 0) {
      gl.delete_renderbuffers(1, renderbuffer);
      *renderbuffer = 0;
    }
  }
  width_ = 0;
  height_ = 0;
}

void OffscreenContext::finish_frame(Image& image) {
  const GlFunctions& gl = *gl_;
  gl.bind_framebuffer(GL_READ_FRAMEBUFFER, draw_framebuffer_);
  if (samples_ > 1) {
    // The resolve is a full-screen pass (about 9 ms at 1280x720 on llvmpipe); without
    // multisampling the frame is read directly.
    gl.bind_framebuffer(GL_DRAW_FRAMEBUFFER, resolve_framebuffer_);
    gl.blit_framebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                        GL_NEAREST);
    gl.bind_framebuffer(GL_READ_FRAMEBUFFER, resolve_framebuffer_);
  }
  gl.read_buffer(GL_COLOR_ATTACHMENT0);
  if (image.width() != width_ || image.height() != height_) {
    image = Image(width_, height_);
  }
  gl.pixel_storei(GL_PACK_ALIGNMENT, 1);
  gl.read_pixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.bytes().data());
  throw_on_gl_error(gl, "frame read-back");
  if (!rows_top_first_) image.flip_vertically();  // GL's row 0 is the bottom
}

Image OffscreenContext::finish_frame() {
  Image image;
  finish_frame(image);
  return image;
}

}  // namespace graspless::render
