#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>

namespace graspless::render {

// A view of the world. Fitting depends on the image's aspect ratio, so the projection is made per
// image: perspective keeps the vertical field of view; orthographic keeps the region
// `ortho_half_extents` (half width, half height in view units) fully visible at any aspect.
struct Camera {
  enum class Projection { kPerspective, kOrthographic };

  Projection projection = Projection::kPerspective;
  Eigen::Vector3d eye{0.0, -10.0, 10.0};
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double fov_y_deg = 40.0;                       // perspective only
  Eigen::Vector2d ortho_half_extents{1.0, 1.0};  // orthographic only
  double near_plane = 0.1;
  double far_plane = 1000.0;

  // Throws std::invalid_argument when eye == target or up is parallel to the view direction.
  static Camera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                        const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ(),
                        double fov_y_deg = 40.0);

  Eigen::Matrix4d view_matrix() const;
  Eigen::Matrix4d projection_matrix(double aspect) const;
  Eigen::Matrix4d view_projection(double aspect) const {
    return projection_matrix(aspect) * view_matrix();
  }

  // Pixel coordinates (x right, y down, origin at the top-left corner of the image) of a world
  // point; the centre of pixel (i, j) is (i + 0.5, j + 0.5). Also reports whether the point lies in
  // front of the camera and inside the view.
  struct Projected {
    Eigen::Vector2d pixel;
    bool visible = false;
  };
  Projected project(const Eigen::Vector3d& world, int width, int height) const;
};

// A perspective camera that looks obliquely from the front-left corner of the field at
// [0, W] x [0, H] and everything in `points_of_interest` (object corners, finger centres, path
// points), at the smallest distance that keeps all of it inside the image of that aspect ratio.
Camera frame_task(double field_width, double field_height,
                  std::span<const Eigen::Vector3d> points_of_interest, double aspect = 16.0 / 9.0);

// An orthographic camera straight down on the field, x to the right and y up in the image, with a
// small margin around the field.
Camera top_view(double field_width, double field_height, double scene_height = 20.0);

}  // namespace graspless::render
