#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "graspless/render/camera.hpp"
#include "graspless/render/draw_list.hpp"
#include "graspless/render/gl_platform.hpp"
#include "graspless/render/image.hpp"

namespace graspless::render {

// Two directional lights and ambient, Lambert shading. The key light comes from the left of the
// default viewing direction (azimuth -150 degrees, 50 degrees up) rather than from the camera, so
// the two side faces a camera sees get clearly different brightness; a weak fill from the
// back-right keeps faces turned away from the key from going flat.
struct Lighting {
  Eigen::Vector3d key_direction{-0.557, -0.321, 0.766};  // towards the light; normalised on use
  Eigen::Vector3d fill_direction{0.785, 0.453, 0.423};
  float ambient = 0.4F;
  float key = 0.55F;
  float fill = 0.25F;
};

struct RenderSettings {
  int width = 1280;
  int height = 720;
  // Multisample anti-aliasing; 1 turns it off (about 8 instead of 21 ms of CPU per 1280x720 frame
  // on llvmpipe).
  int samples = 4;
  Lighting lighting{};
};

// Draws DrawLists off-screen. Meshes, shaders and buffers are made once and reused, so successive
// frames cost only the drawing. Not thread-safe; one per thread. A moved-from Renderer may only be
// destroyed or assigned to.
class Renderer {
 public:
  // Throws std::runtime_error when no OpenGL 3.3 context can be made.
  explicit Renderer(RenderSettings settings = {},
                    std::unique_ptr<GlPlatform> platform = make_osmesa_platform());
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  // Throws std::invalid_argument for a size the GL cannot allocate.
  void resize(int width, int height);
  int width() const;
  int height() const;

  Image render(const DrawList& scene, const Camera& camera);
  // Same, into `image`, whose storage is reused when its size matches.
  void render(const DrawList& scene, const Camera& camera, Image& image);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspless::render
