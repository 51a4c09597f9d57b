#include "graspless/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace graspless::render {
namespace {

double degrees_to_radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// Camera frame (right, up, backward) for a view from eye to target.
struct ViewBasis {
  Eigen::Vector3d right;
  Eigen::Vector3d up;
  Eigen::Vector3d forward;
};

ViewBasis view_basis(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                     const Eigen::Vector3d& up_hint) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d right = forward.cross(up_hint);
  if (!forward.allFinite() || right.norm() < 1e-9) {
    throw std::invalid_argument(
        "camera: eye and target must differ and the up vector must not be parallel to the view "
        "direction");
  }
  return {right.normalized(), right.normalized().cross(forward), forward};
}

// Largest |NDC| coordinate of the points, or infinity when one lies behind the camera.
double ndc_extent(const Camera& camera, double aspect, std::span<const Eigen::Vector3d> points) {
  const Eigen::Matrix4d view_projection = camera.view_projection(aspect);
  double extent = 0.0;
  for (const Eigen::Vector3d& point : points) {
    const Eigen::Vector4d clip = view_projection * point.homogeneous();
    if (clip.w() <= camera.near_plane) {
      return std::numeric_limits<double>::infinity();
    }
    extent = std::max({extent, std::abs(clip.x() / clip.w()), std::abs(clip.y() / clip.w())});
  }
  return extent;
}

// Centre of the points' NDC bounding rectangle.
Eigen::Vector2d ndc_center(const Camera& camera, double aspect,
                           std::span<const Eigen::Vector3d> points) {
  const Eigen::Matrix4d view_projection = camera.view_projection(aspect);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const Eigen::Vector3d& point : points) {
    const Eigen::Vector4d clip = view_projection * point.homogeneous();
    const Eigen::Vector2d ndc = clip.head<2>() / clip.w();
    lo = lo.cwiseMin(ndc);
    hi = hi.cwiseMax(ndc);
  }
  return (lo + hi) / 2;
}

}  // namespace

Camera Camera::look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up, double fov_y_deg) {
  view_basis(eye, target, up);  // validates
  Camera camera;
  camera.projection = Projection::kPerspective;
  camera.eye = eye;
  camera.target = target;
  camera.up = up;
  camera.fov_y_deg = fov_y_deg;
  const double distance = (target - eye).norm();
  camera.near_plane = std::max(distance / 1000.0, 1e-3);
  camera.far_plane = distance * 10.0;
  return camera;
}

Eigen::Matrix4d Camera::view_matrix() const {
  const ViewBasis basis = view_basis(eye, target, up);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = basis.right.transpose();
  view.block<1, 3>(1, 0) = basis.up.transpose();
  view.block<1, 3>(2, 0) = -basis.forward.transpose();
  view(0, 3) = -basis.right.dot(eye);
  view(1, 3) = -basis.up.dot(eye);
  view(2, 3) = basis.forward.dot(eye);
  return view;
}

Eigen::Matrix4d Camera::projection_matrix(double aspect) const {
  if (!(aspect > 0.0) || !(near_plane > 0.0) || !(far_plane > near_plane)) {
    throw std::invalid_argument("camera: need aspect > 0 and 0 < near_plane < far_plane");
  }
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Zero();
  const double depth = far_plane - near_plane;
  if (projection == Projection::kPerspective) {
    const double focal = 1.0 / std::tan(degrees_to_radians(fov_y_deg) / 2);
    matrix(0, 0) = focal / aspect;
    matrix(1, 1) = focal;
    matrix(2, 2) = -(far_plane + near_plane) / depth;
    matrix(2, 3) = -2.0 * far_plane * near_plane / depth;
    matrix(3, 2) = -1.0;
    return matrix;
  }
  // Grow whichever half extent is too small for the aspect so the whole region stays visible.
  double half_width = ortho_half_extents.x();
  double half_height = ortho_half_extents.y();
  if (half_width / half_height < aspect) {
    half_width = half_height * aspect;
  } else {
    half_height = half_width / aspect;
  }
  matrix(0, 0) = 1.0 / half_width;
  matrix(1, 1) = 1.0 / half_height;
  matrix(2, 2) = -2.0 / depth;
  matrix(2, 3) = -(far_plane + near_plane) / depth;
  matrix(3, 3) = 1.0;
  return matrix;
}

Camera::Projected Camera::project(const Eigen::Vector3d& world, int width, int height) const {
  const double aspect = static_cast<double>(width) / static_cast<double>(height);
  const Eigen::Vector4d clip = view_projection(aspect) * world.homogeneous();
  Projected result;
  if (clip.w() <= 0.0) {
    return result;
  }
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  result.pixel = {(ndc.x() + 1.0) / 2.0 * width, (1.0 - ndc.y()) / 2.0 * height};
  result.visible = (ndc.array().abs() <= 1.0).all();
  return result;
}

Camera frame_task(double field_width, double field_height,
                  std::span<const Eigen::Vector3d> points_of_interest, double aspect) {
  std::vector<Eigen::Vector3d> points{
      {0, 0, 0}, {field_width, 0, 0}, {0, field_height, 0}, {field_width, field_height, 0}};
  points.insert(points.end(), points_of_interest.begin(), points_of_interest.end());
  Eigen::AlignedBox3d bounds;
  for (const Eigen::Vector3d& point : points) {
    bounds.extend(point);
  }
  const double radius = std::max(bounds.diagonal().norm() / 2, 1e-3);

  // From the front-left, 45 degrees up: the -x and -y sides and the top of objects are visible and
  // lit differently.
  const double azimuth = degrees_to_radians(-112.0);
  const double elevation = degrees_to_radians(45.0);
  const Eigen::Vector3d toward_eye(std::cos(elevation) * std::cos(azimuth),
                                   std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  constexpr double kFovYDeg = 35.0;
  constexpr double kTargetExtent = 0.92;  // leaves a margin of 4 % of the image on each side

  Camera camera;
  camera.fov_y_deg = kFovYDeg;
  camera.target = bounds.center();
  const auto place = [&](double distance) {
    camera.eye = camera.target + distance * toward_eye;
    camera.near_plane = std::max(distance - 2.0 * radius, distance / 100.0);
    camera.far_plane = distance + 2.0 * radius;
  };
  const double fov_min =
      std::min(degrees_to_radians(kFovYDeg),
               2 * std::atan(std::tan(degrees_to_radians(kFovYDeg) / 2) * aspect));
  // Fit the distance by bisection, then re-centre the target on what is seen, twice.
  for (int round = 0; round < 3; ++round) {
    double near_distance = radius * 0.01;
    double far_distance = 4.0 * radius / std::sin(fov_min / 2);
    for (int step = 0; step < 50; ++step) {
      const double middle = (near_distance + far_distance) / 2;
      place(middle);
      (ndc_extent(camera, aspect, points) > kTargetExtent ? near_distance : far_distance) = middle;
    }
    place(far_distance);
    if (round == 2) {
      break;
    }
    const Eigen::Vector2d offset = ndc_center(camera, aspect, points);
    const double distance = (camera.target - camera.eye).norm();
    const double half_height = distance * std::tan(degrees_to_radians(kFovYDeg) / 2);
    const ViewBasis basis = view_basis(camera.eye, camera.target, camera.up);
    camera.target +=
        basis.right * offset.x() * half_height * aspect + basis.up * offset.y() * half_height;
  }
  return camera;
}

Camera top_view(double field_width, double field_height, double scene_height) {
  const double margin = 0.05 * std::max(field_width, field_height);
  Camera camera;
  camera.projection = Camera::Projection::kOrthographic;
  camera.target = {field_width / 2, field_height / 2, 0.0};
  camera.eye = camera.target + Eigen::Vector3d(0, 0, scene_height + 10.0);
  camera.up = Eigen::Vector3d::UnitY();
  camera.ortho_half_extents = {field_width / 2 + margin, field_height / 2 + margin};
  camera.near_plane = 1.0;
  camera.far_plane = scene_height + 20.0;
  return camera;
}

}  // namespace graspless::render
