#include "graspless/model/mechanics.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

#include "glpk_lp.hpp"

namespace graspless {

const char* to_string(ControlMode mode) {
  return mode == ControlMode::kPosition ? "position" : "force";
}

namespace {

using Wrench = Eigen::Matrix<double, 6, 1>;
constexpr int kWrenchRows = 6;
constexpr int kCorners = 16;

// A contact force generator: a direction at a point, owned by a floor vertex or a finger.
struct Generator {
  Wrench wrench;  // force and moment about the centre of mass of a unit multiplier
  int finger;     // -1 for floor contacts
};

// The disturbance corners (+-1, +-1, +-1, 0, 0, +-ell): forces and yaw moment only.
std::array<Wrench, kCorners> disturbance_corners(double ell) {
  std::array<Wrench, kCorners> corners{};
  for (int k = 0; k < kCorners; ++k) {
    Wrench d = Wrench::Zero();
    d[0] = (k & 1) ? 1.0 : -1.0;
    d[1] = (k & 2) ? 1.0 : -1.0;
    d[2] = (k & 4) ? 1.0 : -1.0;
    d[5] = ((k & 8) ? 1.0 : -1.0) * ell;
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

}  // namespace

struct StabilityEvaluator::Impl {
  const Body* body;
  FingerSpec fingers;
  FrictionSpec friction;
  double weight;  // m g
  double ell;
  std::array<Wrench, kCorners> corners;
  std::vector<double> cone_cos;
  std::vector<double> cone_sin;
  LinearProgram corner_lp;
  LinearProgram coupled_lp;
  std::vector<Generator> generators;  // scratch, rebuilt per query

  Impl(const Scene& scene, const Body& b)
      : body(&b),
        fingers(scene.fingers),
        friction(scene.friction),
        weight(scene.object.mass * scene.gravity),
        ell(b.footprint_radius()),
        corners(disturbance_corners(b.footprint_radius())) {
    for (int l = 0; l < friction.cone_edges; ++l) {
      const double phi = 2 * kPi * l / friction.cone_edges;
      cone_cos.push_back(std::cos(phi));
      cone_sin.push_back(std::sin(phi));
    }
  }

  Wrench load() const {
    Wrench b = Wrench::Zero();
    b[2] = weight;  // the contacts must carry the weight
    return b;
  }

  void build_generators(const Pose& pose, const Eigen::Vector3d& step,
                        std::span<const FingerLocation> locations) {
    generators.clear();
    const Eigen::Vector3d com = body->center_of_mass();
    const Eigen::Vector2d translation = world_to_object_direction(pose, step.head<2>());
    const double scale = translation.norm() + std::abs(step.z()) * ell;
    const double mu = friction.object_floor;
    for (const auto& vertex : body->footprint()) {
      const Eigen::Vector3d lever = Eigen::Vector3d(vertex.x(), vertex.y(), 0.0) - com;
      const Eigen::Vector2d velocity = translation + step.z() * Eigen::Vector2d(-vertex.y(), vertex.x());
      const double speed = velocity.norm();
      if (speed > 1e-9 * scale && speed > 0.0) {
        const Eigen::Vector2d along = velocity / speed;
        generators.push_back({unit_wrench(lever, {-mu * along.x(), -mu * along.y(), 1.0}), -1});
        continue;
      }
      // The rotation centre sits on this vertex: static friction anywhere in its cone.
      for (std::size_t l = 0; l < cone_cos.size(); ++l) {
        generators.push_back(
            {unit_wrench(lever, {mu * cone_cos[l], mu * cone_sin[l], 1.0}), -1});
      }
    }
    const double mu_f = friction.object_finger;
    for (std::size_t i = 0; i < locations.size(); ++i) {
      const Face& face = body->face(locations[i].face);
      const Eigen::Vector3d lever = body->location_point(locations[i]) - com;
      for (std::size_t l = 0; l < cone_cos.size(); ++l) {
        const Eigen::Vector3d force =
            -face.normal + mu_f * (cone_cos[l] * face.t1 + cone_sin[l] * face.t2);
        generators.push_back({unit_wrench(lever, force), static_cast<int>(i)});
      }
    }
  }

  // One corner at a time, commands fixed: columns [r, generators...], rows [6 equilibrium,
  // one normal-force row per finger].
  void load_corner_lp(std::span<const FingerControl> controls) {
    const int finger_count = static_cast<int>(controls.size());
    const int rows = kWrenchRows + finger_count;
    const int columns = 1 + static_cast<int>(generators.size());
    std::vector<LinearProgram::Entry> entries;
    entries.reserve(generators.size() * 7 + 6);
    for (std::size_t g = 0; g < generators.size(); ++g) {
      const int column = 1 + static_cast<int>(g);
      for (int row = 0; row < kWrenchRows; ++row) {
        const double value = generators[g].wrench[row];
        if (value != 0.0) entries.push_back({row, column, value});
      }
      if (generators[g].finger >= 0) {
        entries.push_back({kWrenchRows + generators[g].finger, column, 1.0});
      }
    }
    corner_lp.reset(rows, columns, entries);
    const Wrench b = load();
    for (int row = 0; row < kWrenchRows; ++row) corner_lp.set_row_bounds(row, b[row], b[row]);
    for (int i = 0; i < finger_count; ++i) {
      const FingerControl& control = controls[static_cast<std::size_t>(i)];
      if (control.mode == ControlMode::kForce) {
        corner_lp.set_row_bounds(kWrenchRows + i, control.normal_force, control.normal_force);
      } else {
        corner_lp.set_row_bounds(kWrenchRows + i, 0.0, fingers.max_normal_force);
      }
    }
    corner_lp.set_column_bounds(0, 0.0, kZCap);
    corner_lp.set_objective(0, 1.0);
  }

  void set_corner(const Wrench& d) {
    std::vector<int> rows;
    std::vector<double> values;
    for (int row = 0; row < kWrenchRows; ++row) {
      if (d[row] != 0.0) {
        rows.push_back(row);
        values.push_back(d[row]);
      }
    }
    corner_lp.set_column(0, rows, values);
  }

  // min over corners of the largest r; stops early once a corner falls below `stop_below`.
  double solve_corners(double stop_below) {
    double z = kZCap;
    for (const Wrench& d : corners) {
      set_corner(d);
      const auto status = corner_lp.maximize();
      if (status == LinearProgram::Status::kInfeasible) return kInfeasibleZ;
      if (status != LinearProgram::Status::kOptimal) return kInfeasibleZ;
      // r >= 0 is a column bound; GLPK may report -1e-16 for an optimum at 0.
      z = std::min(z, std::max(0.0, corner_lp.objective_value()));
      if (z < stop_below) break;
    }
    return z;
  }

  // All corners in one LP with the commands of force-controlled fingers shared:
  // columns [r, N_cmd per force finger, (p, q) per force finger when `target` is given,
  // 16 blocks of generators]; rows [16 blocks of (6 equilibrium + one per finger),
  // one distance row per force finger when `target` is given].
  struct CoupledLayout {
    std::vector<int> command_column;  // per finger, -1 for position-controlled
    int distance_columns_begin = 0;
    int blocks_begin = 0;
  };

  CoupledLayout load_coupled_lp(std::span<const ControlMode> modes,
                                std::span<const double> target, double r_min) {
    const int finger_count = static_cast<int>(modes.size());
    CoupledLayout layout;
    int column = 1;
    for (ControlMode mode : modes) {
      layout.command_column.push_back(mode == ControlMode::kForce ? column++ : -1);
    }
    const int force_count = column - 1;
    const bool with_target = !target.empty();
    layout.distance_columns_begin = column;
    if (with_target) column += 2 * force_count;
    layout.blocks_begin = column;
    const int block_columns = static_cast<int>(generators.size());
    const int block_rows = kWrenchRows + finger_count;
    const int rows = kCorners * block_rows + (with_target ? force_count : 0);
    const int columns = column + kCorners * block_columns;

    std::vector<LinearProgram::Entry> entries;
    entries.reserve(static_cast<std::size_t>(kCorners) * (generators.size() * 7 + 8));
    for (int k = 0; k < kCorners; ++k) {
      const int row0 = k * block_rows;
      const int column0 = layout.blocks_begin + k * block_columns;
      for (int row = 0; row < kWrenchRows; ++row) {
        const double d = corners[static_cast<std::size_t>(k)][row];
        if (d != 0.0) entries.push_back({row0 + row, 0, d});
      }
      for (int g = 0; g < block_columns; ++g) {
        const Generator& generator = generators[static_cast<std::size_t>(g)];
        for (int row = 0; row < kWrenchRows; ++row) {
          const double value = generator.wrench[row];
          if (value != 0.0) entries.push_back({row0 + row, column0 + g, value});
        }
        if (generator.finger >= 0) {
          entries.push_back({row0 + kWrenchRows + generator.finger, column0 + g, 1.0});
        }
      }
      for (int i = 0; i < finger_count; ++i) {
        const int command = layout.command_column[static_cast<std::size_t>(i)];
        if (command >= 0) entries.push_back({row0 + kWrenchRows + i, command, -1.0});
      }
    }
    if (with_target) {
      int f = 0;
      for (int i = 0; i < finger_count; ++i) {
        const int command = layout.command_column[static_cast<std::size_t>(i)];
        if (command < 0) continue;
        const int row = kCorners * block_rows + f;
        entries.push_back({row, command, 1.0});
        entries.push_back({row, layout.distance_columns_begin + 2 * f, -1.0});
        entries.push_back({row, layout.distance_columns_begin + 2 * f + 1, 1.0});
        ++f;
      }
    }
    coupled_lp.reset(rows, columns, entries);

    const Wrench b = load();
    for (int k = 0; k < kCorners; ++k) {
      const int row0 = k * block_rows;
      for (int row = 0; row < kWrenchRows; ++row) {
        coupled_lp.set_row_bounds(row0 + row, b[row], b[row]);
      }
      for (int i = 0; i < finger_count; ++i) {
        if (modes[static_cast<std::size_t>(i)] == ControlMode::kForce) {
          coupled_lp.set_row_bounds(row0 + kWrenchRows + i, 0.0, 0.0);
        } else {
          coupled_lp.set_row_bounds(row0 + kWrenchRows + i, 0.0, fingers.max_normal_force);
        }
      }
    }
    for (int i = 0; i < finger_count; ++i) {
      const int command = layout.command_column[static_cast<std::size_t>(i)];
      if (command >= 0) coupled_lp.set_column_bounds(command, 0.0, fingers.max_normal_force);
    }
    coupled_lp.set_column_bounds(0, r_min, kZCap);
    if (with_target) {
      for (int f = 0; f < force_count; ++f) {
        coupled_lp.set_row_bounds(kCorners * block_rows + f, target[static_cast<std::size_t>(f)],
                                  target[static_cast<std::size_t>(f)]);
        coupled_lp.set_objective(layout.distance_columns_begin + 2 * f, -1.0);
        coupled_lp.set_objective(layout.distance_columns_begin + 2 * f + 1, -1.0);
      }
    } else {
      coupled_lp.set_objective(0, 1.0);
    }
    return layout;
  }

  std::vector<FingerControl> read_commands(std::span<const ControlMode> modes,
                                           const CoupledLayout& layout) const {
    std::vector<FingerControl> controls;
    for (std::size_t i = 0; i < modes.size(); ++i) {
      FingerControl control{modes[i], 0.0};
      if (layout.command_column[i] >= 0) {
        const double value = coupled_lp.column_value(layout.command_column[i]);
        control.normal_force = std::clamp(value, 0.0, fingers.max_normal_force);
      }
      controls.push_back(control);
    }
    return controls;
  }
};

StabilityEvaluator::StabilityEvaluator(const Scene& scene, const Body& body)
    : impl_(std::make_unique<Impl>(scene, body)) {}
StabilityEvaluator::~StabilityEvaluator() = default;
StabilityEvaluator::StabilityEvaluator(StabilityEvaluator&&) noexcept = default;
StabilityEvaluator& StabilityEvaluator::operator=(StabilityEvaluator&&) noexcept = default;

std::int64_t StabilityEvaluator::lp_solves() const {
  return impl_->corner_lp.solves() + impl_->coupled_lp.solves();
}

double StabilityEvaluator::evaluate_fixed(const Pose& pose, const Eigen::Vector3d& step,
                                          std::span<const FingerLocation> fingers,
                                          std::span<const FingerControl> controls) {
  assert(fingers.size() == controls.size());
  impl_->build_generators(pose, step, fingers);
  impl_->load_corner_lp(controls);
  return impl_->solve_corners(-1.0);
}

StabilityResult StabilityEvaluator::evaluate_modes(const Pose& pose, const Eigen::Vector3d& step,
                                                   std::span<const FingerLocation> fingers,
                                                   std::span<const ControlMode> modes) {
  assert(fingers.size() == modes.size());
  const bool any_force = std::find(modes.begin(), modes.end(), ControlMode::kForce) != modes.end();
  if (!any_force) {
    std::vector<FingerControl> controls(modes.size(), FingerControl{ControlMode::kPosition, 0.0});
    return {evaluate_fixed(pose, step, fingers, controls), controls};
  }
  impl_->build_generators(pose, step, fingers);
  const auto layout = impl_->load_coupled_lp(modes, {}, 0.0);
  const auto status = impl_->coupled_lp.maximize();
  if (status != LinearProgram::Status::kOptimal) {
    std::vector<FingerControl> controls;
    for (ControlMode mode : modes) controls.push_back({mode, 0.0});
    return {kInfeasibleZ, controls};
  }
  return {std::max(0.0, impl_->coupled_lp.objective_value()),
          impl_->read_commands(modes, layout)};
}

std::vector<std::vector<ControlMode>> StabilityEvaluator::admissible_modes(
    std::span<const FingerLocation> fingers) const {
  const std::size_t n = fingers.size();
  std::vector<std::vector<ControlMode>> assignments;
  // Fingers whose mode the rules leave open: those in a pinch that are not on a top face.
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < n; ++i) {
    const Face& face = impl_->body->face(fingers[i].face);
    if (face.normal.z() >= 0.5) continue;
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i && face.normal.dot(impl_->body->face(fingers[j].face).normal) <= -0.5) {
        open.push_back(i);
        break;
      }
    }
  }
  for (std::uint32_t bits = 0; bits < (1u << open.size()); ++bits) {
    std::vector<ControlMode> modes(n, ControlMode::kPosition);
    for (std::size_t i = 0; i < n; ++i) {
      if (impl_->body->face(fingers[i].face).normal.z() >= 0.5) modes[i] = ControlMode::kForce;
    }
    for (std::size_t b = 0; b < open.size(); ++b) {
      if (bits & (1u << b)) modes[open[b]] = ControlMode::kForce;
    }
    if (modes_admissible(fingers, modes)) assignments.push_back(std::move(modes));
  }
  return assignments;
}

bool StabilityEvaluator::modes_admissible(std::span<const FingerLocation> fingers,
                                          std::span<const ControlMode> modes) const {
  const std::size_t n = fingers.size();
  if (modes.size() != n) return false;
  std::vector<bool> in_pinch(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& ni = impl_->body->face(fingers[i].face).normal;
    if (ni.z() >= 0.5 && modes[i] != ControlMode::kForce) return false;
    for (std::size_t j = i + 1; j < n; ++j) {
      const Eigen::Vector3d& nj = impl_->body->face(fingers[j].face).normal;
      if (ni.dot(nj) > -0.5) continue;
      in_pinch[i] = in_pinch[j] = true;
      if (modes[i] == ControlMode::kPosition && modes[j] == ControlMode::kPosition) return false;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const bool top = impl_->body->face(fingers[i].face).normal.z() >= 0.5;
    if (!top && !in_pinch[i] && modes[i] != ControlMode::kPosition) return false;
  }
  return true;
}

StabilityResult StabilityEvaluator::evaluate_auto(const Pose& pose, const Eigen::Vector3d& step,
                                                  std::span<const FingerLocation> fingers) {
  StabilityResult best;
  for (const auto& modes : admissible_modes(fingers)) {
    StabilityResult result = evaluate_modes(pose, step, fingers, modes);
    if (best.controls.empty() || result.z > best.z) best = std::move(result);
  }
  return best;
}

StabilityResult StabilityEvaluator::evaluate_step(const Pose& pose, const Eigen::Vector3d& step,
                                                  std::span<const FingerLocation> fingers,
                                                  double z_min,
                                                  std::span<const FingerControl> previous) {
  std::vector<ControlMode> previous_modes;
  for (const auto& control : previous) previous_modes.push_back(control.mode);
  const bool keep_previous = !previous.empty() && modes_admissible(fingers, previous_modes);
  if (keep_previous) {
    impl_->build_generators(pose, step, fingers);
    impl_->load_corner_lp(previous);
    const double z = impl_->solve_corners(-1.0);
    if (z >= z_min) return {z, std::vector<FingerControl>(previous.begin(), previous.end())};
  }
  StabilityResult best = evaluate_auto(pose, step, fingers);
  if (best.z < z_min || !keep_previous) return best;
  std::vector<ControlMode> modes;
  std::vector<double> target;
  for (std::size_t i = 0; i < best.controls.size(); ++i) {
    modes.push_back(best.controls[i].mode);
    if (modes.back() == ControlMode::kForce) {
      const bool same_mode = previous_modes[i] == ControlMode::kForce;
      target.push_back(same_mode ? previous[i].normal_force : best.controls[i].normal_force);
    }
  }
  if (target.empty()) return best;
  impl_->build_generators(pose, step, fingers);
  const auto layout = impl_->load_coupled_lp(modes, target, z_min);
  if (impl_->coupled_lp.maximize() != LinearProgram::Status::kOptimal) return best;
  std::vector<FingerControl> closest = impl_->read_commands(modes, layout);
  const double z = evaluate_fixed(pose, step, fingers, closest);
  if (z < z_min) return best;  // rounding pushed the closest commands just below z_min
  return {z, closest};
}

}  // namespace graspless
