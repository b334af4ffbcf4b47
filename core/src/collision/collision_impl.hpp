// Internal tables of CollisionModel and CollisionData and the narrow phase on them, shared by
// collision.cpp (which defines them), pair_distance.cpp and allowed_collision_sampling.cpp. Not
// installed; FCL appears only here and in the .cpp files.
#pragma once

#include <fcl/fcl.h>

#include <memory>
#include <vector>

#include "afford/collision/collision.hpp"
#include "convex_hull.hpp"

namespace afford::collision_detail {

struct Aabb {
  Vector3 lo, hi;
};

inline bool overlap(const Aabb& a, const Aabb& b, double margin) {
  return a.lo.x() <= b.hi.x() + margin && b.lo.x() <= a.hi.x() + margin &&
         a.lo.y() <= b.hi.y() + margin && b.lo.y() <= a.hi.y() + margin &&
         a.lo.z() <= b.hi.z() + margin && b.lo.z() <= a.hi.z() + margin;
}

struct Geometry {
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
  JointIndex joint = 0;
  FrameIndex body = -1;
  PartKind kind = PartKind::Robot;
  bool isMesh = false;
  /// The geometry's convex hull as a support function (meshes: their hull vertices, shared).
  ConvexShape convex;
  std::shared_ptr<const HullPoints> hull;
  SE3 placement;  ///< joint_M_geometry
  Vector3 localCenter = Vector3::Zero(), localHalf = Vector3::Zero();
  bool isStatic = false;  ///< attached to the universe joint: world pose never changes
  int slot = -1;          ///< index in Impl::moving or Impl::statics
};

/// Static AABB tree (median split on the longest axis) over the static geometries.
struct StaticTree {
  struct Node {
    Aabb box;
    int left = -1, right = -1;  ///< children; both -1 for a leaf
    int geometry = -1;          ///< leaf: geometry index
  };
  std::vector<Node> nodes;  ///< nodes[0] is the root when not empty
};

}  // namespace afford::collision_detail

namespace afford {

struct CollisionModel::Impl {
  std::vector<collision_detail::Geometry> geometries;
  std::vector<CollisionPair> active;
  std::vector<int> moving, statics;  ///< geometry indices
  /// Active pairs between two moving geometries (indices into `active`).
  std::vector<int> movingPairs;
  /// movingStatic[slotMoving * statics.size() + slotStatic]: index into `active` or -1.
  std::vector<int> movingStatic;
  /// Per moving slot: the largest margin of its active pairs with static geometry, and
  /// whether it has any.
  std::vector<double> staticMargin;
  std::vector<char> hasStaticPair;
  std::vector<collision_detail::Aabb> staticBoxes;  ///< per static slot, world
  std::vector<fcl::Transform3d> staticTransforms;   ///< per static slot, world
  collision_detail::StaticTree tree;
  std::vector<std::pair<FrameIndex, FrameIndex>> adjacent;
  std::vector<std::pair<FrameIndex, FrameIndex>> srdf;      ///< sorted, b1 < b2
  std::vector<std::pair<FrameIndex, FrameIndex>> disabled;  ///< the task's, sorted, b1 < b2

  /// The filter verdict of (g1, g2) under `options` (g1 < g2).
  PairFilter classify(const Model& model, const CollisionOptions& options, int g1, int g2) const;
  PairType pairType(int g1, int g2) const;
  /// The margin of (g1, g2): its most specific override in `options`, else its type's.
  double pairMargin(const Model& model, const CollisionOptions& options, int g1, int g2) const;
};

struct CollisionData::Impl {
  const CollisionModel::Impl* owner = nullptr;
  std::vector<fcl::Transform3d> transforms;   ///< per geometry, world
  std::vector<collision_detail::Aabb> boxes;  ///< per geometry, world
  std::vector<int> stack;
};

namespace collision_detail {

/// Forward kinematics must have been run: fills world transforms and AABBs of moving geometry.
void placeGeometries(const CollisionModel::Impl& impl, CollisionData::Impl& d, const Data& data);

/// Narrow phase of (g1, g2) with a security margin. Returns true when the pair intersects or
/// is closer than `margin`; fills `contact` (indices, flags, contact data) when non-null.
bool narrowphase(const CollisionModel::Impl& impl, CollisionData::Impl& d, int g1, int g2,
                 double margin, bool enableContact, CollisionContact* contact);

/// A lower bound of active pair `pair`'s clearance at the placement in `d`: the distance
/// between the convex hulls of its geometries minus the margin (hullClearance, pair_distance.hpp).
double pairHullClearance(const CollisionModel::Impl& impl, const CollisionData::Impl& d, int pair);

/// The distance of active pair `pair` (index into impl.active, in range) at the placement in
/// `d`, as computePairDistance and computeDistance report it (collision.hpp).
void pairDistance(const CollisionModel::Impl& impl, CollisionData::Impl& d, int pair,
                  bool nearestPoints, PairDistance& out);

}  // namespace collision_detail
}  // namespace afford
