#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "graspless/model/body.hpp"
#include "graspless/model/pose.hpp"
#include "graspless/model/scene.hpp"

namespace graspless::sim {

// How a finger sphere takes part in the simulation.
enum class FingerBodyMode {
  kKinematic,  // moved along a prescribed path, pushes the object with infinite mass
  kDynamic,    // a light rigid sphere driven by forces (the hybrid force controller)
  kGhost,      // kinematic and touching nothing (lifted off, travelling or parked)
};

struct ObjectState {
  Eigen::Isometry3d object_to_world =
      Eigen::Isometry3d::Identity();                          // the object frame of the project
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();   // world
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();  // of the centre of mass
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();

  // Velocity of the object's material point that is at `world_point` now.
  Eigen::Vector3d point_velocity(const Eigen::Vector3d& world_point) const {
    return linear_velocity + angular_velocity.cross(world_point - center_of_mass);
  }
};

struct FingerState {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

// Contact between one finger and the object, as the solver resolved it in the last step.
struct FingerContact {
  int points = 0;               // manifold points (including speculative ones)
  double min_distance = 1e300;  // signed, negative when penetrating
  double normal_force = 0.0;    // sum of the normal impulses / dt
  Eigen::Vector3d force_on_object = Eigen::Vector3d::Zero();     // normal and friction, world frame
  double tangential_force = 0.0;                                 // magnitude of the friction part
  Eigen::Vector3d friction_on_object = Eigen::Vector3d::Zero();  // the friction part itself
};

// Object against floor and obstacles, summed, as resolved in the last step.
struct EnvironmentContact {
  int points = 0;
  double normal_force = 0.0;
  // The floor's normal force on each footprint vertex (Body::footprint order): every ground
  // contact point counts for the vertex nearest to it.
  std::vector<double> vertex_loads;
  Eigen::Vector3d force_on_object = Eigen::Vector3d::Zero();
};

struct WorldSettings {
  double time_step = 1e-3;
  int solver_iterations = 100;
  double finger_mass = 0.1;  // mass of a dynamic (force-controlled) finger sphere
  // Tangential compliance of the fingertip and floor contacts (their friction is a stiff spring
  // that slides at mu N; see src/contact_friction.hpp), as a bandwidth on the mass each contact
  // moves: the lighter of the finger sphere and a quarter of the object, or the object's share
  // per footprint corner. With the defaults a reference fingertip deflects 4 thousandths of a unit
  // at its full friction of 35. Bullet's step of 1 ms keeps such springs stable up to some
  // 2000 rad/s.
  double contact_friction_bandwidth = 300.0;  // rad/s
  double contact_friction_damping_ratio = 0.7;
};

// The whole Bullet world of one replay: a static box ground whose top is z = 0, static
// obstacle boxes, the object and the finger spheres, in double precision. Bullet resolves the
// normal contact forces; the friction of the object on the floor (mu_floor) and on the fingertips
// (mu_finger) is a compliant Coulomb contact applied every step (src/contact_friction.hpp), so
// Bullet's own friction is off there. Object-obstacle friction is Bullet's, exact without global
// callbacks: Bullet multiplies the two bodies' coefficients, the object gets 1 and obstacles
// mu_floor. Fingers collide with the object only. Two worlds share no mutable state; a world is
// not thread-safe.
class BulletWorld {
 public:
  // Called once per step before Bullet integrates forces; apply finger forces from here.
  using PreTickHook = std::function<void(BulletWorld& world, double dt)>;

  BulletWorld(const Scene& scene, const Body& body, const Pose& object_pose,
              const WorldSettings& settings = {});
  ~BulletWorld();
  BulletWorld(BulletWorld&&) noexcept;
  BulletWorld& operator=(BulletWorld&&) noexcept;
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  // Adds a finger sphere of the scene's radius; returns its index (0, 1, ...).
  int add_finger(const Eigen::Vector3d& center, FingerBodyMode mode);
  int finger_count() const;
  FingerBodyMode finger_mode(int finger) const;
  void set_finger_mode(int finger, FingerBodyMode mode);

  // Kinematic and ghost fingers: where the centre is at the end of the next step (Bullet derives
  // the velocity from the change). Dynamic fingers are teleported and stopped.
  void set_finger_center(int finger, const Eigen::Vector3d& center);
  // Dynamic fingers only, from inside the pre-tick hook: the force for this step.
  void apply_finger_force(int finger, const Eigen::Vector3d& force);

  void set_pre_tick_hook(PreTickHook hook);
  // One stepSimulation(dt, 1, dt).
  void step();

  double time_step() const;
  double time() const;
  std::int64_t ticks() const;
  double finger_mass() const;
  double finger_radius() const;
  Eigen::Vector3d gravity() const;

  ObjectState object_state() const;
  FingerState finger_state(int finger) const;
  FingerContact finger_contact(int finger) const;
  EnvironmentContact environment_contact() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspless::sim
