#include "contact_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace graspless::mechanics {
namespace {

std::array<Wrench, kCornerAxes> disturbance_axes(double ell) {
  std::array<Wrench, kCornerAxes> axes{};
  for (Wrench& axis : axes) axis = Wrench::Zero();
  axes[0][0] = 1.0;
  axes[1][1] = 1.0;
  axes[2][2] = 1.0;
  axes[3][5] = ell;
  return axes;
}

std::array<Wrench, kCorners> disturbance_corners(const std::array<Wrench, kCornerAxes>& axes) {
  std::array<Wrench, kCorners> corners{};
  for (int k = 0; k < kCorners; ++k) {
    Wrench d = Wrench::Zero();
    for (int i = 0; i < kCornerAxes; ++i) {
      const Wrench& axis = axes[static_cast<std::size_t>(i)];
      d += (k >> i) & 1 ? axis : Wrench(-axis);
    }
    corners[static_cast<std::size_t>(k)] = d;
  }
  return corners;
}

Wrench unit_wrench(const Eigen::Vector3d& lever, const Eigen::Vector3d& force) {
  Wrench w;
  w.head<3>() = force;
  w.tail<3>() = lever.cross(force);
  return w;
}

// Distance from the centroid (the origin) to the nearest edge of a convex counter-clockwise
// polygon.
double inradius(const std::vector<Eigen::Vector2d>& polygon) {
  double radius = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d edge = polygon[(i + 1) % polygon.size()] - a;
    radius = std::min(radius, std::abs(edge.x() * a.y() - edge.y() * a.x()) / edge.norm());
  }
  return radius;
}

}  // namespace

void merge_force_ranges(ForceRange& into, const ForceRange& range) {
  into.equilibrium = into.equilibrium && range.equilibrium;
  into.margin = std::min(into.margin, range.margin);
  if (range.support) into.support = std::min(into.support.value_or(kZCap), *range.support);
  if (!into.equilibrium) {
    into.lowest.clear();
    into.highest.clear();
    return;
  }
  for (std::size_t i = 0; i < into.lowest.size(); ++i) {
    into.lowest[i] = std::min(into.lowest[i], range.lowest[i]);
    into.highest[i] = std::max(into.highest[i], range.highest[i]);
  }
}

void merge_force_ranges(std::optional<ForceRange>& into, const ForceRange& range) {
  if (into) {
    merge_force_ranges(*into, range);
  } else {
    into = range;
  }
}

ContactModel::ContactModel(const Scene& scene, const Body& body)
    : body_(&body),
      max_normal_force_(scene.fingers.max_normal_force),
      mu_floor_(scene.friction.object_floor),
      mu_finger_(scene.friction.object_finger),
      weight_(scene.object.mass * scene.gravity),
      z_min_(scene.planner.step_z_min()),
      rules_(scene.planner.rules),
      footprint_inradius_(inradius(body.footprint())),
      ell_(body.footprint_radius()),
      corner_axes_(disturbance_axes(body.footprint_radius())),
      corners_(disturbance_corners(corner_axes_)) {
  for (int l = 0; l < scene.friction.cone_edges; ++l) {
    const double phi = 2 * kPi * l / scene.friction.cone_edges;
    cone_cos_.push_back(std::cos(phi));
    cone_sin_.push_back(std::sin(phi));
  }
}

Wrench ContactModel::load() const {
  Wrench b = Wrench::Zero();
  b[2] = weight_;
  return b;
}

void ContactModel::build_generators(const Pose& pose, const Eigen::Vector3d& step,
                                    std::span<const FingerLocation> fingers,
                                    std::vector<Generator>& out, FingerFriction friction) const {
  build_floor_generators(pose, step, out);
  append_finger_generators(fingers, out, friction);
}

void ContactModel::build_floor_generators(const Pose& pose, const Eigen::Vector3d& step,
                                          std::vector<Generator>& out) const {
  build_floor_generators(WorldToObject(pose), step, out);
}

void ContactModel::build_floor_generators(const WorldToObject& to_object,
                                          const Eigen::Vector3d& step,
                                          std::vector<Generator>& out) const {
  out.clear();
  const Eigen::Vector3d com = body_->center_of_mass();
  const Eigen::Vector2d translation = to_object(step.head<2>());
  const double scale = translation.norm() + std::abs(step.z()) * ell_;
  const auto& footprint = body_->footprint();
  for (std::size_t j = 0; j < footprint.size(); ++j) {
    const Eigen::Vector2d& vertex = footprint[j];
    const int index = static_cast<int>(j);
    const Eigen::Vector3d lever = Eigen::Vector3d(vertex.x(), vertex.y(), 0.0) - com;
    const Eigen::Vector2d velocity =
        translation + step.z() * Eigen::Vector2d(-vertex.y(), vertex.x());
    const double speed = velocity.norm();
    if (speed > 1e-9 * scale && speed > 0.0) {
      const Eigen::Vector2d along = velocity / speed;
      out.push_back(
          {unit_wrench(lever, {-mu_floor_ * along.x(), -mu_floor_ * along.y(), 1.0}), -1, index});
      continue;
    }
    // The rotation centre sits on this vertex: static friction anywhere in its cone.
    for (std::size_t l = 0; l < cone_cos_.size(); ++l) {
      out.push_back({unit_wrench(lever, {mu_floor_ * cone_cos_[l], mu_floor_ * cone_sin_[l], 1.0}),
                     -1, index});
    }
  }
}

void ContactModel::append_finger_generators(std::span<const FingerLocation> fingers,
                                            std::vector<Generator>& out,
                                            FingerFriction friction) const {
  const Eigen::Vector3d com = body_->center_of_mass();
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    const Face& face = body_->face(fingers[i].face);
    const Eigen::Vector3d lever = body_->location_point(fingers[i]) - com;
    const bool horizontal = friction != FingerFriction::kCone;
    if (friction == FingerFriction::kHorizontalWithoutPressingFriction && on_top_face(fingers[i])) {
      out.push_back({unit_wrench(lever, -face.normal), static_cast<int>(i)});
      continue;
    }
    if (horizontal && !on_top_face(fingers[i])) {
      const double mu = friction == FingerFriction::kHorizontalWithoutPressingFriction
                            ? mu_finger_ * rules_.drag_friction_fraction
                            : mu_finger_;
      // Side faces have t1 horizontal and t2 = +z.
      for (const double sign : {1.0, -1.0}) {
        const Eigen::Vector3d force = -face.normal + sign * mu * face.t1;
        out.push_back({unit_wrench(lever, force), static_cast<int>(i)});
      }
      continue;
    }
    for (std::size_t l = 0; l < cone_cos_.size(); ++l) {
      const Eigen::Vector3d force =
          -face.normal + mu_finger_ * (cone_cos_[l] * face.t1 + cone_sin_[l] * face.t2);
      out.push_back({unit_wrench(lever, force), static_cast<int>(i)});
    }
  }
}

ContactModel::StrayedSteps ContactModel::strayed_steps(const Eigen::Vector3d& step) const {
  StrayedSteps steps;
  const double tolerance = rules_.direction_tolerance_deg * kPi / 180.0;
  if (tolerance <= 0.0) return steps;
  const double m = std::tan(tolerance) * (step.head<2>().norm() + std::abs(step.z()) * ell_);
  if (m <= 0.0) return steps;
  const auto add = [&](const Eigen::Vector3d& strayed) {
    steps.steps[static_cast<std::size_t>(steps.count++)] = strayed;
  };
  for (const double sign : {1.0, -1.0}) {
    add(step + Eigen::Vector3d(sign * m, 0.0, 0.0));
    add(step + Eigen::Vector3d(0.0, sign * m, 0.0));
    add(step + Eigen::Vector3d(0.0, 0.0, sign * m / ell_));
  }
  return steps;
}

bool ContactModel::on_top_face(const FingerLocation& finger) const {
  return presses_from_above(body_->face(finger.face));
}

// the model's pinch: inward normals that oppose.
bool ContactModel::opposed(const FingerLocation& a, const FingerLocation& b) const {
  return faces_pinch(body_->face(a.face), body_->face(b.face));
}

// Finger j holds the pinch along its face's horizontal normal |h_j|; what it must supply is the
// command's horizontal part, the floor friction and the disturbance. The floor carries the
// weight plus the downward parts of both fingers' forces (faces that lean back, n_z > 0, press
// the object down), so the floor friction grows with the command:
//   N_j (|h_j| - mu n_zj) <= c (|h_i| + mu n_zi) + mu m g + z_min, with N_j <= Nmax.
// For vertical faces this is c <= Nmax - (mu m g + z_min).
double ContactModel::opposed_force_ceiling(const FingerLocation& commanded,
                                           const FingerLocation& holding) const {
  const Eigen::Vector3d& n_i = body_->face(commanded.face).normal;
  const Eigen::Vector3d& n_j = body_->face(holding.face).normal;
  const double holding_reach = n_j.head<2>().norm() - mu_floor_ * std::max(0.0, n_j.z());
  const double command_load = n_i.head<2>().norm() + mu_floor_ * std::max(0.0, n_i.z());
  const double room = max_normal_force_ * holding_reach - (mu_floor_ * weight_ + z_min_);
  return std::max(0.0, room) / command_load;
}

std::vector<double> ContactModel::planning_command_ceilings(
    std::span<const FingerLocation> fingers) const {
  std::vector<double> ceilings(fingers.size(), max_normal_force_);
  if (!rules_.pinch_ceilings) return ceilings;
  // A finger opposed by several carries all their commands at once: each gets its share.
  std::vector<int> opposed_by(fingers.size(), 0);
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    for (std::size_t j = 0; j < fingers.size(); ++j) {
      if (j != i && opposed(fingers[i], fingers[j])) ++opposed_by[j];
    }
  }
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    const double height = body_->location_point(fingers[i]).z();
    for (std::size_t j = 0; j < fingers.size(); ++j) {
      if (j == i || !opposed(fingers[i], fingers[j])) continue;
      double ceiling = opposed_force_ceiling(fingers[i], fingers[j]) / opposed_by[j];
      const double height_difference = std::abs(height - body_->location_point(fingers[j]).z());
      if (height_difference * ceiling > weight_ * footprint_inradius_) {
        ceiling = weight_ * footprint_inradius_ / height_difference;
      }
      ceilings[i] = std::min(ceilings[i], ceiling);
    }
  }
  return ceilings;
}

bool ContactModel::planning_controls_admissible(std::span<const FingerLocation> fingers,
                                                std::span<const FingerControl> controls) const {
  return planning_controls_admissible(fingers, controls, planning_command_ceilings(fingers));
}

bool ContactModel::planning_controls_admissible(std::span<const FingerLocation> fingers,
                                                std::span<const FingerControl> controls,
                                                std::span<const double> ceilings) const {
  std::vector<ControlMode> modes;
  for (const auto& control : controls) modes.push_back(control.mode);
  if (!modes_admissible(fingers, modes)) return false;
  for (std::size_t i = 0; i < controls.size(); ++i) {
    if (modes[i] == ControlMode::kForce && controls[i].normal_force > ceilings[i]) return false;
  }
  return true;
}

std::vector<std::vector<ControlMode>> ContactModel::admissible_modes(
    std::span<const FingerLocation> fingers) const {
  const std::size_t n = fingers.size();
  std::vector<std::vector<ControlMode>> assignments;
  // Fingers whose mode the rules leave open: those in a pinch that are not on a top face.
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < n; ++i) {
    if (on_top_face(fingers[i])) continue;
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i && opposed(fingers[i], fingers[j])) {
        open.push_back(i);
        break;
      }
    }
  }
  for (std::uint32_t bits = 0; bits < (1u << open.size()); ++bits) {
    std::vector<ControlMode> modes(n, ControlMode::kPosition);
    for (std::size_t i = 0; i < n; ++i) {
      if (on_top_face(fingers[i])) modes[i] = ControlMode::kForce;
    }
    for (std::size_t b = 0; b < open.size(); ++b) {
      if (bits & (1u << b)) modes[open[b]] = ControlMode::kForce;
    }
    if (modes_admissible(fingers, modes)) assignments.push_back(std::move(modes));
  }
  return assignments;
}

bool ContactModel::modes_admissible(std::span<const FingerLocation> fingers,
                                    std::span<const ControlMode> modes) const {
  const std::size_t n = fingers.size();
  if (modes.size() != n) return false;
  std::vector<bool> in_pinch(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (on_top_face(fingers[i]) && modes[i] != ControlMode::kForce) return false;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!opposed(fingers[i], fingers[j])) continue;
      in_pinch[i] = in_pinch[j] = true;
      if (modes[i] == ControlMode::kPosition && modes[j] == ControlMode::kPosition) return false;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!on_top_face(fingers[i]) && !in_pinch[i] && modes[i] != ControlMode::kPosition) {
      return false;
    }
  }
  return true;
}

}  // namespace graspless::mechanics
