#include "info_collision.hpp"

#include <algorithm>
#include <iostream>
#include <map>
#include <utility>

#include "afford/collision/collision.hpp"

namespace afford::cli {

nlohmann::json collisionJson(const TaskModel& task, const Problem& problem) {
  const Model& model = *problem.model;
  const CollisionModel& cm = *problem.collision;
  nlohmann::json j;
  j["pair_type_margins"] = nlohmann::json::object();
  for (PairType t : kPairTypes) j["pair_type_margins"][toString(t)] = task.pairTypeMargins.of(t);

  // The statement deciding each active pair: the most specific, the largest margin among equals.
  std::vector<int> decided(task.marginOverrides.size(), 0);
  for (const CollisionPair& p : cm.activePairs()) {
    int best = -1, rank = -1;
    for (std::size_t k = 0; k < task.marginOverrides.size(); ++k) {
      const int r = marginSpecificity(model, task.marginOverrides[k], p.body1, p.body2);
      if (r > rank || (r == rank && r >= 0 &&
                       task.marginOverrides[k].margin > task.marginOverrides[best].margin))
        rank = r, best = int(k);
    }
    if (best >= 0 && rank >= 0) ++decided[best];
  }
  j["margins"] = nlohmann::json::array();
  for (std::size_t k = 0; k < task.marginOverrides.size(); ++k) {
    const MarginOverride& m = task.marginOverrides[k];
    j["margins"].push_back({{"first", m.first},
                            {"second", m.second},
                            {"margin", m.margin},
                            {"active_pairs", decided[k]}});
  }

  std::map<std::pair<FrameIndex, FrameIndex>, std::string> why;
  std::map<std::string, int> verdicts;
  const int n = cm.numGeometries();
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      const PairFilter f = cm.filter(a, b);
      ++verdicts[toString(f)];
      FrameIndex b1 = model.collisionGeometries[a].body, b2 = model.collisionGeometries[b].body;
      if (b1 > b2) std::swap(b1, b2);
      // A body pair may have several geometry pairs; the first verdict that is not "active"
      // says why it is off.
      if (f != PairFilter::None) why.emplace(std::pair(b1, b2), toString(f));
    }
  j["pair_filters"] = verdicts;
  j["disabled_pairs"] = nlohmann::json::array();
  for (const DisabledPair& d : task.disabledPairs) {
    FrameIndex b1 = *model.findFrame(d.link1), b2 = *model.findFrame(d.link2);
    if (b1 > b2) std::swap(b1, b2);
    const auto it = why.find({b1, b2});
    j["disabled_pairs"].push_back(
        {{"link1", d.link1},
         {"link2", d.link2},
         {"filter", it == why.end() ? std::string("no collision geometry") : it->second}});
  }
  j["preplacement"] = nlohmann::json::array();
  for (const PreplacementDistance& p : task.preplacementDistances)
    j["preplacement"].push_back(
        {{"object", p.object}, {"contact", p.contact}, {"distance", p.distance}});
  return j;
}

void printCollision(const nlohmann::json& c) {
  std::cout << "collision:\n  margins by pair type:";
  for (const auto& [type, margin] : c["pair_type_margins"].items())
    std::cout << " " << type << " " << margin.get<double>();
  std::cout << "\n";
  for (const auto& m : c["margins"]) {
    std::cout << "  margin " << m["margin"].get<double>() << " for "
              << m["first"].get<std::string>();
    if (!m["second"].get<std::string>().empty())
      std::cout << " / " << m["second"].get<std::string>();
    std::cout << " (decides " << m["active_pairs"].get<int>() << " active pairs)\n";
  }
  for (const auto& d : c["disabled_pairs"])
    std::cout << "  disabled pair " << d["link1"].get<std::string>() << " / "
              << d["link2"].get<std::string>() << ": " << d["filter"].get<std::string>() << "\n";
  std::cout << "  geometry pairs:";
  for (const auto& [verdict, count] : c["pair_filters"].items())
    std::cout << " " << verdict << " " << count.get<int>() << ";";
  std::cout << "\n";
  for (const auto& p : c["preplacement"]) {
    std::cout << "  preplacement " << p["distance"].get<double>() << " m for "
              << p["object"].get<std::string>();
    if (!p["contact"].get<std::string>().empty())
      std::cout << ", contact " << p["contact"].get<std::string>();
    std::cout << "\n";
  }
}

}  // namespace afford::cli
