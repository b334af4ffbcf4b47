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

}  // namespace afford
