// What the contacts of the object carry, read from Bullet's manifolds, and the fingertip and floor
// friction applied from them before each step.
#include <vector>

#include "bullet_world_impl.hpp"

namespace graspless::sim {
namespace {

bool is_environment(int user_index) {
  return user_index == kEnvironmentIndex || user_index == kGroundIndex;
}

// Force that one manifold's points exerted on the object during the last step. Bullet applies the
// normal and friction impulses to body 0 along +normal and +friction direction, to body 1 opposite.
void accumulate_manifold(const btPersistentManifold& manifold, bool object_is_body0, double dt,
                         EnvironmentContact& contact) {
  const double sign = object_is_body0 ? 1.0 : -1.0;
  for (int i = 0; i < manifold.getNumContacts(); ++i) {
    const btManifoldPoint& point = manifold.getContactPoint(i);
    const Eigen::Vector3d normal = to_eigen(point.m_normalWorldOnB);
    const Eigen::Vector3d friction =
        (point.m_appliedImpulseLateral1 * to_eigen(point.m_lateralFrictionDir1) +
         point.m_appliedImpulseLateral2 * to_eigen(point.m_lateralFrictionDir2)) /
        dt;
    contact.points += 1;
    contact.normal_force += point.getAppliedImpulse() / dt;
    contact.force_on_object += sign * (point.getAppliedImpulse() / dt * normal + friction);
  }
}

}  // namespace

BulletWorld::Impl::FingerTouch BulletWorld::Impl::touch(int finger) const {
  FingerTouch touch;
  const double dt = settings.time_step;
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold& manifold = *dispatcher->getManifoldByIndexInternal(m);
    const int index0 = manifold.getBody0()->getUserIndex();
    const int index1 = manifold.getBody1()->getUserIndex();
    const bool object_is_body0 = index0 == kObjectIndex && index1 == finger;
    const bool object_is_body1 = index1 == kObjectIndex && index0 == finger;
    if (!object_is_body0 && !object_is_body1) continue;
    // Bullet's normal on body 1 points towards body 0.
    const double outward = object_is_body1 ? 1.0 : -1.0;
    for (int i = 0; i < manifold.getNumContacts(); ++i) {
      const btManifoldPoint& point = manifold.getContactPoint(i);
      const Eigen::Vector3d normal = to_eigen(point.m_normalWorldOnB);
      touch.points += 1;
      touch.min_distance = std::min(touch.min_distance, double(point.getDistance()));
      touch.normal_force += point.getAppliedImpulse() / dt;
      touch.normal_on_object -= outward * point.getAppliedImpulse() / dt * normal;
      touch.outward_normal += outward * normal;
    }
  }
  if (touch.points > 0) touch.outward_normal.normalize();
  return touch;
}

// Friction of every touching fingertip for the coming step, from the contacts of the last one.
void BulletWorld::Impl::apply_finger_friction(const ObjectState& state) {
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    Finger& finger = fingers[i];
    finger.friction_on_object.setZero();
    const FingerTouch contact =
        finger.mode == FingerBodyMode::kGhost ? FingerTouch{} : touch(static_cast<int>(i));
    if (contact.points == 0) {
      finger.friction.release();
      continue;
    }
    FingertipContact tip;
    tip.normal = contact.outward_normal;
    tip.finger_center = to_eigen(finger.body->getWorldTransform().getOrigin());
    tip.finger_velocity = to_eigen(finger.body->getLinearVelocity());
    tip.radius = finger_radius;
    tip.normal_force = contact.normal_force;
    const Eigen::Vector3d force = finger.friction.force(tip, state);
    const Eigen::Vector3d at = tip.finger_center - finger_radius * tip.normal;
    object->applyForce(to_bt(force), to_bt(Eigen::Vector3d(at - state.center_of_mass)));
    if (finger.mode == FingerBodyMode::kDynamic) finger.body->applyCentralForce(to_bt(-force));
    finger.friction_on_object = force;
  }
}

// What each footprint corner pressed on the floor with in the last step: each contact point of
// the object on the ground is shared among the corners with its resultant and moments kept.
std::vector<double> BulletWorld::Impl::corner_normal_forces(const ObjectState& state) const {
  std::vector<double> forces(corners.size(), 0.0);
  const Eigen::Isometry3d world_to_object = state.object_to_world.inverse();
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold& manifold = *dispatcher->getManifoldByIndexInternal(m);
    const int index0 = manifold.getBody0()->getUserIndex();
    const int index1 = manifold.getBody1()->getUserIndex();
    const bool object_is_body0 = index0 == kObjectIndex && index1 == kGroundIndex;
    if (!object_is_body0 && !(index1 == kObjectIndex && index0 == kGroundIndex)) continue;
    for (int i = 0; i < manifold.getNumContacts(); ++i) {
      const btManifoldPoint& point = manifold.getContactPoint(i);
      const Eigen::Vector3d on_object =
          world_to_object *
          to_eigen(object_is_body0 ? point.getPositionWorldOnA() : point.getPositionWorldOnB());
      add_to_footprint_vertices(footprint, on_object.head<2>(),
                                point.getAppliedImpulse() / settings.time_step, forces);
    }
  }
  return forces;
}

// Friction of every footprint corner on the floor for the coming step.
void BulletWorld::Impl::apply_floor_friction(const ObjectState& state) {
  const std::vector<double> pressing = corner_normal_forces(state);
  floor_friction_on_object.setZero();
  for (std::size_t c = 0; c < corners.size(); ++c) {
    if (pressing[c] <= 0.0) {
      corner_friction[c].release();
      continue;
    }
    const Eigen::Vector3d corner = state.object_to_world * corners[c];
    const Eigen::Vector3d force =
        corner_friction[c].force(corner, state.point_velocity(corner), pressing[c]);
    object->applyForce(to_bt(force), to_bt(Eigen::Vector3d(corner - state.center_of_mass)));
    floor_friction_on_object += force;
  }
}

FingerContact BulletWorld::finger_contact(int finger) const {
  const Impl::Finger& f = impl_->finger_at(finger);
  FingerContact contact;
  if (f.mode == FingerBodyMode::kGhost) return contact;
  const Impl::FingerTouch touch = impl_->touch(finger);
  contact.points = touch.points;
  contact.min_distance = touch.min_distance;
  contact.normal_force = touch.normal_force;
  contact.force_on_object = touch.normal_on_object + f.friction_on_object;
  contact.tangential_force = f.friction_on_object.norm();
  contact.friction_on_object = f.friction_on_object;
  return contact;
}

EnvironmentContact BulletWorld::environment_contact() const {
  EnvironmentContact contact;
  btCollisionDispatcher& dispatcher = *impl_->dispatcher;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold& manifold = *dispatcher.getManifoldByIndexInternal(m);
    const int index0 = manifold.getBody0()->getUserIndex();
    const int index1 = manifold.getBody1()->getUserIndex();
    const bool object_is_body0 = index0 == kObjectIndex && is_environment(index1);
    const bool object_is_body1 = index1 == kObjectIndex && is_environment(index0);
    if (!object_is_body0 && !object_is_body1) continue;
    accumulate_manifold(manifold, object_is_body0, impl_->settings.time_step, contact);
  }
  contact.force_on_object += impl_->floor_friction_on_object;
  contact.vertex_loads = impl_->corner_normal_forces(object_state());
  return contact;
}

}  // namespace graspless::sim
