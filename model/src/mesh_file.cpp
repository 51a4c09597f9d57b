#include "mesh_file.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>

#include "graspless/model/scene.hpp"

namespace graspless {

TriangleMesh read_mesh_file(const std::filesystem::path& path, double scale,
                            const std::string& key) {
  const std::string where = key + " '" + path.string() + "'";
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError(where + ": no such file (the path is relative to the scene file)");
  }
  // The importer owns the scene it returns and frees it with itself.
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                           aiProcess_DropNormals | aiProcess_FindDegenerates);
  if (scene == nullptr) {
    throw InputError(where + ": not a mesh file assimp can read (OBJ, STL, PLY, ...): " +
                     importer.GetErrorString());
  }
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& part = *scene->mMeshes[m];
    const int first = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < part.mNumVertices; ++v) {
      const aiVector3D& p = part.mVertices[v];
      const Eigen::Vector3d point = scale * Eigen::Vector3d(p.x, p.y, p.z);
      if (!point.allFinite()) {
        throw InputError(where + ": vertex " + std::to_string(mesh.vertices.size()) +
                         " has a coordinate that is not a finite number");
      }
      mesh.vertices.push_back(point);
    }
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      mesh.triangles.push_back({first + static_cast<int>(face.mIndices[0]),
                                first + static_cast<int>(face.mIndices[1]),
                                first + static_cast<int>(face.mIndices[2])});
      if (mesh.triangles.size() > kMaxMeshTriangles) {
        throw InputError(where + ": more than " + std::to_string(kMaxMeshTriangles) +
                         " triangles; give the part's convex hull (a simplified mesh) instead");
      }
    }
  }
  if (mesh.triangles.empty()) throw InputError(where + ": the file holds no triangle");
  return mesh;
}

double enclosed_volume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (const std::array<int, 3>& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

}  // namespace graspless
