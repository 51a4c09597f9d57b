#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace graspless::render {

// Linear RGBA in [0, 1]. Alpha below 1 draws the primitive translucent, after the opaque ones.
struct Color {
  float r = 1.0F;
  float g = 1.0F;
  float b = 1.0F;
  float a = 1.0F;

  static constexpr Color from_rgb8(int red, int green, int blue, float alpha = 1.0F) {
    return {static_cast<float>(red) / 255.0F, static_cast<float>(green) / 255.0F,
            static_cast<float>(blue) / 255.0F, alpha};
  }
  constexpr Color with_alpha(float alpha) const { return {r, g, b, alpha}; }
  bool translucent() const { return a < 1.0F; }

  friend bool operator==(const Color&, const Color&) = default;
};

// A box centred on pose.translation(), its axes those of pose.linear().
struct Box {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents{0.5, 0.5, 0.5};
  Color color;
  // Empty, or six colours in the face order of the spec: +x, -x, +y, -y, +z, -z.
  std::vector<Color> face_colors{};
};

// A right prism: the footprint polygon (CCW, in the x-y plane of its frame) extruded from z = 0 to
// z = height, placed in the world by pose.
struct Prism {
  std::vector<Eigen::Vector2d> footprint{};
  double height = 1.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Color color;
  // Empty, or k + 2 colours for k footprint edges: the sides in edge order (edge i runs from vertex
  // i to vertex i + 1), then the top, then the bottom (the face order of the spec).
  std::vector<Color> face_colors{};
};

// A convex solid given by its faces, each a polygon counter-clockwise about its outward normal in
// the solid's frame, placed in the world by pose and drawn flat-shaded.
struct ConvexSolid {
  std::vector<std::vector<Eigen::Vector3d>> faces{};
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Color color;
};

struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.5;
  Color color;
};

// A line through the points, `width_px` pixels wide on screen whatever the distance.
struct Polyline {
  std::vector<Eigen::Vector3d> points{};
  Color color;
  float width_px = 2.0F;
};

// The field [0, size.x] x [0, size.y] on the plane z = 0: a filled rectangle, grid lines every
// `grid_spacing` units, and a border strip of `border_width` units just outside the field.
struct Floor {
  Eigen::Vector2d size{100.0, 100.0};
  double grid_spacing = 10.0;  // no grid when <= 0
  double border_width = 1.0;   // no border when <= 0
  Color fill = Color::from_rgb8(214, 212, 204);
  Color grid = Color::from_rgb8(160, 158, 150);
  Color border = Color::from_rgb8(52, 64, 92);
  float grid_width_px = 1.25F;
};

// Everything one frame shows, in world coordinates (z up). Plain data: build it, hand it to
// Renderer::render.
struct DrawList {
  Color background = Color::from_rgb8(236, 240, 245);
  std::optional<Floor> floor{};
  std::vector<Box> boxes{};
  std::vector<Prism> prisms{};
  std::vector<ConvexSolid> solids{};
  std::vector<Sphere> spheres{};
  std::vector<Polyline> polylines{};
};

}  // namespace graspless::render
