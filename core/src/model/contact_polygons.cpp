#include "afford/model/contact_polygons.hpp"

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

}  // namespace afford
