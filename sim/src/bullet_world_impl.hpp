#pragma once

// The inside of BulletWorld, shared by the world's set-up and stepping (bullet_world.cpp) and its
// contact readout and friction (bullet_contacts.cpp).
#include <btBulletDynamicsCommon.h>

#include <memory>
#include <vector>

#include "contact_friction.hpp"
#include "floor_contact.hpp"
#include "graspless/sim/bullet_world.hpp"

namespace graspless::sim {

static_assert(sizeof(btScalar) == sizeof(double),
              "sim must be built against Bullet's double-precision libraries (bullet-float64)");

// Collision groups: fingers touch the object only, never the floor, obstacles or each other.
inline constexpr int kEnvironmentGroup = 1 << 6;
inline constexpr int kObjectGroup = 1 << 7;
inline constexpr int kFingerGroup = 1 << 8;
inline constexpr int kEnvironmentMask = kObjectGroup;
inline constexpr int kObjectMask = kEnvironmentGroup | kFingerGroup;
inline constexpr int kFingerMask = kObjectGroup;

// User indices mark the role of each collision object in contact manifolds.
inline constexpr int kEnvironmentIndex = -2;  // obstacles
inline constexpr int kGroundIndex = -3;
inline constexpr int kObjectIndex = -1;  // fingers use their own index 0, 1, ...

inline btVector3 to_bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector3d to_eigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

inline btTransform to_bt(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d r = t.rotation();
  btMatrix3x3 basis(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1),
                    r(2, 2));
  return btTransform(basis, to_bt(Eigen::Vector3d(t.translation())));
}

inline Eigen::Isometry3d to_eigen(const btTransform& t) {
  Eigen::Matrix3d r;
  const btMatrix3x3& b = t.getBasis();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = b[i][j];
  }
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() = r;
  result.translation() = to_eigen(t.getOrigin());
  return result;
}

// Frictionless-about-rolling, inelastic, never sleeping: the settings the replay asks of every
// body.
inline void configure_surface(btRigidBody& body, double friction) {
  body.setFriction(friction);
  body.setRollingFriction(0.0);
  body.setSpinningFriction(0.0);
  body.setRestitution(0.0);
  body.setActivationState(DISABLE_DEACTIVATION);
}

struct BulletWorld::Impl {
  struct Finger {
    std::unique_ptr<btRigidBody> body;
    FingerBodyMode mode = FingerBodyMode::kGhost;
    FingerFriction friction;
    Eigen::Vector3d friction_on_object = Eigen::Vector3d::Zero();  // applied in the last step
  };

  // A finger's contact with the object as the last step left it.
  struct FingerTouch {
    int points = 0;
    double min_distance = 1e300;
    double normal_force = 0.0;
    Eigen::Vector3d normal_on_object = Eigen::Vector3d::Zero();  // the normal force's part
    Eigen::Vector3d outward_normal = Eigen::Vector3d::Zero();    // of the object's face
  };

  WorldSettings settings;
  double finger_radius = 0.0;
  double object_floor_friction = 0.0;
  double object_finger_friction = 0.0;
  FrictionGains finger_friction_gains;
  // The footprint's corners (object frame, on the floor) and their ties to the floor.
  std::vector<Eigen::Vector3d> corners;
  std::vector<Eigen::Vector2d> footprint;  // the same corners, in the floor plane
  std::vector<FloorFriction> corner_friction;
  Eigen::Vector3d floor_friction_on_object = Eigen::Vector3d::Zero();  // in the last step
  Eigen::Vector3d gravity;
  Eigen::Isometry3d body_in_object;  // Bullet body frame (centre of mass) in the object frame
  std::int64_t ticks = 0;
  PreTickHook pre_tick;
  BulletWorld* owner = nullptr;  // for the hook; refreshed on move

  // Declaration order is destruction order reversed: the world goes first, then what it used.
  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<FloorContact> floor_contact;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btSphereShape> finger_shape;
  std::vector<std::unique_ptr<btRigidBody>> static_bodies;
  std::unique_ptr<btRigidBody> object;
  std::vector<Finger> fingers;
  std::unique_ptr<btDiscreteDynamicsWorld> world;

  Impl(const Scene& scene, const Body& body, const Pose& pose, const WorldSettings& world_settings);
  ~Impl();
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void add_ground(const Scene& scene);
  void add_obstacle(const Obstacle& obstacle);
  void add_object(const Scene& scene, const Body& body, const Pose& pose);
  btRigidBody& add_static_box(const Eigen::Vector3d& half_extents, const Eigen::Isometry3d& pose,
                              double friction, int user_index);
  btRigidBody& add_static_body(std::unique_ptr<btCollisionShape> shape,
                               const Eigen::Isometry3d& pose, double friction, int user_index);
  static std::unique_ptr<btConvexHullShape> hull_shape(const std::vector<Eigen::Vector3d>& points,
                                                       double margin);
  void add_floor_friction(const Body& body, const WorldSettings& world_settings);
  void place_finger_body(Finger& finger, FingerBodyMode mode);
  Finger& finger_at(int index);
  const Finger& finger_at(int index) const;
  ObjectState object_state() const;
  FingerTouch touch(int finger) const;
  void apply_finger_friction(const ObjectState& state);
  std::vector<double> corner_normal_forces(const ObjectState& state) const;
  void apply_floor_friction(const ObjectState& state);

  static void pre_tick_trampoline(btDynamicsWorld* world, btScalar dt) {
    auto* impl = static_cast<Impl*>(world->getWorldUserInfo());
    if (impl->pre_tick) impl->pre_tick(*impl->owner, dt);
    const ObjectState state = impl->object_state();
    impl->apply_finger_friction(state);
    impl->apply_floor_friction(state);
  }
};

}  // namespace graspless::sim
