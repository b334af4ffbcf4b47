#include "scene_collision.hpp"

#include <map>
#include <stdexcept>

#include "afford/collision/collision.hpp"
#include "afford/graph/factory.hpp"

namespace afford::detail {

namespace {

using YAML::Node;

std::string orderedKey(const std::string& a, const std::string& b) {
  return a < b ? a + "\n" + b : b + "\n" + a;
}

/// The line of an earlier entry, for "given twice" messages.
std::string firstAt(const SourceLocation& where) {
  return where.line > 0 ? " (first at line " + std::to_string(where.line) + ")" : "";
}

}  // namespace

void readMargins(const YamlReader& r, const Node& n, TaskModel& task, CollisionPlaces& places) {
  const char* what =
      "a list of margins {pair_type: robot-object, margin: m} or {bodies: part-or-link | "
      "[name, name], margin: m}";
  r.requireList(n, "margins", what);
  std::map<std::string, SourceLocation> typesSeen, bodiesSeen;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = "margins[" + std::to_string(i) + "]";
    const Node e = n[i];
    r.requireMap(e, p, what);
    r.checkKeys(e, p, {"pair_type", "bodies", "margin"});
    if (!e["margin"]) r.fail(e, p, "missing 'margin' (metres, >= 0)");
    const double margin = r.number(e["margin"], p + ".margin");
    if (margin < 0)
      r.fail(e["margin"], p + ".margin", "the margin is negative; give a distance >= 0 (metres)");
    if (e["pair_type"] && e["bodies"])
      r.fail(e, p, "both 'pair_type' and 'bodies' are given; a margin is for one of them");
    if (const Node t = e["pair_type"]) {
      const std::string name = r.text(t, p + ".pair_type");
      PairType type = PairType::RobotRobot;
      try {
        type = pairTypeFromString(name);
      } catch (const std::invalid_argument& error) {
        r.fail(t, p + ".pair_type", error.what());
      }
      if (auto [it, fresh] = typesSeen.emplace(name, r.at(e, p)); !fresh)
        r.fail(
            e, p,
            "pair type '" + name + "' has a margin already" + firstAt(it->second) + "; keep one");
      task.pairTypeMargins.of(type) = margin;
      continue;
    }
    const Node b = e["bodies"];
    if (!b) r.fail(e, p, "missing 'bodies' (a part or link, or two) or 'pair_type'");
    MarginOverride statement;
    statement.margin = margin;
    if (b.IsSequence()) {
      if (b.size() < 1 || b.size() > 2)
        r.fail(
            b, p + ".bodies",
            "expected one or two names (parts or prefixed links), got " + std::to_string(b.size()));
      statement.first = r.name(b[0], p + ".bodies[0]");
      if (b.size() == 2) statement.second = r.name(b[1], p + ".bodies[1]");
    } else {
      statement.first = r.name(b, p + ".bodies");
    }
    const std::string key =
        statement.second.empty() ? statement.first : orderedKey(statement.first, statement.second);
    if (auto [it, fresh] = bodiesSeen.emplace(key, r.at(e, p)); !fresh)
      r.fail(e, p, "these bodies have a margin already" + firstAt(it->second) + "; keep one");
    task.marginOverrides.push_back(std::move(statement));
    places.marginOverrides.push_back(r.at(e, p));
  }
}

void readDisabledPairs(const YamlReader& r, const Node& n, TaskModel& task,
                       CollisionPlaces& places) {
  const char* what = "a list of link pairs [part/link, part/link]";
  r.requireList(n, "disabled_collisions", what);
  std::map<std::string, SourceLocation> seen;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = "disabled_collisions[" + std::to_string(i) + "]";
    const Node e = n[i];
    r.requireList(e, p, what);
    if (e.size() != 2)
      r.fail(e, p, "expected two prefixed link names, got " + std::to_string(e.size()));
    DisabledPair pair{r.name(e[0], p + "[0]"), r.name(e[1], p + "[1]")};
    if (pair.link1 == pair.link2)
      r.fail(e, p, "the same link twice ('" + pair.link1 + "'); name two links");
    if (auto [it, fresh] = seen.emplace(orderedKey(pair.link1, pair.link2), r.at(e, p)); !fresh)
      r.fail(e, p, "the pair is given twice" + firstAt(it->second) + "; keep one");
    task.disabledPairs.push_back(std::move(pair));
    places.disabledPairs.push_back(r.at(e, p));
  }
}

void readPreplacementDistances(const YamlReader& r, const Node& n, TaskModel& task,
                               CollisionPlaces& places) {
  const char* what =
      "a list of preplacement distances {object: name, contact: name/contact, distance: d}";
  r.requireList(n, "preplacement", what);
  std::map<std::string, SourceLocation> seen;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = "preplacement[" + std::to_string(i) + "]";
    const Node e = n[i];
    r.requireMap(e, p, what);
    r.checkKeys(e, p, {"object", "contact", "distance"});
    PreplacementDistance s;
    if (!e["object"]) r.fail(e, p, "missing 'object' (the object part's name)");
    s.object = r.name(e["object"], p + ".object");
    if (e["contact"]) s.contact = r.name(e["contact"], p + ".contact");
    if (!e["distance"]) r.fail(e, p, "missing 'distance' (metres, >= 0; 0: no waypoint)");
    s.distance = r.number(e["distance"], p + ".distance");
    if (s.distance < 0)
      r.fail(e["distance"], p + ".distance",
             "the distance is negative; give a height >= 0 (metres)");
    if (auto [it, fresh] = seen.emplace(s.object + "\n" + s.contact, r.at(e, p)); !fresh)
      r.fail(e, p,
             "'" + s.object + (s.contact.empty() ? "" : "', contact '" + s.contact) +
                 "' has a distance already" + firstAt(it->second) + "; keep one");
    task.preplacementDistances.push_back(std::move(s));
    places.preplacementDistances.push_back(r.at(e, p));
  }
}

void checkCollisionEntries(const Model& model, const TaskModel& task,
                           const CollisionPlaces& places) {
  const auto at = [](const SourceLocation& where, const auto& check) {
    try {
      check();
    } catch (const std::invalid_argument& error) {
      throw ImportError(where, error.what());
    }
  };
  for (std::size_t k = 0; k < task.marginOverrides.size(); ++k)
    at(places.marginOverrides[k],
       [&] { checkMarginOverrides(model, {task.marginOverrides[k]}, "margin"); });
  for (std::size_t k = 0; k < task.disabledPairs.size(); ++k)
    at(places.disabledPairs[k],
       [&] { checkDisabledPairs(model, {task.disabledPairs[k]}, "disabled collision pair"); });
  for (std::size_t k = 0; k < task.preplacementDistances.size(); ++k)
    at(places.preplacementDistances[k],
       [&] { checkPreplacementDistances(model, {task.preplacementDistances[k]}); });
}

}  // namespace afford::detail
