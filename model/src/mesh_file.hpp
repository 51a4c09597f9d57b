#pragma once

// The corners and triangles of a mesh file, read with assimp (OBJ, STL, PLY and the other
// formats it knows).

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace graspless {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
};

// Meshes with more triangles than this are refused: a part is described by its convex hull, and
// a hull of that many facets is a scan, not a part (reading and hulling one takes seconds).
inline constexpr std::size_t kMaxMeshTriangles = 200'000;

// The mesh in `path` with every coordinate multiplied by `scale`. Throws InputError naming `key`
// and the file when it cannot be read, holds no triangle, has more than kMaxMeshTriangles or a
// coordinate that is not finite.
TriangleMesh read_mesh_file(const std::filesystem::path& path, double scale,
                            const std::string& key);

// Volume enclosed by a closed mesh wound counter-clockwise seen from outside (divergence
// theorem); a mesh that is not closed or not consistently wound gives some other number.
double enclosed_volume(const TriangleMesh& mesh);

}  // namespace graspless
