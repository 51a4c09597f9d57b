#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "graspless/render/camera.hpp"
#include "graspless/render/draw_list.hpp"
#include "graspless/render/renderer.hpp"

namespace graspless::render {
namespace {

constexpr Color kRed{1.0F, 0.0F, 0.0F, 1.0F};
constexpr Color kGreen{0.0F, 1.0F, 0.0F, 1.0F};
constexpr Color kBlue{0.0F, 0.0F, 1.0F, 1.0F};
const Eigen::Vector3d kBoxCenter{30.0, 40.0, 5.0};

bool is_reddish(Rgba8 pixel) { return pixel.r > 120 && pixel.g < 50 && pixel.b < 50; }
bool is_greenish(Rgba8 pixel) { return pixel.g > 120 && pixel.r < 50 && pixel.b < 50; }
bool is_blueish(Rgba8 pixel) { return pixel.b > 120 && pixel.r < 50 && pixel.g < 50; }

bool near_color(Rgba8 pixel, Color color, int tolerance = 2) {
  const auto channel = [](float value) { return static_cast<int>(std::lround(value * 255.0F)); };
  return std::abs(pixel.r - channel(color.r)) <= tolerance &&
         std::abs(pixel.g - channel(color.g)) <= tolerance &&
         std::abs(pixel.b - channel(color.b)) <= tolerance;
}

int brightness(Rgba8 pixel) { return pixel.r + pixel.g + pixel.b; }

Rgba8 pixel_at(const Image& image, const Eigen::Vector2d& position) {
  return image.pixel(static_cast<int>(position.x()), static_cast<int>(position.y()));
}

DrawList floor_and_red_box() {
  DrawList scene;
  scene.floor = Floor{.size = {100.0, 100.0}, .grid_spacing = 10.0};
  Box box;
  box.pose = Eigen::Translation3d(kBoxCenter) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  box.half_extents = {2.5, 2.5, 5.0};
  box.color = kRed;
  scene.boxes.push_back(box);
  return scene;
}

// Low and in front of the box, looking slightly down: the image's top shows the sky beyond the
// field, i.e. the background.
Camera camera_at_box() {
  return Camera::look_at({30.0, 10.0, 8.0}, kBoxCenter, Eigen::Vector3d::UnitZ(), 40.0);
}

// One renderer for the whole suite: making contexts is the slow part.
Renderer& shared_renderer() {
  static Renderer renderer(RenderSettings{.width = 320, .height = 240});
  return renderer;
}

Image render_at(const DrawList& scene, const Camera& camera, int width, int height) {
  Renderer& renderer = shared_renderer();
  renderer.resize(width, height);
  return renderer.render(scene, camera);
}

int differing_pixels(const Image& a, const Image& b) {
  int count = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      count += a.pixel(x, y) == b.pixel(x, y) ? 0 : 1;
    }
  }
  return count;
}

TEST(Renderer, ImageHasTheRequestedSize) {
  const Image image = render_at(floor_and_red_box(), camera_at_box(), 320, 240);
  EXPECT_EQ(image.width(), 320);
  EXPECT_EQ(image.height(), 240);
  EXPECT_EQ(image.bytes().size(), 320U * 240U * 4U);
  // Odd sizes are fine for images (only video needs even ones).
  const Image odd = render_at(floor_and_red_box(), camera_at_box(), 321, 239);
  EXPECT_EQ(odd.width(), 321);
  EXPECT_EQ(odd.height(), 239);
}

TEST(Renderer, BoxIsRedAtItsProjectedCentreAndTheCornerIsBackground) {
  const DrawList scene = floor_and_red_box();
  const Camera camera = camera_at_box();
  const Image image = render_at(scene, camera, 320, 240);
  const Camera::Projected center = camera.project(kBoxCenter, 320, 240);
  ASSERT_TRUE(center.visible);
  EXPECT_TRUE(is_reddish(pixel_at(image, center.pixel)))
      << "pixel " << int(pixel_at(image, center.pixel).r) << ","
      << int(pixel_at(image, center.pixel).g) << "," << int(pixel_at(image, center.pixel).b);
  EXPECT_TRUE(near_color(image.pixel(0, 0), scene.background));
  EXPECT_TRUE(near_color(image.pixel(319, 0), scene.background));
  // Row 0 is the top: the bottom rows show the floor in front of the camera, not the sky.
  EXPECT_FALSE(near_color(image.pixel(160, 239), scene.background, 10));
  EXPECT_EQ(image.pixel(0, 0).a, 255);
}

TEST(Renderer, BoxFacesAreShadedDifferently) {
  DrawList scene = floor_and_red_box();
  scene.boxes[0].pose =
      Eigen::Translation3d(kBoxCenter) * Eigen::AngleAxisd(0.0, Eigen::Vector3d::UnitZ());
  scene.boxes[0].color = Color{0.8F, 0.8F, 0.8F, 1.0F};
  // From the front-left and above, the -x, -y and top faces are visible.
  const Camera camera = Camera::look_at({15.0, 20.0, 25.0}, kBoxCenter);
  const Image image = render_at(scene, camera, 320, 240);
  const auto face_pixel = [&](const Eigen::Vector3d& point) {
    return brightness(pixel_at(image, camera.project(point, 320, 240).pixel));
  };
  const int minus_x = face_pixel(kBoxCenter + Eigen::Vector3d(-2.5, 0.0, 0.0));
  const int minus_y = face_pixel(kBoxCenter + Eigen::Vector3d(0.0, -2.5, 0.0));
  const int top = face_pixel(kBoxCenter + Eigen::Vector3d(0.0, 0.0, 5.0));
  EXPECT_GT(std::abs(minus_x - minus_y), 15);
  EXPECT_GT(std::abs(top - minus_x), 15);
  EXPECT_GT(std::abs(top - minus_y), 15);
}

TEST(Renderer, TopViewDiffersFromPerspective) {
  const DrawList scene = floor_and_red_box();
  const Image perspective = render_at(scene, camera_at_box(), 320, 240);
  const Image top = render_at(scene, top_view(100.0, 100.0), 320, 240);
  EXPECT_GT(differing_pixels(perspective, top), 320 * 240 / 4);
}

TEST(Renderer, TopViewShowsBoxGridAndBorderWhereTheyAre) {
  const DrawList scene = floor_and_red_box();
  const Camera camera = top_view(100.0, 100.0);
  const Image image = render_at(scene, camera, 400, 400);
  const auto at = [&](double x, double y, double z = 0.0) {
    const Camera::Projected projected = camera.project({x, y, z}, 400, 400);
    EXPECT_TRUE(projected.visible);
    return pixel_at(image, projected.pixel);
  };
  EXPECT_TRUE(is_reddish(at(30.0, 40.0, 10.0)));
  // Field x grows to the right and y grows up in the image.
  const Eigen::Vector2d left = camera.project({10.0, 50.0, 0.0}, 400, 400).pixel;
  const Eigen::Vector2d right = camera.project({90.0, 50.0, 0.0}, 400, 400).pixel;
  const Eigen::Vector2d low = camera.project({50.0, 10.0, 0.0}, 400, 400).pixel;
  const Eigen::Vector2d high = camera.project({50.0, 90.0, 0.0}, 400, 400).pixel;
  EXPECT_LT(left.x(), right.x());
  EXPECT_GT(low.y(), high.y());
  // A grid line (x = 60) is darker than the floor between lines; the border darker still.
  const Rgba8 floor_pixel = at(65.0, 65.0);
  EXPECT_LT(brightness(at(60.0, 65.0)), brightness(floor_pixel) - 20);
  EXPECT_LT(brightness(at(-0.5, 50.0)), brightness(floor_pixel) - 150);
  // Outside field and border: background.
  EXPECT_TRUE(near_color(at(-3.5, 50.0), scene.background));
}

TEST(Renderer, DrawsSpheresPolylinesAndPrismsInTheirColours) {
  DrawList scene;
  scene.floor = Floor{.size = {100.0, 100.0}, .grid_spacing = 0.0};
  scene.spheres.push_back({{20.0, 80.0, 2.0}, 2.0, kGreen});
  scene.polylines.push_back({{{10.0, 10.0, 0.1}, {90.0, 10.0, 0.1}}, kBlue, 5.0F});
  Prism prism;
  prism.footprint = {{-6.0, -4.0}, {6.0, -4.0}, {0.0, 6.0}};  // a triangle
  prism.height = 4.0;
  prism.pose = Eigen::Isometry3d(Eigen::Translation3d(70.0, 60.0, 0.0));
  prism.color = kRed;
  scene.prisms.push_back(prism);
  const Camera camera = top_view(100.0, 100.0);
  const Image image = render_at(scene, camera, 400, 400);
  const auto at = [&](double x, double y, double z) {
    return pixel_at(image, camera.project({x, y, z}, 400, 400).pixel);
  };
  EXPECT_TRUE(is_greenish(at(20.0, 80.0, 4.0)));
  EXPECT_TRUE(is_blueish(at(50.0, 10.0, 0.1)));
  EXPECT_FALSE(is_blueish(at(50.0, 13.0, 0.1)));
  EXPECT_TRUE(is_reddish(at(70.0, 59.0, 4.0)));
  // Inside the triangle's bounding box but outside the triangle: floor.
  EXPECT_EQ(at(65.0, 65.0, 0.0), at(50.0, 50.0, 0.0));
}

// A tetrahedron's faces, each counter-clockwise about its outward normal, seen from above.
TEST(Renderer, DrawsConvexSolidsFromTheirFaces) {
  DrawList scene;
  scene.floor = Floor{.size = {100.0, 100.0}, .grid_spacing = 0.0};
  const Eigen::Vector3d a(-6, -4, 0), b(6, -4, 0), c(0, 6, 0), top(0, 0, 5);
  ConvexSolid solid;
  solid.faces = {{a, b, top}, {b, c, top}, {c, a, top}, {a, c, b}};
  solid.pose = Eigen::Isometry3d(Eigen::Translation3d(40.0, 40.0, 0.0));
  solid.color = kRed;
  scene.solids.push_back(solid);
  const Camera camera = top_view(100.0, 100.0);
  const Image image = render_at(scene, camera, 400, 400);
  const auto at = [&](double x, double y, double z) {
    return pixel_at(image, camera.project({x, y, z}, 400, 400).pixel);
  };
  EXPECT_TRUE(is_reddish(at(40.0, 40.0, 5.0)));
  EXPECT_TRUE(is_reddish(at(40.0, 37.0, 1.0)));
  EXPECT_EQ(at(45.0, 45.0, 0.0), at(70.0, 70.0, 0.0));  // outside the base: floor
  solid.faces.push_back({a, b});
  scene.solids = {solid};
  EXPECT_THROW(render_at(scene, camera, 400, 400), std::invalid_argument);
}

TEST(Renderer, FaceColoursFollowTheSpecFaceOrder) {
  DrawList scene;
  Box box;
  box.pose = Eigen::Isometry3d(Eigen::Translation3d(kBoxCenter));
  box.half_extents = {2.5, 2.5, 5.0};
  box.face_colors = {kRed, kRed, kRed, kRed, kGreen, kBlue};  // +x, -x, +y, -y, top, bottom
  scene.boxes.push_back(box);
  const Camera camera = top_view(100.0, 100.0);
  const Image image = render_at(scene, camera, 400, 400);
  EXPECT_TRUE(is_greenish(pixel_at(image, camera.project(kBoxCenter, 400, 400).pixel)));

  box.face_colors.resize(3);
  scene.boxes = {box};
  EXPECT_THROW(render_at(scene, camera, 400, 400), std::invalid_argument);
}

TEST(Renderer, TranslucentBoxBlendsWithTheFloor) {
  DrawList scene;
  scene.floor = Floor{.size = {100.0, 100.0}, .grid_spacing = 0.0};
  Box ghost;
  ghost.pose = Eigen::Isometry3d(Eigen::Translation3d(kBoxCenter));
  ghost.half_extents = {2.5, 2.5, 5.0};
  ghost.color = kRed.with_alpha(0.5F);
  scene.boxes.push_back(ghost);
  const Camera camera = top_view(100.0, 100.0);
  const Image image = render_at(scene, camera, 400, 400);
  const Rgba8 blended = pixel_at(image, camera.project(kBoxCenter, 400, 400).pixel);
  EXPECT_GT(blended.r, 120);
  EXPECT_GT(blended.g, 50);  // the floor shows through
  EXPECT_EQ(blended.a, 255);
}

TEST(Renderer, TwoRenderersInOneThreadDoNotMixUp) {
  Renderer second(RenderSettings{.width = 64, .height = 48});
  const DrawList scene = floor_and_red_box();
  const Image before = render_at(scene, camera_at_box(), 320, 240);
  const Image small = second.render(scene, camera_at_box());
  const Image after = render_at(scene, camera_at_box(), 320, 240);
  EXPECT_EQ(small.width(), 64);
  EXPECT_EQ(before, after);
}

// With multisampling, pixels on the box's slanted edges blend box and floor; without, every pixel
// is one or the other. (Also covers the single-sample path, which reads without a resolve.)
TEST(Renderer, MultisamplingSmoothsEdgesAndCanBeTurnedOff) {
  DrawList scene;
  scene.floor = Floor{.size = {100.0, 100.0}, .grid_spacing = 0.0, .border_width = 0.0};
  Box box;
  box.pose = Eigen::Translation3d(kBoxCenter) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
  box.half_extents = {20.0, 20.0, 5.0};
  box.color = kRed;
  scene.boxes.push_back(box);
  const auto blended_pixels = [&](int samples) {
    Renderer renderer(RenderSettings{.width = 200, .height = 200, .samples = samples});
    const Camera camera = top_view(100.0, 100.0);
    const Image image = renderer.render(scene, camera);
    const Rgba8 floor_pixel = pixel_at(image, camera.project({95.0, 5.0, 0.0}, 200, 200).pixel);
    const Rgba8 box_pixel = pixel_at(image, camera.project(kBoxCenter, 200, 200).pixel);
    EXPECT_TRUE(is_reddish(box_pixel));
    int blended = 0;
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const Rgba8 pixel = image.pixel(x, y);
        blended +=
            pixel == floor_pixel || pixel == box_pixel || near_color(pixel, scene.background, 0)
                ? 0
                : 1;
      }
    }
    return blended;
  };
  EXPECT_GT(blended_pixels(4), 100);
  EXPECT_EQ(blended_pixels(1), 0);
}

TEST(Renderer, RejectsImpossibleSizes) {
  EXPECT_THROW(shared_renderer().resize(0, 10), std::invalid_argument);
  EXPECT_THROW(shared_renderer().resize(10, -1), std::invalid_argument);
}

TEST(Camera, FrameTaskKeepsFieldAndPointsInView) {
  const std::vector<Eigen::Vector3d> points{{30.0, 40.0, 10.0}, {95.0, 95.0, 20.0}};
  for (const double aspect : {16.0 / 9.0, 1.0, 0.6}) {
    const int height = 360;
    const int width = static_cast<int>(height * aspect);
    const Camera camera = frame_task(100.0, 60.0, points, static_cast<double>(width) / height);
    std::vector<Eigen::Vector3d> all = points;
    all.insert(all.end(), {{0, 0, 0}, {100, 0, 0}, {0, 60, 0}, {100, 60, 0}});
    Eigen::AlignedBox2d extent;
    for (const Eigen::Vector3d& point : all) {
      const Camera::Projected projected = camera.project(point, width, height);
      EXPECT_TRUE(projected.visible) << point.transpose() << " at aspect " << aspect;
      extent.extend(projected.pixel);
    }
    // Not framed wastefully: the task spans most of the image in at least one direction.
    const double coverage = std::max(extent.sizes().x() / width, extent.sizes().y() / height);
    EXPECT_GT(coverage, 0.8) << "aspect " << aspect;
  }
}

TEST(Camera, TopViewCentresTheField) {
  const Camera camera = top_view(100.0, 50.0);
  const Camera::Projected center = camera.project({50.0, 25.0, 0.0}, 200, 100);
  EXPECT_NEAR(center.pixel.x(), 100.0, 1e-6);
  EXPECT_NEAR(center.pixel.y(), 50.0, 1e-6);
  for (const Eigen::Vector3d& corner : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(100, 50, 0)}) {
    EXPECT_TRUE(camera.project(corner, 200, 100).visible);
    EXPECT_TRUE(camera.project(corner, 100, 200).visible);  // portrait images fit it too
  }
}

TEST(Camera, LookAtRejectsDegenerateViews) {
  EXPECT_THROW(Camera::look_at({1, 2, 3}, {1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(Camera::look_at({0, 0, 10}, {0, 0, 0}, Eigen::Vector3d::UnitZ()),
               std::invalid_argument);
}

}  // namespace
}  // namespace graspless::render
