// Convex hulls of collision meshes and GJK distance bounds between convex geometries: a lower
// bound on a mesh pair's distance that visits no triangle (continuous path validation asks it
// before the exact, triangle-by-triangle query). Internal to afford::core; not installed.
#pragma once

#include <memory>
#include <vector>

#include "afford/math/se3.hpp"

namespace afford::collision_detail {

/// Vertices whose convex hull holds every input point to within `inflation`.
struct HullPoints {
  std::vector<Vector3> vertices;
  /// The largest distance of an input point from conv(vertices): 0 up to rounding when the
  /// hull is exact; conv(points) ⊆ conv(vertices) ⊕ ball(inflation).
  double inflation = 0.0;
};

/// Quickhull of `points` (any number, duplicates and coplanar points allowed). When the points
/// span no volume, or the hull fails its own check (a closed, convex surface holding every
/// point), the vertices are all the points and the inflation 0: always correct, only slower.
HullPoints convexHull(const std::vector<Vector3>& points);

/// A convex set in its local frame, given by its support function (the farthest point along
/// a direction). Box: half extents; sphere: radius; cylinder: radius and half length along z
/// (FCL's convention); points: the hull vertices (not owned).
struct ConvexShape {
  enum class Kind { Box, Sphere, Cylinder, Points };
  Kind kind = Kind::Sphere;
  Vector3 half = Vector3::Zero();
  double radius = 0.0, halfLength = 0.0;
  const HullPoints* points = nullptr;

  Vector3 support(const Vector3& localDirection) const;
  /// What the support ignores: the distance to the real set may be smaller by this.
  double inflation() const { return points ? points->inflation : 0.0; }
};

/// A lower bound on the distance between shape a placed at (Ra, ta) and shape b at (Rb, tb):
/// GJK on their Minkowski difference, stopped when the bound is within max(absolute,
/// relative * distance) of the distance or after maxIterations; 0 when the sets meet (or
/// nearly). Never above the true distance, up to rounding (about 1e-12 of the sizes).
double distanceLowerBound(const ConvexShape& a, const Matrix3& Ra, const Vector3& ta,
                          const ConvexShape& b, const Matrix3& Rb, const Vector3& tb,
                          double absolute = 1e-6, double relative = 1e-3, int maxIterations = 64);

}  // namespace afford::collision_detail
