// z on slanted faces, checked against a second formulation written here from the vertices alone:
// the faces' planes, frames, friction cones and floor supports are derived below, not taken from
// the product's Body or ContactModel, and the LP is built for GLPK directly. The values it gives
// are also kept as numbers, so a change to either formulation shows.
#include <glpk.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "graspless/mechanics/stability.hpp"
#include "graspless/model/body.hpp"
#include "graspless/model/scene.hpp"

namespace graspless::mechanics {
namespace {

constexpr double kMass = 1.0;
constexpr double kGravity = 9.8;
constexpr double kMuFloor = 0.5;
constexpr double kMuFinger = 0.7;
constexpr int kEdges = 8;
constexpr double kMaxForce = 50.0;
constexpr double kCap = 1000.0;

struct Solid {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector2d> footprint;  // the corners in z = 0
  Eigen::Vector3d center_of_mass;          // worked out by hand for each solid
};

// 8 x 6 base centred on the origin, 4 high along x = -4, sloping to the floor at x = 4. The
// cross-section is the triangle (-4, 0), (4, 0), (-4, 4): centroid (-4/3, 4/3).
Solid wedge() {
  return {{{-4, -3, 0}, {4, -3, 0}, {4, 3, 0}, {-4, 3, 0}, {-4, -3, 4}, {-4, 3, 4}},
          {{-4, -3}, {4, -3}, {4, 3}, {-4, 3}},
          {-4.0 / 3, 0, 4.0 / 3}};
}

// 6 x 6 base, 4 x 4 top at height 5: the centroid's height is
// h (A1 + 2 sqrt(A1 A2) + 3 A2) / (4 (A1 + sqrt(A1 A2) + A2)) with A1 = 36, A2 = 16.
Solid frustum() {
  return {{{-3, -3, 0},
           {3, -3, 0},
           {3, 3, 0},
           {-3, 3, 0},
           {-2, -2, 5},
           {2, -2, 5},
           {2, 2, 5},
           {-2, 2, 5}},
          {{-3, -3}, {3, -3}, {3, 3}, {-3, 3}},
          {0, 0, 5.0 * (36 + 48 + 48) / (4 * (36 + 24 + 16))}};
}

// The outward normal of the hull face through `point`: the plane through three vertices on which
// `point` lies and which has every vertex on its inner side.
Eigen::Vector3d face_normal_at(const Solid& solid, const Eigen::Vector3d& point) {
  const auto& v = solid.vertices;
  for (std::size_t a = 0; a < v.size(); ++a) {
    for (std::size_t b = a + 1; b < v.size(); ++b) {
      for (std::size_t c = b + 1; c < v.size(); ++c) {
        Eigen::Vector3d n = (v[b] - v[a]).cross(v[c] - v[a]);
        if (n.norm() < 1e-9) continue;
        n.normalize();
        if (std::abs(n.dot(point - v[a])) > 1e-9) continue;
        bool all_below = true;
        bool all_above = true;
        for (const Eigen::Vector3d& p : v) {
          all_below = all_below && n.dot(p - v[a]) <= 1e-9;
          all_above = all_above && n.dot(p - v[a]) >= -1e-9;
        }
        if (all_below) return n;
        if (all_above) return -n;
      }
    }
  }
  ADD_FAILURE() << "no hull face through " << point.transpose();
  return Eigen::Vector3d::UnitZ();
}

struct Contact {
  Eigen::Vector3d point;  // object frame, on a face
  bool force_controlled;
};

// One column of the LP: the wrench (force, moment about the centre of mass) of a unit
// multiplier, and which finger's normal force it adds to (-1: none).
struct Column {
  std::array<double, 6> wrench;
  int finger;
};

Column wrench_of(const Eigen::Vector3d& force, const Eigen::Vector3d& at,
                 const Eigen::Vector3d& com, int finger) {
  const Eigen::Vector3d moment = (at - com).cross(force);
  return {{force.x(), force.y(), force.z(), moment.x(), moment.y(), moment.z()}, finger};
}

// The contacts' unit wrenches for a step (dx, dy, dtheta) of the object frame: per footprint
// corner the sliding friction against its velocity (a cone where it does not move), per finger
// its cone's edges in the frame t1 = normalize(z x n) (+x on a horizontal face), t2 = n x t1.
std::vector<Column> contact_columns(const Solid& solid, const std::vector<Contact>& contacts,
                                    const Eigen::Vector3d& step) {
  std::vector<Column> columns;
  const double reach = step.head<2>().norm() + std::abs(step.z()) * 10;
  for (const Eigen::Vector2d& corner : solid.footprint) {
    const Eigen::Vector3d at(corner.x(), corner.y(), 0);
    const Eigen::Vector2d velocity =
        step.head<2>() + step.z() * Eigen::Vector2d(-corner.y(), corner.x());
    if (velocity.norm() > 1e-9 * reach) {
      const Eigen::Vector2d against = -velocity.normalized();
      columns.push_back(wrench_of({kMuFloor * against.x(), kMuFloor * against.y(), 1.0}, at,
                                  solid.center_of_mass, -1));
      continue;
    }
    for (int l = 0; l < kEdges; ++l) {
      const double phi = 2 * std::numbers::pi * l / kEdges;
      columns.push_back(wrench_of({kMuFloor * std::cos(phi), kMuFloor * std::sin(phi), 1.0}, at,
                                  solid.center_of_mass, -1));
    }
  }
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Eigen::Vector3d n = face_normal_at(solid, contacts[i].point);
    const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(n);
    const Eigen::Vector3d t1 =
        across.norm() > 1e-9 ? across.normalized() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d t2 = n.cross(t1);
    for (int l = 0; l < kEdges; ++l) {
      const double phi = 2 * std::numbers::pi * l / kEdges;
      const Eigen::Vector3d force = -n + kMuFinger * (std::cos(phi) * t1 + std::sin(phi) * t2);
      columns.push_back(
          wrench_of(force, contacts[i].point, solid.center_of_mass, static_cast<int>(i)));
    }
  }
  return columns;
}

// max r: for each of the 16 disturbance corners (+-r, +-r, +-r forces, +-r ell yaw moment) an
// equilibrium with the weight; force-controlled fingers press with one command for all corners,
// position-controlled ones with at most kMaxForce. -1 without an equilibrium at r = 0.
double reference_z(const Solid& solid, const std::vector<Contact>& contacts,
                   const Eigen::Vector3d& step) {
  double ell = 0.0;
  for (const Eigen::Vector2d& corner : solid.footprint) ell = std::max(ell, corner.norm());
  const std::vector<Column> columns = contact_columns(solid, contacts, step);
  const int per_corner = static_cast<int>(columns.size());
  const int fingers = static_cast<int>(contacts.size());
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  // Columns: r, a command per finger (fixed at 0 for position fingers), then 16 blocks.
  glp_add_cols(lp, 1 + fingers + 16 * per_corner);
  glp_set_col_bnds(lp, 1, GLP_DB, 0.0, kCap);
  glp_set_obj_coef(lp, 1, 1.0);
  for (int i = 0; i < fingers; ++i) {
    const bool force = contacts[static_cast<std::size_t>(i)].force_controlled;
    glp_set_col_bnds(lp, 2 + i, force ? GLP_DB : GLP_FX, 0.0, force ? kMaxForce : 0.0);
  }
  for (int c = 2 + fingers; c <= 1 + fingers + 16 * per_corner; ++c) {
    glp_set_col_bnds(lp, c, GLP_LO, 0.0, 0.0);
  }
  std::vector<int> rows_index{0};
  std::vector<int> cols_index{0};
  std::vector<double> values{0.0};
  const auto entry = [&](int row, int column, double value) {
    rows_index.push_back(row);
    cols_index.push_back(column);
    values.push_back(value);
  };
  int row = 0;
  for (int k = 0; k < 16; ++k) {
    const std::array<double, 6> disturbance = {
        k & 1 ? 1.0 : -1.0,        k & 2 ? 1.0 : -1.0, k & 4 ? 1.0 : -1.0, 0.0, 0.0,
        (k & 8 ? 1.0 : -1.0) * ell};
    const int first = 2 + fingers + k * per_corner;
    // Six equilibrium rows: contacts + r disturbance = -weight.
    for (int w = 0; w < 6; ++w) {
      ++row;
      glp_add_rows(lp, 1);
      const double weight = w == 2 ? -kMass * kGravity : 0.0;
      glp_set_row_bnds(lp, row, GLP_FX, -weight, -weight);
      entry(row, 1, disturbance[static_cast<std::size_t>(w)]);
      for (int j = 0; j < per_corner; ++j) {
        const double a = columns[static_cast<std::size_t>(j)].wrench[static_cast<std::size_t>(w)];
        if (a != 0.0) entry(row, first + j, a);
      }
    }
    // Each finger's normal force: the command, or at most the limit.
    for (int i = 0; i < fingers; ++i) {
      ++row;
      glp_add_rows(lp, 1);
      const bool force = contacts[static_cast<std::size_t>(i)].force_controlled;
      if (force) {
        glp_set_row_bnds(lp, row, GLP_FX, 0.0, 0.0);
        entry(row, 2 + i, -1.0);
      } else {
        glp_set_row_bnds(lp, row, GLP_UP, 0.0, kMaxForce);
      }
      for (int j = 0; j < per_corner; ++j) {
        if (columns[static_cast<std::size_t>(j)].finger == i) entry(row, first + j, 1.0);
      }
    }
  }
  glp_load_matrix(lp, static_cast<int>(values.size()) - 1, rows_index.data(), cols_index.data(),
                  values.data());
  glp_smcp options;
  glp_init_smcp(&options);
  options.msg_lev = GLP_MSG_OFF;
  // GLPK 5.0 with its presolver reported some of these LPs optimal at r = 0 with every row
  // activity 0, though they have no feasible point; without it the simplex is right.
  options.presolve = GLP_OFF;
  const int failed = glp_simplex(lp, &options);
  const double z =
      failed == 0 && glp_get_status(lp) == GLP_OPT ? glp_get_obj_val(lp) : kInfeasibleZ;
  glp_delete_prob(lp);
  return z;
}

ObjectSpec spec_of(const Solid& solid) {
  ObjectSpec spec;
  spec.shape = ShapeKind::kPolyhedron;
  spec.vertices = solid.vertices;
  spec.mass = kMass;
  return spec;
}

// The product's location of a contact point: its face (found by the product's face order) and
// (u, v) in that face's frame.
FingerLocation location_of(const Body& body, const Eigen::Vector3d& point) {
  for (int f = 0; f < body.face_count(); ++f) {
    const Face& face = body.face(f);
    if (std::abs(face.normal.dot(point - face.center)) > 1e-9) continue;
    return {f, (point - face.center).dot(face.t1), (point - face.center).dot(face.t2)};
  }
  ADD_FAILURE() << "no face through " << point.transpose();
  return {};
}

struct Row {
  const char* what;
  std::vector<Contact> contacts;
  Eigen::Vector3d step;
  double z;  // from reference_z, kept (kInfeasibleZ for none)
};

void expect_rows(const Solid& solid, const std::vector<Row>& rows) {
  Scene scene;
  scene.object = spec_of(solid);
  const Body body(scene.object);
  ASSERT_NEAR((body.center_of_mass() - solid.center_of_mass).norm(), 0.0, 1e-12);
  StabilityEvaluator evaluator(scene, body);
  for (const Row& row : rows) {
    const double reference = reference_z(solid, row.contacts, row.step);
    EXPECT_NEAR(reference, row.z, 1e-3 * std::max(1.0, std::abs(row.z))) << row.what;
    std::vector<FingerLocation> fingers;
    std::vector<ControlMode> modes;
    for (const Contact& c : row.contacts) {
      fingers.push_back(location_of(body, c.point));
      modes.push_back(c.force_controlled ? ControlMode::kForce : ControlMode::kPosition);
    }
    const StabilityResult product = evaluator.evaluate_modes(Pose{}, row.step, fingers, modes);
    EXPECT_NEAR(product.z, reference, 1e-6 * std::max(1.0, std::abs(reference))) << row.what;
  }
}

constexpr bool P = false;
constexpr bool F = true;

// The values in the rows are what reference_z gave; the product must agree to 1e-6.
TEST(PolyhedronZ, WedgeMatchesASecondFormulation) {
  // The slope's points: z = 4 (4 - x) / 8 = 2 - x / 2.
  const Eigen::Vector3d slope(1.0, 0.0, 1.5);
  expect_rows(
      wedge(),
      {{"two pushers low on the back", {{{-4, -1.5, 1}, P}, {{-4, 1.5, 1}, P}}, {1, 0, 0}, 0.729},
       {"one pusher on the back cannot resist a moment", {{{-4, 0, 1}, P}}, {1, 0, 0}, 0.0},
       {"pressing the slope, pushing from the back",
        {{slope, F}, {{-4, 0, 1}, P}},
        {1, 0, 0},
        18.555},
       {"the same with the slope finger position-controlled",
        {{slope, P}, {{-4, 0, 1}, P}},
        {1, 0, 0},
        18.555},
       {"the back finger force-controlled instead",
        {{slope, P}, {{-4, 0, 1}, F}},
        {1, 0, 0},
        18.428},
       {"a pinch across the triangular sides",
        {{{-2, 3, 1}, F}, {{-2, -3, 1}, P}},
        {1, 0, 0},
        11.749},
       {"pushing from the back and a side, diagonally and turning",
        {{{-4, 1.5, 1}, P}, {{-1, -3, 1}, P}},
        {1, 0.5, 0.02},
        1.055},
       {"pressing the slope alone cannot drag it forward", {{slope, F}}, {1, 0, 0}, kInfeasibleZ},
       {"pushing high on the back, at 3.5 of the 4",
        {{{-4, -1.5, 3.5}, P}, {{-4, 1.5, 3.5}, P}},
        {1, 0, 0},
        0.832}});
}

TEST(PolyhedronZ, TruncatedPyramidMatchesASecondFormulation) {
  // The -x side: x = -3 + z / 5; the +x side: x = 3 - z / 5.
  const auto on_back = [](double y, double z) { return Eigen::Vector3d(-3 + z / 5, y, z); };
  const auto on_front = [](double y, double z) { return Eigen::Vector3d(3 - z / 5, y, z); };
  expect_rows(
      frustum(),
      {{"two pushers on the back side",
        {{on_back(-1.5, 1), P}, {on_back(1.5, 1), P}},
        {1, 0, 0},
        0.744},
       {"one pusher cannot resist a moment", {{on_back(0, 1), P}}, {1, 0, 0}, 0.0},
       {"a top finger and a pusher", {{{0, 0, 5}, F}, {on_back(0, 1), P}}, {1, 0, 0}, 19.121},
       {"a pinch across two slanted sides",
        {{on_front(0, 2), F}, {on_back(0, 2), P}},
        {0, 1, 0},
        11.847},
       {"pushers on the back and the -y side, diagonally and turning",
        {{on_back(1, 1), P}, {Eigen::Vector3d(-1, -3 + 1.0 / 5, 1), P}},
        {1, 0.5, 0.02},
        0.867},
       {"a top finger dragging sideways, the pusher behind it idle",
        {{{0, 0, 5}, F}, {on_back(0, 1), P}},
        {0, 1, 0},
        0.0}});
}

}  // namespace
}  // namespace graspless::mechanics
