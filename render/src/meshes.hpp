#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

namespace graspless::render {

// Vertex of a lit surface, laid out as the surface shader expects (location 0 and 1).
struct SurfaceVertex {
  float position[3];
  float normal[3];
};

// A contiguous run of triangles in a vertex array, e.g. one face of a polyhedron.
struct VertexRange {
  int first = 0;
  int count = 0;
};

// Appends triangles; every function returns the ranges it appended, one per face, in the spec's
// face order. Triangles are counter-clockwise seen from outside.

// The cube [-1, 1]^3: faces +x, -x, +y, -y, +z, -z.
std::vector<VertexRange> append_unit_cube(std::vector<SurfaceVertex>& vertices);

// The unit sphere as one range.
VertexRange append_unit_sphere(std::vector<SurfaceVertex>& vertices, int slices, int stacks);

// Sides in edge order, then the top (z = height), then the bottom (z = 0).
std::vector<VertexRange> append_prism(std::vector<SurfaceVertex>& vertices,
                                      std::span<const Eigen::Vector2d> footprint, double height);

// Each face (a polygon counter-clockwise about its outward normal) as one range, flat-shaded.
std::vector<VertexRange> append_convex_faces(std::vector<SurfaceVertex>& vertices,
                                             std::span<const std::vector<Eigen::Vector3d>> faces);

// An upward-facing rectangle [x0, x1] x [y0, y1] at z = 0.
VertexRange append_floor_rectangle(std::vector<SurfaceVertex>& vertices, double x0, double y0,
                                   double x1, double y1);

}  // namespace graspless::render
