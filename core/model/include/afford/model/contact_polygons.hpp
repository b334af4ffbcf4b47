/// @file contact_polygons.hpp
/// The Model's contact surfaces placed in the world at a configuration: each polygon's
/// vertices, centroid and unit normal (Newell's method on the vertex order, counter-clockwise
/// seen from outside, so the normal points out of the body).
///
/// Thread safety: pure, given a Data owned by the caller.
#pragma once

#include <string>
#include <vector>

#include "afford/model/model.hpp"

namespace afford {

struct WorldContactPolygon {
  std::string contact;  ///< the annotation's (prefixed) name
  FrameIndex body = -1;
  int part = -1;
  std::vector<Vector3> vertices;
  Vector3 centroid = Vector3::Zero();
  Vector3 normal = Vector3::Zero();
};

/// Every polygon of every contact annotation; degenerate polygons (fewer than three vertices
/// or zero area) are left out. Requires forwardKinematics at the configuration.
std::vector<WorldContactPolygon> worldContactPolygons(const Model& model, const Data& data);

/// How an object's contact polygon sits on a support polygon.
struct PolygonSeat {
  /// n_object · n_support: -1 when the normals are opposed (the object stands on the support).
  double alignment = 0.0;
  /// Height of the object polygon's centroid above the support plane, along its normal.
  double height = 0.0;
  /// Largest outward distance of that centroid to the support's edges (<= 0 inside).
  double outside = 0.0;
};
/// Precondition: `support` is convex, counter-clockwise seen from its normal. O(vertices).
PolygonSeat seatOf(const WorldContactPolygon& object, const WorldContactPolygon& support);

/// Whether `object` rests on `support`: normals opposed within `angleTolerance` (radians),
/// centroid in the support plane within `planeTolerance` (m) and inside it (each edge,
/// within `planeTolerance`).
bool restsOn(const WorldContactPolygon& object, const WorldContactPolygon& support,
             double planeTolerance, double angleTolerance);

/// Whether `polygon` can support an object of part `objectPart`: it belongs to another part,
/// which is not a robot (the environment, or another object).
bool isSupportFor(const Model& model, const WorldContactPolygon& polygon, int objectPart);

/// Whether a contact polygon of part `part` rests (restsOn) on a support polygon (isSupportFor)
/// of body `on`, or of any body when on < 0. O(polygons²).
bool partRests(const Model& model, const std::vector<WorldContactPolygon>& polygons, int part,
               FrameIndex on, double planeTolerance, double angleTolerance);

}  // namespace afford
