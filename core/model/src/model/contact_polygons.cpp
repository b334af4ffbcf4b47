#include "afford/model/contact_polygons.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "afford/model/kinematics.hpp"

namespace afford {

std::vector<WorldContactPolygon> worldContactPolygons(const Model& model, const Data& data) {
  std::vector<WorldContactPolygon> out;
  for (const ContactAnnotation& c : model.contacts) {
    const FrameIndex body = model.frameIndex(c.link);
    const SE3 oMlink = framePlacement(model, data, body);
    for (const auto& polygon : c.polygons) {
      WorldContactPolygon p;
      p.contact = c.name;
      p.body = body;
      p.part = model.frames[body].part;
      for (int i : polygon) p.vertices.push_back(oMlink.act(c.points.at(i)));
      if (p.vertices.size() < 3) continue;
      for (std::size_t k = 0; k < p.vertices.size(); ++k) {
        p.centroid += p.vertices[k];
        p.normal += p.vertices[k].cross(p.vertices[(k + 1) % p.vertices.size()]);  // Newell
      }
      p.centroid /= static_cast<double>(p.vertices.size());
      if (p.normal.norm() == 0.0) continue;
      p.normal.normalize();
      out.push_back(std::move(p));
    }
  }
  return out;
}

PolygonSeat seatOf(const WorldContactPolygon& object, const WorldContactPolygon& support) {
  PolygonSeat seat;
  seat.alignment = object.normal.dot(support.normal);
  seat.height = support.normal.dot(object.centroid - support.centroid);
  seat.outside = -std::numeric_limits<double>::infinity();
  const std::size_t n = support.vertices.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vector3 edge = (support.vertices[(k + 1) % n] - support.vertices[k]).normalized();
    // Counter-clockwise about the normal: edge x (point - vertex) points along the normal
    // for a point inside, so its opposite is the outward distance.
    seat.outside = std::max(seat.outside,
                            -edge.cross(object.centroid - support.vertices[k]).dot(support.normal));
  }
  return seat;
}

bool restsOn(const WorldContactPolygon& object, const WorldContactPolygon& support,
             double planeTolerance, double angleTolerance) {
  const PolygonSeat seat = seatOf(object, support);
  return seat.alignment <= -std::cos(angleTolerance) && std::abs(seat.height) <= planeTolerance &&
         seat.outside <= planeTolerance;
}

bool isSupportFor(const Model& model, const WorldContactPolygon& polygon, int objectPart) {
  return polygon.part != objectPart && model.parts.at(polygon.part).kind != PartKind::Robot;
}

bool partRests(const Model& model, const std::vector<WorldContactPolygon>& polygons, int part,
               FrameIndex on, double planeTolerance, double angleTolerance) {
  for (const WorldContactPolygon& object : polygons) {
    if (object.part != part) continue;
    for (const WorldContactPolygon& support : polygons)
      if ((on < 0 || support.body == on) && isSupportFor(model, support, part) &&
          restsOn(object, support, planeTolerance, angleTolerance))
        return true;
  }
  return false;
}

}  // namespace afford
