#include "afford/planning/collision_filter.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace afford {
namespace {

// Per state: which parts are held (through any chain of grippers), and by which grasps.
struct StateParts {
  std::vector<char> held;                   // per part
  std::vector<char> resting;                // per part: on its support (placed, or held there)
  std::vector<std::pair<int, int>> grasps;  // (gripper, handle)
};

int partOfLink(const Model& m, const std::string& link) {
  const auto f = m.findFrame(link);
  return f ? m.frames[*f].part : -1;
}

StateParts partsOf(const Model& m, const State& s) {
  StateParts out;
  out.held.assign(m.parts.size(), 0);
  for (std::size_t g = 0; g < s.assignment.size(); ++g)
    if (s.assignment[g] >= 0) out.grasps.emplace_back(static_cast<int>(g), s.assignment[g]);
  // Waypoint states list their base assignment: add the grasp being made or released where
  // the gripper already holds the object (grasp-while-placed on the support, preplace in the
  // air above it).
  if (s.waypointGrasp.gripper >= 0 && s.waypointGrasp.handle >= 0 &&
      (s.waypoint == WaypointKind::GraspWhilePlaced || s.waypoint == WaypointKind::Preplace) &&
      std::find(out.grasps.begin(), out.grasps.end(),
                std::make_pair(s.waypointGrasp.gripper, s.waypointGrasp.handle)) ==
          out.grasps.end())
    out.grasps.emplace_back(s.waypointGrasp.gripper, s.waypointGrasp.handle);
  for (const auto& [g, h] : out.grasps) {
    const int p = partOfLink(m, m.handles[h].link);
    if (p >= 0) out.held[p] = 1;
  }
  out.resting.assign(m.parts.size(), 0);
  for (std::size_t p = 0; p < m.parts.size(); ++p)
    out.resting[p] = m.parts[p].kind == PartKind::Object && !out.held[p];
  // Grasped while still standing on its support.
  if (s.waypoint == WaypointKind::GraspWhilePlaced && s.waypointGrasp.handle >= 0) {
    const int p = partOfLink(m, m.handles[s.waypointGrasp.handle].link);
    if (p >= 0) out.resting[p] = 1;
  }
  return out;
}

class Builder {
 public:
  Builder(const Graph& graph, const CollisionModel& cm) : g_(graph), cm_(cm), m_(graph.model()) {
    if (&cm.model() != &m_)
      throw std::invalid_argument(
          "CollisionFilters: the graph and the collision model use "
          "different models");
    // Parts owning a support contact: environment and objects with contacts.
    supportPart_.assign(m_.parts.size(), 0);
    for (const auto& c : m_.contacts) {
      const int p = partOfLink(m_, c.link);
      if (p >= 0 && m_.parts[p].kind != PartKind::Robot) supportPart_[p] = 1;
    }
    for (const State& s : g_.states()) parts_.push_back(partsOf(m_, s));
  }

  // Whether a part stays put along a motion whose containing state is `in`.
  bool isStatic(int part, const StateParts& in) const {
    if (part < 0) return true;
    if (m_.parts[part].kind == PartKind::Environment) return true;
    if (m_.parts[part].kind == PartKind::Robot) return false;
    // Not held, or held while its placement still holds it on the support.
    return !in.held[part] || in.resting[part];
  }

  std::vector<char> mask(StateIndex containing, StateIndex from, StateIndex to) const {
    const auto& pairs = cm_.activePairs();
    std::vector<char> out(pairs.size(), 0);
    const StateParts& in = parts_[containing];
    // Grasps holding at either end, and objects placed at either end or all along.
    std::set<std::pair<int, int>> grasps;
    // Objects that go from resting on a support to held in the air, or back, along the motion.
    std::vector<char> resting(m_.parts.size(), 0), carried(m_.parts.size(), 0);
    for (StateIndex s : {containing, from, to}) {
      for (const auto& gh : parts_[s].grasps) grasps.insert(gh);
      for (std::size_t p = 0; p < m_.parts.size(); ++p) {
        if (parts_[s].resting[p]) resting[p] = 1;
        if (parts_[s].held[p] && !parts_[s].resting[p]) carried[p] = 1;
      }
    }
    // Body frames allowed to touch each held object: the gripper's link and its fingers.
    std::vector<std::set<FrameIndex>> touching(m_.parts.size());
    for (const auto& [g, h] : grasps) {
      const int p = partOfLink(m_, m_.handles[h].link);
      if (p < 0) continue;
      const GripperAnnotation& gr = m_.grippers[g];
      if (auto f = m_.findFrame(gr.link)) touching[p].insert(*f);
      for (const auto& l : gr.disabledCollisionLinks)
        if (auto f = m_.findFrame(l)) touching[p].insert(*f);
    }
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const FrameIndex b1 = pairs[k].body1, b2 = pairs[k].body2;
      const int p1 = m_.frames[b1].part, p2 = m_.frames[b2].part;
      bool skip = isStatic(p1, in) && isStatic(p2, in);
      for (int side = 0; side < 2 && !skip; ++side) {
        const int po = side ? p2 : p1, pother = side ? p1 : p2;
        const FrameIndex bother = side ? b1 : b2;
        if (po < 0 || m_.parts[po].kind != PartKind::Object) continue;
        if (touching[po].count(bother)) skip = true;
        if (resting[po] && carried[po] && pother >= 0 && pother != po && supportPart_[pother] &&
            isStatic(pother, in))
          skip = true;
      }
      out[k] = skip;
    }
    return out;
  }

 private:
  const Graph& g_;
  const CollisionModel& cm_;
  const Model& m_;
  std::vector<char> supportPart_;
  std::vector<StateParts> parts_;
};

}  // namespace

CollisionFilters::CollisionFilters(const Graph& graph, const CollisionModel& collision) {
  const Builder b(graph, collision);
  for (StateIndex s = 0; s < static_cast<StateIndex>(graph.states().size()); ++s)
    states_.push_back(b.mask(s, s, s));
  for (const Transition& t : graph.transitions())
    transitions_.push_back(b.mask(t.containingState, t.from, t.to));
}

std::size_t CollisionFilters::skippedAlong(TransitionIndex t) const {
  const auto& m = transitions_.at(t);
  return static_cast<std::size_t>(std::count(m.begin(), m.end(), 1));
}

}  // namespace afford
