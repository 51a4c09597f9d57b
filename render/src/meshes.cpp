#include "meshes.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace graspless::render {
namespace {

SurfaceVertex make_vertex(const Eigen::Vector3d& position, const Eigen::Vector3d& normal) {
  return {{static_cast<float>(position.x()), static_cast<float>(position.y()),
           static_cast<float>(position.z())},
          {static_cast<float>(normal.x()), static_cast<float>(normal.y()),
           static_cast<float>(normal.z())}};
}

int size_of(const std::vector<SurfaceVertex>& vertices) {
  return static_cast<int>(vertices.size());
}

// Appends the flat polygon (CCW about `normal`) as a triangle fan.
void append_fan(std::vector<SurfaceVertex>& vertices, std::span<const Eigen::Vector3d> corners,
                const Eigen::Vector3d& normal) {
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
    vertices.push_back(make_vertex(corners[0], normal));
    vertices.push_back(make_vertex(corners[i], normal));
    vertices.push_back(make_vertex(corners[i + 1], normal));
  }
}

}  // namespace

std::vector<VertexRange> append_unit_cube(std::vector<SurfaceVertex>& vertices) {
  struct FaceAxes {
    Eigen::Vector3d normal, t1, t2;  // t1 x t2 = normal, so t1, t2 order is CCW about the normal
  };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const FaceAxes faces[] = {{x, y, z}, {-x, -y, z}, {y, -x, z}, {-y, x, z}, {z, x, y}, {-z, x, -y}};
  std::vector<VertexRange> ranges;
  for (const FaceAxes& face : faces) {
    const int first = size_of(vertices);
    const Eigen::Vector3d corners[] = {
        face.normal - face.t1 - face.t2, face.normal + face.t1 - face.t2,
        face.normal + face.t1 + face.t2, face.normal - face.t1 + face.t2};
    append_fan(vertices, corners, face.normal);
    ranges.push_back({first, size_of(vertices) - first});
  }
  return ranges;
}

VertexRange append_unit_sphere(std::vector<SurfaceVertex>& vertices, int slices, int stacks) {
  const int first = size_of(vertices);
  const auto point = [&](int slice, int stack) {
    const double azimuth = 2.0 * std::numbers::pi * slice / slices;
    const double polar = std::numbers::pi * stack / stacks;
    return Eigen::Vector3d(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
                           std::cos(polar));
  };
  const auto emit = [&](const Eigen::Vector3d& p) { vertices.push_back(make_vertex(p, p)); };
  for (int stack = 0; stack < stacks; ++stack) {
    for (int slice = 0; slice < slices; ++slice) {
      // Quad between two rings; seen from outside, increasing stack goes down and increasing slice
      // goes right, so this order is counter-clockwise.
      const Eigen::Vector3d top_left = point(slice, stack);
      const Eigen::Vector3d top_right = point(slice + 1, stack);
      const Eigen::Vector3d bottom_left = point(slice, stack + 1);
      const Eigen::Vector3d bottom_right = point(slice + 1, stack + 1);
      if (stack > 0) {  // the top ring's first triangle is degenerate
        emit(top_left);
        emit(bottom_left);
        emit(top_right);
      }
      if (stack + 1 < stacks) {
        emit(top_right);
        emit(bottom_left);
        emit(bottom_right);
      }
    }
  }
  return {first, size_of(vertices) - first};
}

std::vector<VertexRange> append_prism(std::vector<SurfaceVertex>& vertices,
                                      std::span<const Eigen::Vector2d> footprint, double height) {
  if (footprint.size() < 3) {
    throw std::invalid_argument("a prism footprint needs at least 3 vertices");
  }
  std::vector<VertexRange> ranges;
  const std::size_t count = footprint.size();
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector2d& from = footprint[i];
    const Eigen::Vector2d& to = footprint[(i + 1) % count];
    const Eigen::Vector2d edge = to - from;
    const Eigen::Vector3d normal = Eigen::Vector3d(edge.y(), -edge.x(), 0.0).normalized();
    const Eigen::Vector3d corners[] = {{from.x(), from.y(), 0.0},
                                       {to.x(), to.y(), 0.0},
                                       {to.x(), to.y(), height},
                                       {from.x(), from.y(), height}};
    const int first = size_of(vertices);
    append_fan(vertices, corners, normal);
    ranges.push_back({first, size_of(vertices) - first});
  }
  std::vector<Eigen::Vector3d> cap;
  for (const Eigen::Vector2d& corner : footprint) {
    cap.emplace_back(corner.x(), corner.y(), height);
  }
  int first = size_of(vertices);
  append_fan(vertices, cap, Eigen::Vector3d::UnitZ());
  ranges.push_back({first, size_of(vertices) - first});
  cap.clear();
  for (auto corner = footprint.rbegin(); corner != footprint.rend(); ++corner) {
    cap.emplace_back(corner->x(), corner->y(), 0.0);
  }
  first = size_of(vertices);
  append_fan(vertices, cap, -Eigen::Vector3d::UnitZ());
  ranges.push_back({first, size_of(vertices) - first});
  return ranges;
}

std::vector<VertexRange> append_convex_faces(std::vector<SurfaceVertex>& vertices,
                                             std::span<const std::vector<Eigen::Vector3d>> faces) {
  std::vector<VertexRange> ranges;
  for (const std::vector<Eigen::Vector3d>& corners : faces) {
    if (corners.size() < 3) throw std::invalid_argument("a solid's face needs at least 3 corners");
    // Newell's normal: exact for a planar polygon, and independent of which corner comes first.
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < corners.size(); ++i) {
      normal += corners[i].cross(corners[(i + 1) % corners.size()]);
    }
    const int first = size_of(vertices);
    append_fan(vertices, corners, normal.normalized());
    ranges.push_back({first, size_of(vertices) - first});
  }
  return ranges;
}

VertexRange append_floor_rectangle(std::vector<SurfaceVertex>& vertices, double x0, double y0,
                                   double x1, double y1) {
  const int first = size_of(vertices);
  const Eigen::Vector3d corners[] = {{x0, y0, 0.0}, {x1, y0, 0.0}, {x1, y1, 0.0}, {x0, y1, 0.0}};
  append_fan(vertices, corners, Eigen::Vector3d::UnitZ());
  return {first, size_of(vertices) - first};
}

}  // namespace graspless::render
