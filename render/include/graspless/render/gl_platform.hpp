#pragma once

#include <memory>
#include <string>

namespace graspless::render {

// The window-system part of off-screen OpenGL: owns a GL 3.3+ core context and resolves GL entry
// points. Rendering itself goes to framebuffer objects, so a platform needs no visible surface.
// OSMesa implements it today; an EGL (surfaceless or pbuffer) platform can replace it.
class GlPlatform {
 public:
  using Proc = void (*)();

  virtual ~GlPlatform() = default;
  GlPlatform() = default;
  GlPlatform(const GlPlatform&) = delete;
  GlPlatform& operator=(const GlPlatform&) = delete;

  // Binds the context to the calling thread.
  virtual void make_current() = 0;
  // The entry point, or nullptr when the implementation lacks it.
  virtual Proc proc_address(const char* name) const = 0;
  // For messages, e.g. "OSMesa (llvmpipe)".
  virtual std::string description() const = 0;
};

// A software (llvmpipe) core-profile context from OSMesa; works with no display and no GPU.
// Throws std::runtime_error when no such context can be created.
std::unique_ptr<GlPlatform> make_osmesa_platform();

}  // namespace graspless::render
