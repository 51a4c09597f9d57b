#include "floor_contact.hpp"

#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>

#include <algorithm>
#include <cassert>
#include <new>
#include <vector>

namespace graspless::sim {
namespace {

// Bullet's manifold keeps four points and, offered more, drops the ones that span the least
// area, a different set each step on an octagonal footprint. So the hull's vertices go four to
// a manifold, each always to the same one, and every footprint vertex keeps its own contact.
constexpr int kPointsPerManifold = 4;

bool is_ground(const btCollisionObjectWrapper* body, int ground_index) {
  return body->getCollisionObject()->getUserIndex() == ground_index;
}

class FloorContactAlgorithm : public btActivatingCollisionAlgorithm {
 public:
  FloorContactAlgorithm(const btCollisionAlgorithmConstructionInfo& info,
                        const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, int ground_index)
      : btActivatingCollisionAlgorithm(info, body0, body1),
        body0_(body0->getCollisionObject()),
        body1_(body1->getCollisionObject()),
        ground_index_(ground_index) {
    const btCollisionObjectWrapper* hull = is_ground(body1, ground_index) ? body0 : body1;
    const int vertex_count =
        static_cast<const btConvexHullShape*>(hull->getCollisionShape())->getNumPoints();
    manifolds_.resize(static_cast<std::size_t>(std::max(
                          1, (vertex_count + kPointsPerManifold - 1) / kPointsPerManifold)),
                      nullptr);
    // The dispatcher sets the contact breaking threshold of a pair's manifolds; the first one
    // tells which vertices are near enough to the floor to keep.
    manifolds_.front() = m_dispatcher->getNewManifold(body0_, body1_);
    threshold_ = manifolds_.front()->getContactBreakingThreshold();
  }

  ~FloorContactAlgorithm() override {
    for (btPersistentManifold* manifold : manifolds_) {
      if (manifold != nullptr) m_dispatcher->releaseManifold(manifold);
    }
  }

  FloorContactAlgorithm(const FloorContactAlgorithm&) = delete;
  FloorContactAlgorithm& operator=(const FloorContactAlgorithm&) = delete;

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo& /*info*/,
                        btManifoldResult* result) override {
    const bool ground_is_body1 = is_ground(body1, ground_index_);
    const btCollisionObjectWrapper* hull_wrap = ground_is_body1 ? body0 : body1;
    const btCollisionObjectWrapper* ground_wrap = ground_is_body1 ? body1 : body0;
    assert(hull_wrap->getCollisionShape()->getShapeType() == CONVEX_HULL_SHAPE_PROXYTYPE);
    assert(ground_wrap->getCollisionShape()->getShapeType() == BOX_SHAPE_PROXYTYPE);
    const auto& hull = *static_cast<const btConvexHullShape*>(hull_wrap->getCollisionShape());
    const auto& ground = *static_cast<const btBoxShape*>(ground_wrap->getCollisionShape());
    const btTransform& ground_pose = ground_wrap->getWorldTransform();
    // The ground box lies flat, so its top face is the plane z = top.
    assert(ground_pose.getBasis().getRow(2).getZ() > 1.0 - 1e-12);
    const btScalar top = ground_pose.getOrigin().getZ() + ground.getHalfExtentsWithMargin().getZ();

    const int vertex_count = hull.getNumPoints();
    assert(static_cast<std::size_t>(vertex_count) <= manifolds_.size() * kPointsPerManifold);
    const btTransform& hull_pose = hull_wrap->getWorldTransform();
    // The hull's points were shrunk by the margin Bullet adds around them: the true surface
    // lies one margin below a vertex that faces the floor.
    const btScalar margin = hull.getMargin();
    const btVector3 up(0, 0, 1);
    for (int first = 0; first < vertex_count; first += kPointsPerManifold) {
      btPersistentManifold*& manifold =
          manifolds_[static_cast<std::size_t>(first / kPointsPerManifold)];
      if (manifold != nullptr) result->setPersistentManifold(manifold);
      const int last = std::min(vertex_count, first + kPointsPerManifold);
      for (int i = first; i < last; ++i) {
        const btVector3 vertex = hull_pose * hull.getUnscaledPoints()[i];
        const btScalar distance = vertex.getZ() - margin - top;
        if (distance >= threshold_) continue;
        if (manifold == nullptr) {
          manifold = m_dispatcher->getNewManifold(body0_, body1_);
          result->setPersistentManifold(manifold);
        }
        const btVector3 on_floor(vertex.getX(), vertex.getY(), top);
        // Bullet wants the normal on body 1, pointing towards body 0, and the point on body 1.
        if (ground_is_body1) {
          result->addContactPoint(up, on_floor, distance);
        } else {
          result->addContactPoint(-up, on_floor + up * distance, distance);
        }
      }
      if (manifold != nullptr) result->refreshContactPoints();
    }
  }

  btScalar calculateTimeOfImpact(btCollisionObject* /*body0*/, btCollisionObject* /*body1*/,
                                 const btDispatcherInfo& /*info*/,
                                 btManifoldResult* /*result*/) override {
    return 1.0;  // no continuous collision detection: the replay's steps are small
  }

  void getAllContactManifolds(btManifoldArray& manifolds) override {
    for (btPersistentManifold* manifold : manifolds_) {
      if (manifold != nullptr) manifolds.push_back(manifold);
    }
  }

 private:
  const btCollisionObject* body0_;
  const btCollisionObject* body1_;
  int ground_index_;
  btScalar threshold_ = 0.0;
  std::vector<btPersistentManifold*> manifolds_;  // owned through the dispatcher
};

// The dispatcher's pool hands out blocks as large as its largest built-in algorithm, of which
// the convex-convex one is one; a larger algorithm would not fit.
static_assert(sizeof(FloorContactAlgorithm) <= sizeof(btConvexConvexAlgorithm));

}  // namespace

btCollisionAlgorithm* FloorContactCreateFunc::CreateCollisionAlgorithm(
    btCollisionAlgorithmConstructionInfo& info, const btCollisionObjectWrapper* body0,
    const btCollisionObjectWrapper* body1) {
  if (!is_ground(body0, ground_index_) && !is_ground(body1, ground_index_)) {
    return fallback_->CreateCollisionAlgorithm(info, body0, body1);
  }
  void* memory = info.m_dispatcher1->allocateCollisionAlgorithm(sizeof(FloorContactAlgorithm));
  return new (memory) FloorContactAlgorithm(info, body0, body1, ground_index_);
}

FloorContact::FloorContact(btCollisionDispatcher& dispatcher,
                           btCollisionConfiguration& configuration, int ground_index)
    : hull_then_box_(configuration.getCollisionAlgorithmCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE,
                                                                   BOX_SHAPE_PROXYTYPE),
                     ground_index),
      box_then_hull_(configuration.getCollisionAlgorithmCreateFunc(BOX_SHAPE_PROXYTYPE,
                                                                   CONVEX_HULL_SHAPE_PROXYTYPE),
                     ground_index) {
  dispatcher.registerCollisionCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE,
                                         &hull_then_box_);
  dispatcher.registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE,
                                         &box_then_hull_);
}

}  // namespace graspless::sim
