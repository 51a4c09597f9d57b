#include "graspless/sim/bullet_world.hpp"

#include <btBulletDynamicsCommon.h>

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "bullet_world_impl.hpp"
#include "contact_friction.hpp"
#include "graspless/model/obstacle.hpp"
#include "object_geometry.hpp"

namespace graspless::sim {

BulletWorld::Impl::Impl(const Scene& scene, const Body& body, const Pose& pose,
                        const WorldSettings& world_settings)
    : settings(world_settings),
      finger_radius(scene.fingers.radius),
      object_floor_friction(scene.friction.object_floor),
      object_finger_friction(scene.friction.object_finger),
      gravity(0.0, 0.0, -scene.gravity) {
  if (!(settings.time_step > 0.0) || settings.solver_iterations < 1 ||
      !(settings.finger_mass > 0.0) || !(settings.contact_friction_bandwidth > 0.0) ||
      !(settings.contact_friction_damping_ratio >= 0.0)) {
    throw std::invalid_argument(
        "BulletWorld: time step, finger mass and contact friction bandwidth must be positive");
  }
  // A box turning about a point of a side face weighs about a quarter of its mass there.
  finger_friction_gains =
      friction_gains(std::min(settings.finger_mass, body.mass() / 4),
                     settings.contact_friction_bandwidth, settings.contact_friction_damping_ratio);
  add_floor_friction(body, settings);
  configuration = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher = std::make_unique<btCollisionDispatcher>(configuration.get());
  floor_contact = std::make_unique<FloorContact>(*dispatcher, *configuration, kGroundIndex);
  broadphase = std::make_unique<btDbvtBroadphase>();
  solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  world = std::make_unique<btDiscreteDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                    solver.get(), configuration.get());
  world->setGravity(to_bt(gravity));
  world->setForceUpdateAllAabbs(false);
  btContactSolverInfo& info = world->getSolverInfo();
  info.m_numIterations = settings.solver_iterations;
  info.m_restitution = 0.0;
  // The user-info pointer carries the hook's context, so no global callback state is involved.
  world->setInternalTickCallback(&Impl::pre_tick_trampoline, this, true);

  finger_shape = std::make_unique<btSphereShape>(finger_radius);
  add_ground(scene);
  for (const Obstacle& obstacle : scene.obstacles) add_obstacle(obstacle);
  add_object(scene, body, pose);
}

BulletWorld::Impl::~Impl() {
  // Bodies must leave the world before it, and the world must go before its parts.
  for (Finger& finger : fingers) world->removeRigidBody(finger.body.get());
  world->removeRigidBody(object.get());
  for (auto& body : static_bodies) world->removeRigidBody(body.get());
  world.reset();
}

void BulletWorld::Impl::add_floor_friction(const Body& body, const WorldSettings& world_settings) {
  const double share = body.mass() / static_cast<double>(body.footprint().size());
  const FrictionGains gains = friction_gains(share, world_settings.contact_friction_bandwidth,
                                             world_settings.contact_friction_damping_ratio);
  footprint = body.footprint();
  for (const Eigen::Vector2d& corner : footprint) {
    corners.emplace_back(corner.x(), corner.y(), 0.0);
    corner_friction.emplace_back(gains, object_floor_friction);
  }
}

btRigidBody& BulletWorld::Impl::add_static_box(const Eigen::Vector3d& half_extents,
                                               const Eigen::Isometry3d& pose, double friction,
                                               int user_index) {
  auto shape = std::make_unique<btBoxShape>(to_bt(half_extents));
  shape->initializePolyhedralFeatures();  // see add_object()
  return add_static_body(std::move(shape), pose, friction, user_index);
}

btRigidBody& BulletWorld::Impl::add_static_body(std::unique_ptr<btCollisionShape> shape,
                                                const Eigen::Isometry3d& pose, double friction,
                                                int user_index) {
  btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape.get(), btVector3(0, 0, 0));
  info.m_startWorldTransform = to_bt(pose);
  auto body = std::make_unique<btRigidBody>(info);
  // Pair friction is the product of the two coefficients and the object's is 1.
  configure_surface(*body, friction);
  // Asleep, a static body keeps the bounding box it was added with: the world recomputes only
  // those of the moving bodies each step (setForceUpdateAllAabbs(false)), which among a
  // thousand obstacles is most of a step's time. Its contacts with a moving body still count.
  body->forceActivationState(ISLAND_SLEEPING);
  body->setUserIndex(user_index);
  world->addRigidBody(body.get(), kEnvironmentGroup, kEnvironmentMask);
  shapes.push_back(std::move(shape));
  static_bodies.push_back(std::move(body));
  return *static_bodies.back();
}

void BulletWorld::Impl::add_ground(const Scene& scene) {
  // A box rather than a plane: box-box contact gives a box object all four corner points at
  // once, and a hull object's vertices meet its top face in FloorContact.
  const double pad = std::max(scene.field.x(), scene.field.y()) + 10.0;
  const double half_thickness = 5.0;
  const Eigen::Vector3d half(scene.field.x() / 2 + pad, scene.field.y() / 2 + pad, half_thickness);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(scene.field.x() / 2, scene.field.y() / 2, -half_thickness);
  // The floor's friction is FloorFriction's, not Bullet's.
  add_static_box(half, pose, 0.0, kGroundIndex);
}

std::unique_ptr<btConvexHullShape> BulletWorld::Impl::hull_shape(
    const std::vector<Eigen::Vector3d>& points, double margin) {
  auto hull = std::make_unique<btConvexHullShape>();
  for (const Eigen::Vector3d& p : points) hull->addPoint(to_bt(p), false);
  hull->recalcLocalAabb();
  // The hull was shrunk by the margin that Bullet adds back around it, so faces are exact.
  hull->setMargin(margin);
  // Face clipping against obstacles once the cores overlap; the floor has its own exact
  // contact (FloorContact).
  hull->initializePolyhedralFeatures();
  return hull;
}

void BulletWorld::Impl::add_obstacle(const Obstacle& obstacle) {
  if (obstacle.is_polyhedron()) {
    const ShrunkHull shrunk = shrunk_hull(obstacle_hull(obstacle));
    add_static_body(hull_shape(shrunk.points, shrunk.margin), obstacle_frame(obstacle),
                    object_floor_friction, kEnvironmentIndex);
    return;
  }
  add_static_box(obstacle.size / 2, box_obstacle_pose(obstacle), object_floor_friction,
                 kEnvironmentIndex);
}

void BulletWorld::Impl::add_object(const Scene& scene, const Body& body, const Pose& pose) {
  const ObjectGeometry geometry = object_geometry(scene.object, body);
  body_in_object = geometry.body_in_object;
  std::unique_ptr<btCollisionShape> shape;
  if (scene.object.shape == ShapeKind::kBox) {
    // btBoxShape keeps its margin inside the half extents: faces are exact, edges slightly round.
    shape = std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(scene.object.size / 2)));
  } else {
    shape = hull_shape(geometry.hull_points_in_body, geometry.hull_margin);
  }
  btRigidBody::btRigidBodyConstructionInfo info(body.mass(), nullptr, shape.get(),
                                                to_bt(geometry.principal_inertia));
  info.m_startWorldTransform = to_bt(Eigen::Isometry3d(pose_transform(pose) * body_in_object));
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  object = std::make_unique<btRigidBody>(info);
  configure_surface(*object, 1.0);
  object->setUserIndex(kObjectIndex);
  world->addRigidBody(object.get(), kObjectGroup, kObjectMask);
  shapes.push_back(std::move(shape));
}

BulletWorld::Impl::Finger& BulletWorld::Impl::finger_at(int index) {
  if (index < 0 || index >= static_cast<int>(fingers.size())) {
    throw std::out_of_range("BulletWorld: no finger with this index");
  }
  return fingers[static_cast<std::size_t>(index)];
}

const BulletWorld::Impl::Finger& BulletWorld::Impl::finger_at(int index) const {
  if (index < 0 || index >= static_cast<int>(fingers.size())) {
    throw std::out_of_range("BulletWorld: no finger with this index");
  }
  return fingers[static_cast<std::size_t>(index)];
}

// Bullet fixes a body's kind and collision filter when it enters the world, so switching takes it
// out and puts it back in. The velocity restarts at zero and the kinematic history at the current
// transform, so the switch itself imparts no motion.
void BulletWorld::Impl::place_finger_body(Finger& finger, FingerBodyMode mode) {
  btRigidBody& body = *finger.body;
  if (body.getBroadphaseHandle() != nullptr) world->removeRigidBody(&body);
  // setMassProps sets or clears CF_STATIC_OBJECT, so the kinematic flag is adjusted after it.
  if (mode == FingerBodyMode::kDynamic) {
    const double mass = settings.finger_mass;
    btVector3 inertia(0, 0, 0);
    finger_shape->calculateLocalInertia(mass, inertia);
    body.setMassProps(mass, inertia);
    body.setCollisionFlags(body.getCollisionFlags() & ~btCollisionObject::CF_KINEMATIC_OBJECT);
  } else {
    body.setMassProps(0.0, btVector3(0, 0, 0));
    body.setCollisionFlags(body.getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  }
  body.updateInertiaTensor();
  body.setLinearVelocity(btVector3(0, 0, 0));
  body.setAngularVelocity(btVector3(0, 0, 0));
  body.setInterpolationWorldTransform(body.getWorldTransform());
  body.setInterpolationLinearVelocity(btVector3(0, 0, 0));
  body.setInterpolationAngularVelocity(btVector3(0, 0, 0));
  body.clearForces();
  const int mask = mode == FingerBodyMode::kGhost ? 0 : kFingerMask;
  world->addRigidBody(&body, kFingerGroup, mask);
  body.setActivationState(DISABLE_DEACTIVATION);
  finger.mode = mode;
}

BulletWorld::BulletWorld(const Scene& scene, const Body& body, const Pose& object_pose,
                         const WorldSettings& settings)
    : impl_(std::make_unique<Impl>(scene, body, object_pose, settings)) {
  impl_->owner = this;
}

BulletWorld::~BulletWorld() = default;

BulletWorld::BulletWorld(BulletWorld&& other) noexcept : impl_(std::move(other.impl_)) {
  if (impl_) impl_->owner = this;
}

BulletWorld& BulletWorld::operator=(BulletWorld&& other) noexcept {
  impl_ = std::move(other.impl_);
  if (impl_) impl_->owner = this;
  return *this;
}

int BulletWorld::add_finger(const Eigen::Vector3d& center, FingerBodyMode mode) {
  btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, impl_->finger_shape.get(),
                                                btVector3(0, 0, 0));
  info.m_startWorldTransform = btTransform(btQuaternion::getIdentity(), to_bt(center));
  Impl::Finger finger{std::make_unique<btRigidBody>(info), FingerBodyMode::kGhost,
                      FingerFriction(impl_->finger_friction_gains, impl_->object_finger_friction)};
  // A fingertip does not roll: it is a point contact that sticks or slides.
  finger.body->setAngularFactor(0.0);
  // Bullet adds no friction of its own here (the pair's product is 0): FingerFriction is it.
  configure_surface(*finger.body, 0.0);
  const int index = static_cast<int>(impl_->fingers.size());
  finger.body->setUserIndex(index);
  impl_->fingers.push_back(std::move(finger));
  impl_->place_finger_body(impl_->fingers.back(), mode);
  return index;
}

int BulletWorld::finger_count() const { return static_cast<int>(impl_->fingers.size()); }

FingerBodyMode BulletWorld::finger_mode(int finger) const { return impl_->finger_at(finger).mode; }

void BulletWorld::set_finger_mode(int finger, FingerBodyMode mode) {
  Impl::Finger& f = impl_->finger_at(finger);
  if (f.mode != mode) impl_->place_finger_body(f, mode);
}

void BulletWorld::set_finger_center(int finger, const Eigen::Vector3d& center) {
  Impl::Finger& f = impl_->finger_at(finger);
  btTransform transform = f.body->getWorldTransform();
  transform.setOrigin(to_bt(center));
  f.body->setWorldTransform(transform);
  if (f.mode == FingerBodyMode::kDynamic) {
    f.body->setInterpolationWorldTransform(transform);
    f.body->setLinearVelocity(btVector3(0, 0, 0));
  }
}

void BulletWorld::apply_finger_force(int finger, const Eigen::Vector3d& force) {
  Impl::Finger& f = impl_->finger_at(finger);
  assert(f.mode == FingerBodyMode::kDynamic);
  f.body->applyCentralForce(to_bt(force));
}

void BulletWorld::set_pre_tick_hook(PreTickHook hook) { impl_->pre_tick = std::move(hook); }

void BulletWorld::step() {
  const double dt = impl_->settings.time_step;
  const int substeps = impl_->world->stepSimulation(dt, 1, dt);
  // With timeStep == fixedTimeStep Bullet's internal clock returns to exactly zero each call.
  assert(substeps == 1);
  (void)substeps;
  ++impl_->ticks;
}

double BulletWorld::time_step() const { return impl_->settings.time_step; }
double BulletWorld::time() const {
  return static_cast<double>(impl_->ticks) * impl_->settings.time_step;
}
std::int64_t BulletWorld::ticks() const { return impl_->ticks; }
double BulletWorld::finger_mass() const { return impl_->settings.finger_mass; }
double BulletWorld::finger_radius() const { return impl_->finger_radius; }
Eigen::Vector3d BulletWorld::gravity() const { return impl_->gravity; }

ObjectState BulletWorld::Impl::object_state() const {
  ObjectState state;
  // The world transform is the one the solver just produced; the motion state would lag a step.
  const Eigen::Isometry3d body_to_world = to_eigen(object->getWorldTransform());
  state.object_to_world = body_to_world * body_in_object.inverse();
  state.center_of_mass = body_to_world.translation();
  state.linear_velocity = to_eigen(object->getLinearVelocity());
  state.angular_velocity = to_eigen(object->getAngularVelocity());
  return state;
}

ObjectState BulletWorld::object_state() const { return impl_->object_state(); }

FingerState BulletWorld::finger_state(int finger) const {
  const btRigidBody& body = *impl_->finger_at(finger).body;
  return {to_eigen(body.getWorldTransform().getOrigin()), to_eigen(body.getLinearVelocity())};
}

}  // namespace graspless::sim
