#include "preplacement_distances.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "../planning/short_number.hpp"
#include "afford/io/yaml_reader.hpp"  // closestName, joined

namespace afford {

namespace {

/// The object's contacts: those whose link is on the part.
std::vector<std::string> contactsOf(const Model& model, int part) {
  std::vector<std::string> out;
  for (const ContactAnnotation& c : model.contacts)
    if (model.frames[model.frameIndex(c.link)].part == part) out.push_back(c.name);
  return out;
}

}  // namespace

void checkPreplacementDistances(const Model& model,
                                const std::vector<PreplacementDistance>& statements) {
  std::vector<std::string> objects;
  for (const Part& p : model.parts)
    if (p.kind == PartKind::Object) objects.push_back(p.prefix);
  std::set<std::pair<std::string, std::string>> seen;
  for (const PreplacementDistance& s : statements) {
    const std::string at = "preplacement distance of '" + s.object +
                           (s.contact.empty() ? "" : "', contact '" + s.contact) + "': ";
    const auto object = std::find(objects.begin(), objects.end(), s.object);
    if (object == objects.end()) {
      const std::string closest = closestName(s.object, objects, 3);
      throw std::invalid_argument(
          at + "no object part '" + s.object + "'" +
          (closest.empty() ? "" : " (did you mean '" + closest + "'?)") +
          "; objects: " + (objects.empty() ? std::string("none") : joined(objects)));
    }
    int part = 0;
    while (model.parts[part].prefix != s.object) ++part;
    if (!s.contact.empty()) {
      const std::vector<std::string> own = contactsOf(model, part);
      if (std::find(own.begin(), own.end(), s.contact) == own.end()) {
        const std::string closest = closestName(s.contact, own, 3);
        throw std::invalid_argument(
            at + "'" + s.contact + "' is not a contact of '" + s.object + "'" +
            (closest.empty() ? "" : " (did you mean '" + closest + "'?)") + "; its contacts: " +
            (own.empty() ? std::string("none") : joined(own)) + " (prefixed names)");
      }
    }
    if (!(s.distance >= 0.0) || !std::isfinite(s.distance))
      throw std::invalid_argument(at + "distance " + shortNumber(s.distance) +
                                  " (must be finite and >= 0, metres; 0: no waypoint)");
    if (!seen.emplace(s.object, s.contact).second)
      throw std::invalid_argument(at + "given twice; keep one statement");
  }
}

}  // namespace afford

namespace afford::graph_detail {

std::vector<double> preplacementDistancesOf(const Model& model, const GraphOptions& options,
                                            int part, const std::vector<std::string>& contacts) {
  const std::string& prefix = model.parts.at(part).prefix;
  std::vector<double> out;
  for (const std::string& contact : contacts) {
    double distance = options.preplacementDistance;
    bool specific = false;
    for (const PreplacementDistance& s : options.preplacementDistances) {
      if (s.object != prefix) continue;
      if (s.contact == contact)
        distance = s.distance, specific = true;
      else if (s.contact.empty() && !specific)
        distance = s.distance;
    }
    out.push_back(distance);
  }
  return out;
}

}  // namespace afford::graph_detail
