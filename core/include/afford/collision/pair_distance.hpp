/// @file pair_distance.hpp
/// Per-pair queries on a CollisionModel, for callers that need the distance of a few active
/// pairs at a time (continuous path validation, see planning/validation.hpp) rather than of all
/// of them (computeDistance). Additive to collision.hpp: same models, same data, same results.
///
/// Usage: placeCollisionGeometries(q) once, then any number of aabbDistance /
/// computePairDistance calls on pairs of CollisionModel::activePairs(), which all read the
/// placement of the last call that placed geometry (placeCollisionGeometries, checkCollision or
/// computeDistance) on this CollisionData.
/// Thread safety: as checkCollision (distinct CollisionData and Data per thread).
#pragma once

#include "afford/collision/collision.hpp"

namespace afford {

/// Runs forward kinematics at q (data.oMi) and places every moving geometry (world transform
/// and AABB) in cdata. With validate, calls checkConfiguration first (throws
/// std::invalid_argument on a bad q). Throws std::invalid_argument when the data were made for
/// other models.
void placeCollisionGeometries(const CollisionModel& cmodel, CollisionData& cdata,
                              const Model& model, Data& data, const Vector& q,
                              bool validate = true);

/// Euclidean distance between the world AABBs of the two geometries of active pair `pair`
/// (index into activePairs()), 0 when they overlap: a lower bound on the pair's distance, at
/// the cost of a few comparisons. Throws std::out_of_range for a bad index.
double aabbDistance(const CollisionModel& cmodel, CollisionData& cdata, int pair);

/// A lower bound of computePairDistance's clearance that visits no mesh triangle: the
/// distance between the convex hulls of the pair's geometries (GJK over the hull vertices of
/// meshes, computed once when the CollisionModel is built; boxes, spheres and cylinders are
/// their own hulls) minus the margin; -margin or less when the hulls meet. For convex
/// geometry it equals the distance to within 1e-3 of it (GJK's stopping rule). Costs
/// microseconds where an exact mesh query costs milliseconds. Throws std::out_of_range for a
/// bad index.
double hullClearance(const CollisionModel& cmodel, CollisionData& cdata, int pair);

/// The distance of active pair `pair` at the last placement, exactly as computeDistance
/// computes it (unsigned FCL distance; minus the penetration depth of intersecting primitives,
/// 0 for intersecting meshes), with clearance = distance - margin. Throws std::out_of_range for
/// a bad index.
void computePairDistance(const CollisionModel& cmodel, CollisionData& cdata, int pair,
                         bool nearestPoints, PairDistance& out);

}  // namespace afford
