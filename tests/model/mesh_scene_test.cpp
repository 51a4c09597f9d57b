// Objects from mesh files: the shipped meshes, and the files a scene must refuse.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "graspless/model/body.hpp"
#include "graspless/model/convex_polyhedron.hpp"
#include "graspless/model/scene.hpp"

namespace graspless {
namespace {

using nlohmann::json;

const std::string kScenes = std::string(GRASPLESS_SOURCE_DIR) + "/assets/scenes/";

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// A scene next to `mesh_name` whose object is that mesh.
Scene mesh_scene(const std::string& mesh_name, bool convex_hull = false) {
  const json document = {
      {"object",
       {{"shape", "mesh"}, {"file", mesh_name}, {"mass", 1.0}, {"convex_hull", convex_hull}}}};
  return parse_scene(document, ::testing::TempDir() + "scene.json");
}

std::string message_of(const std::string& mesh_name) {
  try {
    mesh_scene(mesh_name);
  } catch (const InputError& error) {
    return error.what();
  }
  return "accepted";
}

struct ShippedObject {
  const char* scene;
  int faces;
  double volume;
  double height;
};

TEST(MeshScenes, TheShippedMeshesAreTheirHulls) {
  const double octagon = 2.0 * std::sqrt(2.0);  // area of a regular octagon of circumradius 1
  const ShippedObject objects[] = {
      {"wedge.json", 5, 8.0 * 6.0 * 4.0 / 2, 4.0},
      {"truncated_pyramid.json", 6, 5.0 / 3 * (36 + 16 + std::sqrt(36.0 * 16)), 5.0},
      {"chamfered_block.json", 10,
       6 * 5 * 6 - 2 * (6 + 5) * 0.8 * 0.8 / 2 + 4 * 0.8 * 0.8 * 0.8 / 3, 6.0},
      // 2 straight, then a frustum of octagons from circumradius 4 to 3 over 1.
      {"obj_part.json", 18, octagon * (16 * 2 + (16 + 9 + 12) / 3.0), 3.0}};
  for (const ShippedObject& object : objects) {
    const Scene scene = load_scene(kScenes + object.scene);
    ASSERT_EQ(scene.object.shape, ShapeKind::kPolyhedron) << object.scene;
    const Body body(scene.object);
    EXPECT_EQ(body.face_count(), object.faces) << object.scene;
    EXPECT_DOUBLE_EQ(body.height(), object.height) << object.scene;
    const ConvexPolyhedron hull =
        ConvexPolyhedron::from_points(scene.object.vertices, object.scene);
    // Mesh files hold single-precision coordinates.
    EXPECT_NEAR(hull.solid().volume, object.volume, 1e-6 * object.volume) << object.scene;
    // The plan carries the hull's corners, not the file: written back it is a polyhedron.
    EXPECT_EQ(scene_to_json(scene)["object"]["shape"], "polyhedron");
  }
}

// An L-shaped solid (two boxes side by side, different heights), closed and outward-wound.
std::string l_shaped_obj() {
  std::string text;
  const double corners[][3] = {{0, 0, 0}, {4, 0, 0}, {4, 2, 0}, {2, 2, 0}, {2, 4, 0}, {0, 4, 0},
                               {0, 0, 2}, {4, 0, 2}, {4, 2, 2}, {2, 2, 2}, {2, 4, 2}, {0, 4, 2}};
  for (const auto& c : corners) {
    text += "v " + std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) +
            "\n";
  }
  // Bottom (seen from below) and top fans from the inner corner's neighbours, then the sides.
  text += "f 1 6 5\nf 1 5 4\nf 1 4 3\nf 1 3 2\n";
  text += "f 7 8 9\nf 7 9 10\nf 7 10 11\nf 7 11 12\n";
  for (int i = 0; i < 6; ++i) {
    const int a = i + 1;
    const int b = (i + 1) % 6 + 1;
    text += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(b + 6) + "\n";
    text +=
        "f " + std::to_string(a) + " " + std::to_string(b + 6) + " " + std::to_string(a + 6) + "\n";
  }
  return text;
}

// Obstacles from corners and from a mesh file: read as polyhedra in their own frames, written back
// with their corners, and read again the same.
TEST(MeshScenes, PolyhedralObstaclesAreReadAndWrittenBack) {
  const Scene scene = load_scene(kScenes + "polyhedral_obstacles.json");
  ASSERT_EQ(scene.obstacles.size(), 2u);
  const Obstacle& pyramid = scene.obstacles[0];
  ASSERT_TRUE(pyramid.is_polyhedron());
  const ConvexPolyhedron hull = ConvexPolyhedron::from_points(pyramid.vertices, "pyramid");
  EXPECT_EQ(hull.vertices().size(), 8u);
  EXPECT_NEAR(hull.highest_z(), 10.0, 1e-6);  // the mesh is 5 high, scaled by 2
  // Scaled 2x: 12 x 12 base, 8 x 8 top, 10 high.
  EXPECT_NEAR(hull.solid().volume, 10.0 / 3 * (144 + 64 + 96), 1e-4);
  EXPECT_TRUE(scene.obstacles[1].is_polyhedron());
  EXPECT_EQ(scene.obstacles[1].vertices.size(), 6u);
  const json written = scene_to_json(scene);
  EXPECT_EQ(written["obstacles"][0]["shape"], "polyhedron");
  EXPECT_FALSE(written["obstacles"][0].contains("size"));
  const Scene again = parse_scene(written, "written");
  ASSERT_EQ(again.obstacles.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(again.obstacles[i].vertices, scene.obstacles[i].vertices);
    EXPECT_EQ(again.obstacles[i].center, scene.obstacles[i].center);
    EXPECT_EQ(again.obstacles[i].yaw, scene.obstacles[i].yaw);
  }
}

TEST(MeshScenes, ANonConvexObstacleMeshIsRefusedNamingTheFile) {
  temp_file("l_obstacle.obj", l_shaped_obj());
  const json document = {
      {"obstacles", {{{"shape", "mesh"}, {"file", "l_obstacle.obj"}, {"center", {80, 80}}}}}};
  try {
    parse_scene(document, ::testing::TempDir() + "scene.json");
    FAIL() << "accepted";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("obstacles[0].file"), std::string::npos) << message;
    EXPECT_NE(message.find("l_obstacle.obj"), std::string::npos) << message;
    EXPECT_NE(message.find("not convex"), std::string::npos) << message;
  }
}

TEST(MeshScenes, ANonConvexMeshIsRefusedUnlessItsHullIsAskedFor) {
  temp_file("l_shape.obj", l_shaped_obj());
  const std::string message = message_of("l_shape.obj");
  EXPECT_NE(message.find("l_shape.obj"), std::string::npos) << message;
  EXPECT_NE(message.find("not convex"), std::string::npos) << message;
  EXPECT_NE(message.find("convex_hull"), std::string::npos) << message;
  const Scene hull = mesh_scene("l_shape.obj", true);
  EXPECT_EQ(Body(hull.object).face_count(), 7);  // the cut corner becomes one slanted side
}

TEST(MeshScenes, MissingEmptyAndNaNMeshesAreRefusedNamingTheFile) {
  for (const std::string& name : {std::string("missing.obj"), std::string("empty.obj"),
                                  std::string("nan.obj"), std::string("flat.obj")}) {
    if (name == "empty.obj") temp_file(name, "");
    if (name == "nan.obj")
      temp_file(name,
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 1\nf 1 2 3\n"
                "f 1 2 4\nf 2 3 4\nf 3 1 4\n");
    if (name == "flat.obj") temp_file(name, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string message = message_of(name);
    EXPECT_NE(message.find(name), std::string::npos) << message;
    EXPECT_NE(message.find("object.file"), std::string::npos) << message;
  }
}

// A binary STL of one triangle more than the limit: refused before any hull is computed.
TEST(MeshScenes, AMeshOverTheTriangleLimitIsRefused) {
  const std::string path = ::testing::TempDir() + "huge.stl";
  {
    std::ofstream out(path, std::ios::binary);
    const std::string header(80, ' ');
    out.write(header.data(), 80);
    const std::uint32_t count = 200'001;
    out.write(reinterpret_cast<const char*>(&count), 4);
    for (std::uint32_t i = 0; i < count; ++i) {
      const float x = static_cast<float>(i % 1000);
      const float y = static_cast<float>(i / 1000);
      const float triangle[12] = {0, 0, 1, x, y, 0, x + 1, y, 0, x, y + 1, 0};
      out.write(reinterpret_cast<const char*>(triangle), sizeof(triangle));
      const std::uint16_t attributes = 0;
      out.write(reinterpret_cast<const char*>(&attributes), 2);
    }
  }
  const std::string message = message_of("huge.stl");
  EXPECT_NE(message.find("huge.stl"), std::string::npos) << message;
  EXPECT_NE(message.find("more than 200000 triangles"), std::string::npos) << message;
}

}  // namespace
}  // namespace graspless
