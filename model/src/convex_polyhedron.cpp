#include "graspless/model/convex_polyhedron.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include "graspless/model/scene.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace graspless {
namespace {

// Relative to the points' extent: below this a direction has no thickness, and normals or
// offsets closer than this describe one plane.
constexpr double kFlatness = 1e-9;

// Qhull's state for one hull, with its error messages captured in memory rather than printed.
// qh_new_qhull keeps its longjmp inside itself; the facets are read before the destructor
// frees them.
class QhullRun {
 public:
  QhullRun() : errors_(open_memstream(&error_text_, &error_size_)) { qh_zero(&qh_, errors_); }
  ~QhullRun() {
    qh_freeqhull(&qh_, !qh_ALL);
    int long_left = 0;
    int long_total = 0;
    qh_memfreeshort(&qh_, &long_left, &long_total);
    if (errors_ != nullptr) std::fclose(errors_);
    std::free(error_text_);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;

  // "Qt" is not given: coplanar facets stay merged into one polygonal facet.
  bool run(std::vector<double>& coordinates) {
    char options[] = "qhull";
    const int count = static_cast<int>(coordinates.size() / 3);
    return qh_new_qhull(&qh_, 3, count, coordinates.data(), False, options, nullptr, errors_) == 0;
  }
  std::string errors() {
    if (errors_ != nullptr) std::fflush(errors_);
    return error_text_ != nullptr ? std::string(error_text_, error_size_) : std::string();
  }

  struct Facet {
    Eigen::Vector3d normal;
    std::vector<int> points;  // input indices
  };
  std::vector<Facet> facets() {
    std::vector<Facet> result;
    qhT* qh = &qh_;
    facetT* facet = nullptr;
    vertexT* vertex = nullptr;
    vertexT** vertexp = nullptr;
    FORALLfacets {
      Facet f;
      f.normal = {facet->normal[0], facet->normal[1], facet->normal[2]};
      FOREACHvertex_(facet->vertices) { f.points.push_back(qh_pointid(qh, vertex->point)); }
      result.push_back(std::move(f));
    }
    return result;
  }

 private:
  qhT qh_{};
  char* error_text_ = nullptr;
  std::size_t error_size_ = 0;
  FILE* errors_ = nullptr;
};

std::string point_text(const Eigen::Vector3d& p) {
  std::ostringstream text;
  text << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return text.str();
}

void require_solid(std::span<const Eigen::Vector3d> points, const std::string& key) {
  if (points.size() < 4) {
    throw InputError(key +
                     ": a polyhedron needs at least 4 points that are not on one plane (got " +
                     std::to_string(points.size()) + ")");
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw InputError(key + ": point " + std::to_string(i) + " " + point_text(points[i]) +
                       " is not finite (accepted: finite numbers)");
    }
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::MatrixXd centred(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    centred.col(static_cast<Eigen::Index>(i)) = points[i] - mean;
  }
  const Eigen::Vector3d spread = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
  if (spread(0) == 0.0) {
    throw InputError(key + ": all " + std::to_string(points.size()) +
                     " points are the same point; a polyhedron needs points that span a volume");
  }
  if (spread(2) <= kFlatness * spread(0)) {
    throw InputError(key + ": the " + std::to_string(points.size()) + " points lie on one " +
                     (spread(1) <= kFlatness * spread(0) ? "line" : "plane") +
                     "; a polyhedron needs points that span a volume");
  }
}

// The hull's facet normal orders the corners; the ordered polygon then gives the face's exact
// normal, area and centroid.
std::vector<int> counter_clockwise(std::span<const Eigen::Vector3d> points,
                                   std::vector<int> corners, const Eigen::Vector3d& normal) {
  Eigen::Vector3d t1;
  Eigen::Vector3d t2;
  face_frame(normal, t1, t2);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const int c : corners) centre += points[static_cast<std::size_t>(c)];
  centre /= static_cast<double>(corners.size());
  std::vector<std::pair<double, int>> by_angle;
  for (const int c : corners) {
    const Eigen::Vector3d d = points[static_cast<std::size_t>(c)] - centre;
    by_angle.emplace_back(std::atan2(d.dot(t2), d.dot(t1)), c);
  }
  std::sort(by_angle.begin(), by_angle.end());
  std::vector<int> ordered;
  for (const auto& [angle, c] : by_angle) ordered.push_back(c);
  return ordered;
}

PolyhedronFace make_face(const std::vector<Eigen::Vector3d>& vertices, std::vector<int> corners) {
  PolyhedronFace face;
  face.vertices = std::move(corners);
  const Eigen::Vector3d& a = vertices[static_cast<std::size_t>(face.vertices.front())];
  Eigen::Vector3d doubled_area = Eigen::Vector3d::Zero();
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (std::size_t i = 1; i + 1 < face.vertices.size(); ++i) {
    const Eigen::Vector3d& b = vertices[static_cast<std::size_t>(face.vertices[i])];
    const Eigen::Vector3d& c = vertices[static_cast<std::size_t>(face.vertices[i + 1])];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    doubled_area += cross;
    weighted += cross.norm() * (a + b + c) / 3.0;
  }
  face.area = doubled_area.norm() / 2.0;
  face.normal = doubled_area.normalized();
  face.centroid = weighted / (2.0 * face.area);
  face.offset = face.normal.dot(face.centroid);
  face_frame(face.normal, face.t1, face.t2);
  for (const int v : face.vertices) {
    const Eigen::Vector3d d = vertices[static_cast<std::size_t>(v)] - face.centroid;
    face.outline.emplace_back(d.dot(face.t1), d.dot(face.t2));
  }
  return face;
}

// The documented order (see faces()): an azimuth band for the non-vertical normals, then +z, -z.
bool comes_before(const PolyhedronFace& a, const PolyhedronFace& b) {
  const auto rank = [](const Eigen::Vector3d& n) {
    if (n.z() > 1.0 - kFlatness) return 1;
    if (n.z() < -(1.0 - kFlatness)) return 2;
    return 0;
  };
  const int rank_a = rank(a.normal);
  const int rank_b = rank(b.normal);
  if (rank_a != rank_b) return rank_a < rank_b;
  const auto azimuth = [](const Eigen::Vector3d& n) {
    const double angle = std::atan2(n.y(), n.x());
    return angle < -kFlatness ? angle + 2.0 * std::numbers::pi : std::max(angle, 0.0);
  };
  const double azimuth_a = azimuth(a.normal);
  const double azimuth_b = azimuth(b.normal);
  if (std::abs(azimuth_a - azimuth_b) > kFlatness) return azimuth_a < azimuth_b;
  return a.normal.z() > b.normal.z();
}

// Tetrahedra from an interior point to each face's fan triangles: volume, first and second
// moments are exact sums over them.
SolidProperties solid_of(const std::vector<Eigen::Vector3d>& vertices,
                         const std::vector<PolyhedronFace>& faces) {
  Eigen::Vector3d apex = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : vertices) apex += v;
  apex /= static_cast<double>(vertices.size());
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of x x^T
  for (const PolyhedronFace& face : faces) {
    const Eigen::Vector3d& a = vertices[static_cast<std::size_t>(face.vertices.front())];
    for (std::size_t i = 1; i + 1 < face.vertices.size(); ++i) {
      const Eigen::Vector3d& b = vertices[static_cast<std::size_t>(face.vertices[i])];
      const Eigen::Vector3d& c = vertices[static_cast<std::size_t>(face.vertices[i + 1])];
      const double v = (a - apex).dot((b - apex).cross(c - apex)) / 6.0;
      const Eigen::Vector3d sum = apex + a + b + c;
      volume += v;
      first += v * sum / 4.0;
      Eigen::Matrix3d outer = sum * sum.transpose();
      for (const Eigen::Vector3d* p :
           std::initializer_list<const Eigen::Vector3d*>{&apex, &a, &b, &c})
        outer += *p * p->transpose();
      second += v / 20.0 * outer;
    }
  }
  SolidProperties solid;
  solid.volume = volume;
  solid.centroid = first / volume;
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d about_origin = second.trace() * identity - second;
  const Eigen::Vector3d& c = solid.centroid;
  solid.inertia = about_origin - volume * (c.squaredNorm() * identity - c * c.transpose());
  return solid;
}

}  // namespace

void face_frame(const Eigen::Vector3d& normal, Eigen::Vector3d& t1, Eigen::Vector3d& t2) {
  const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(normal);
  t1 = across.norm() > kFlatness ? across.normalized() : Eigen::Vector3d::UnitX();
  t2 = normal.cross(t1);
}

ConvexPolyhedron ConvexPolyhedron::from_points(std::span<const Eigen::Vector3d> points,
                                               const std::string& key) {
  require_solid(points, key);
  std::vector<double> coordinates;
  for (const Eigen::Vector3d& p : points)
    coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});
  QhullRun qhull;
  if (!qhull.run(coordinates)) {
    throw InputError(key + ": the convex hull of the points failed: " + qhull.errors());
  }
  const std::vector<QhullRun::Facet> facets = qhull.facets();
  // Hull corners in input order, renumbered.
  std::vector<int> renumbered(points.size(), -1);
  for (const QhullRun::Facet& facet : facets) {
    for (const int p : facet.points) renumbered[static_cast<std::size_t>(p)] = 0;
  }
  ConvexPolyhedron hull;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (renumbered[i] < 0) continue;
    renumbered[i] = static_cast<int>(hull.vertices_.size());
    hull.vertices_.push_back(points[i]);
  }
  for (const QhullRun::Facet& facet : facets) {
    std::vector<int> corners = counter_clockwise(points, facet.points, facet.normal);
    for (int& c : corners) c = renumbered[static_cast<std::size_t>(c)];
    hull.faces_.push_back(make_face(hull.vertices_, std::move(corners)));
  }
  std::sort(hull.faces_.begin(), hull.faces_.end(), comes_before);
  hull.solid_ = solid_of(hull.vertices_, hull.faces_);
  double extent = 0.0;
  for (const Eigen::Vector3d& v : hull.vertices_)
    extent = std::max(extent, (v - hull.vertices_[0]).norm());
  if (!(hull.solid_.volume > kFlatness * extent * extent * extent)) {
    throw InputError(key + ": the points' convex hull has no volume (" +
                     std::to_string(hull.solid_.volume) +
                     "); a polyhedron needs points that span a volume");
  }
  return hull;
}

std::optional<int> ConvexPolyhedron::resting_face() const {
  double extent = 0.0;
  for (const Eigen::Vector3d& v : vertices_) extent = std::max(extent, v.cwiseAbs().maxCoeff());
  // Faces with normal -z come last, and a convex hull has at most one.
  const PolyhedronFace& last = faces_.back();
  if (last.normal.z() < -(1.0 - kFlatness) && std::abs(last.offset) <= kFlatness * extent) {
    return static_cast<int>(faces_.size()) - 1;
  }
  return std::nullopt;
}

double ConvexPolyhedron::lowest_z() const {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : vertices_) lowest = std::min(lowest, v.z());
  return lowest;
}

double ConvexPolyhedron::highest_z() const {
  double highest = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : vertices_) highest = std::max(highest, v.z());
  return highest;
}

}  // namespace graspless
