#include "graspless/model/collision.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "graspless/model/convex_polyhedron.hpp"
#include "graspless/model/obstacle.hpp"

namespace graspless {
namespace {

// What a broadphase query collects: the first narrowphase hit ends it.
struct QueryHit {
  bool hit = false;
};

bool stop_at_first_hit(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  auto* query = static_cast<QueryHit*>(data);
  fcl::CollisionRequestd request;
  request.gjk_solver_type = fcl::GST_INDEP;
  fcl::CollisionResultd result;
  query->hit = fcl::collide(a, b, request, result) > 0;
  return query->hit;
}

struct QueryDistance {
  double nearest = std::numeric_limits<double>::max();
};

bool nearest_distance(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data,
                      double& bound) {
  auto* query = static_cast<QueryDistance*>(data);
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_INDEP;
  request.enable_signed_distance = true;
  fcl::DistanceResultd result;
  fcl::distance(a, b, request, result);
  query->nearest = std::min(query->nearest, result.min_distance);
  bound = query->nearest;
  return false;
}

// The hull's corners and faces, shifted by `shift`.
std::shared_ptr<fcl::CollisionGeometryd> make_hull_shape(const ConvexPolyhedron& hull,
                                                         const Eigen::Vector3d& shift) {
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>();
  for (const Eigen::Vector3d& v : hull.vertices()) vertices->push_back(v - shift);
  auto faces = std::make_shared<std::vector<int>>();
  for (const PolyhedronFace& face : hull.faces()) {
    faces->push_back(static_cast<int>(face.vertices.size()));
    faces->insert(faces->end(), face.vertices.begin(), face.vertices.end());
  }
  return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.faces().size()), faces);
}

std::shared_ptr<fcl::CollisionGeometryd> make_object_shape(const Scene& scene, const Body& body) {
  if (scene.object.shape == ShapeKind::kBox) {
    return std::make_shared<fcl::Boxd>(scene.object.size);
  }
  if (scene.object.shape == ShapeKind::kPolyhedron) {
    // Shifted down by half the height like the box, which FCL centres.
    return make_hull_shape(ConvexPolyhedron::from_points(scene.object.vertices, "object.vertices"),
                           Eigen::Vector3d(0.0, 0.0, scene.object.object_height() / 2));
  }
  // Vertices: bottom ring then top ring, centred on the centre of mass like the box.
  const auto& footprint = body.footprint();
  const int n = static_cast<int>(footprint.size());
  const double half = body.height() / 2;
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>();
  for (const auto& p : footprint) vertices->emplace_back(p.x(), p.y(), -half);
  for (const auto& p : footprint) vertices->emplace_back(p.x(), p.y(), half);
  auto faces = std::make_shared<std::vector<int>>();
  faces->push_back(n);  // top, counter-clockwise seen from above
  for (int i = 0; i < n; ++i) faces->push_back(n + i);
  faces->push_back(n);  // bottom, counter-clockwise seen from below
  for (int i = n - 1; i >= 0; --i) faces->push_back(i);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    faces->insert(faces->end(), {4, i, j, n + j, n + i});
  }
  return std::make_shared<fcl::Convexd>(vertices, n + 2, faces);
}

fcl::Transform3d planar_transform(double x, double y, double z, double yaw) {
  fcl::Transform3d transform = fcl::Transform3d::Identity();
  transform.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  transform.translation() = Eigen::Vector3d(x, y, z);
  return transform;
}

}  // namespace

struct CollisionChecker::Impl {
  Eigen::Vector2d field;
  std::vector<Eigen::Vector2d> footprint;
  double object_height = 0.0;
  double object_radius = 0.0;
  double finger_radius = 0.0;
  std::shared_ptr<fcl::CollisionGeometryd> object_shape;
  std::shared_ptr<fcl::Sphered> finger_shape;
  // The obstacles in an AABB tree: a query visits only those whose boxes overlap its own, so a
  // check costs about log(n) rather than n (a thousand obstacles off the path cost little).
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> obstacles;
  fcl::DynamicAABBTreeCollisionManagerd obstacle_tree;
  const Body* body = nullptr;

  fcl::Transform3d object_transform(const Pose& pose) const {
    return planar_transform(pose.x, pose.y, object_height / 2, pose.theta);
  }

  bool hits_an_obstacle(const std::shared_ptr<fcl::CollisionGeometryd>& shape,
                        const fcl::Transform3d& transform) const {
    if (obstacles.empty()) return false;
    fcl::CollisionObjectd query(shape, transform);
    QueryHit hit;
    obstacle_tree.collide(&query, &hit, stop_at_first_hit);
    return hit.hit;
  }
};

CollisionChecker::CollisionChecker(const Scene& scene, const Body& body)
    : impl_(std::make_unique<Impl>()) {
  impl_->field = scene.field;
  impl_->footprint = body.footprint();
  impl_->object_height = body.height();
  impl_->object_radius = std::hypot(body.footprint_radius(), body.height() / 2);
  impl_->finger_radius = scene.fingers.radius;
  impl_->object_shape = make_object_shape(scene, body);
  impl_->finger_shape = std::make_shared<fcl::Sphered>(scene.fingers.radius);
  impl_->body = &body;
  std::vector<fcl::CollisionObjectd*> registered;
  for (const auto& obstacle : scene.obstacles) {
    impl_->obstacles.push_back(
        obstacle.is_polyhedron()
            ? std::make_unique<fcl::CollisionObjectd>(
                  make_hull_shape(obstacle_hull(obstacle), Eigen::Vector3d::Zero()),
                  obstacle_frame(obstacle))
            : std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(obstacle.size),
                                                      box_obstacle_pose(obstacle)));
    registered.push_back(impl_->obstacles.back().get());
  }
  impl_->obstacle_tree.registerObjects(registered);
  impl_->obstacle_tree.setup();
}

CollisionChecker::~CollisionChecker() = default;
CollisionChecker::CollisionChecker(CollisionChecker&&) noexcept = default;
CollisionChecker& CollisionChecker::operator=(CollisionChecker&&) noexcept = default;

bool CollisionChecker::object_inside_field(const Pose& pose) const {
  const ObjectToWorld to_world(pose);
  for (const auto& vertex : impl_->footprint) {
    const Eigen::Vector3d world = to_world({vertex.x(), vertex.y(), 0.0});
    if (world.x() < 0.0 || world.y() < 0.0 || world.x() > impl_->field.x() ||
        world.y() > impl_->field.y()) {
      return false;
    }
  }
  return true;
}

bool CollisionChecker::object_clear_of_obstacles(const Pose& pose) const {
  return !impl_->hits_an_obstacle(impl_->object_shape, impl_->object_transform(pose));
}

bool CollisionChecker::sphere_free(const Eigen::Vector3d& world_center) const {
  const double radius = impl_->finger_radius;
  if (world_center.z() < radius - 1e-9) return false;
  fcl::Transform3d at_center = fcl::Transform3d::Identity();  // a sphere needs no rotation
  at_center.translation() = world_center;
  return !impl_->hits_an_obstacle(impl_->finger_shape, at_center);
}

bool CollisionChecker::fingers_free(const Pose& pose,
                                    std::span<const FingerLocation> fingers) const {
  const double radius = impl_->finger_radius;
  std::vector<Eigen::Vector3d> centers;
  centers.reserve(fingers.size());
  const ObjectToWorld to_world(pose);
  for (const auto& finger : fingers) {
    centers.push_back(to_world(impl_->body->sphere_center(finger, radius)));
    if (!sphere_free(centers.back())) return false;
  }
  for (std::size_t i = 0; i < centers.size(); ++i) {
    for (std::size_t j = i + 1; j < centers.size(); ++j) {
      if ((centers[i] - centers[j]).norm() < 2 * radius) return false;
    }
  }
  return true;
}

double CollisionChecker::object_obstacle_distance(const Pose& pose) const {
  QueryDistance query;
  if (impl_->obstacles.empty()) return query.nearest;
  fcl::CollisionObjectd object(impl_->object_shape, impl_->object_transform(pose));
  impl_->obstacle_tree.distance(&object, &query, nearest_distance);
  return query.nearest;
}

}  // namespace graspless
