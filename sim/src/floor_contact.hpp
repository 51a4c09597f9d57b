#pragma once

// The object's contact with the floor, computed exactly: the floor is the plane on top of the
// ground box and the object a convex hull, so the contacts are the hull's vertices at or below
// the plane. Bullet's general convex-convex pair switches every step between a single distance
// point (while the cores are apart by less than the margin) and face clipping (once they
// overlap); on a resting hull that switching makes the floor loads, and the finger forces that
// balance them, chatter. Boxes keep Bullet's exact box-box contact.
#include <btBulletCollisionCommon.h>

namespace graspless::sim {

// Creates the exact floor contact for a pair of a convex hull and the ground box (the body
// with user index `ground_index`) and hands every other pair of the same shape types to the
// algorithm Bullet would have used.
class FloorContactCreateFunc : public btCollisionAlgorithmCreateFunc {
 public:
  FloorContactCreateFunc(btCollisionAlgorithmCreateFunc* fallback, int ground_index)
      : fallback_(fallback), ground_index_(ground_index) {}

  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info,
                                                 const btCollisionObjectWrapper* body0,
                                                 const btCollisionObjectWrapper* body1) override;

 private:
  btCollisionAlgorithmCreateFunc* fallback_;
  int ground_index_;
};

// Installs the exact floor contact on a dispatcher for hull-box pairs in both orders. The
// dispatcher keeps pointers to it, so it must not move, and it must outlive the creation of
// the world's collision pairs.
class FloorContact {
 public:
  FloorContact(btCollisionDispatcher& dispatcher, btCollisionConfiguration& configuration,
               int ground_index);
  FloorContact(const FloorContact&) = delete;
  FloorContact& operator=(const FloorContact&) = delete;

 private:
  FloorContactCreateFunc hull_then_box_;
  FloorContactCreateFunc box_then_hull_;
};

}  // namespace graspless::sim
