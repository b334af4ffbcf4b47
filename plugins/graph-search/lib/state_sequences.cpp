#include "state_sequences.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "afford/model/configuration.hpp"

namespace afford::graph_search {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

SequenceFinder::SequenceFinder(const Graph& graph, StateIndex start, std::vector<StateIndex> goals,
                               SequenceOptions options)
    : graph_(&graph), start_(start), options_(options) {
  const int ns = static_cast<int>(graph.states().size());
  auto checkState = [&](StateIndex s, const char* what) {
    if (s < 0 || s >= ns)
      throw std::invalid_argument(std::string("SequenceFinder: ") + what + " state " +
                                  std::to_string(s) + " is not a state of the graph (0.." +
                                  std::to_string(ns - 1) + ")");
  };
  checkState(start, "start");
  if (goals.empty()) throw std::invalid_argument("SequenceFinder: no goal state given");
  isGoal_.assign(ns, 0);
  for (StateIndex g : goals) {
    checkState(g, "goal");
    isGoal_[g] = 1;
  }
  const int nt = static_cast<int>(graph.transitions().size());
  base_.assign(nt, kInf);
  out_.assign(ns, {});
  auto usable = [&](const Transition& tr) {
    return tr.weight > 0.0 && (options_.levelSets || !tr.isLevelSet());
  };
  for (StateIndex s = 0; s < ns; ++s) {
    double total = 0.0;
    for (TransitionIndex t : graph.outgoing(s))
      if (usable(graph.transition(t))) total += graph.transition(t).weight;
    for (TransitionIndex t : graph.outgoing(s)) {
      const Transition& tr = graph.transition(t);
      if (!usable(tr) || tr.from != s) continue;
      base_[t] = 1.0 + kProbabilityTieBreak * -std::log(tr.weight / total);
      out_[s].push_back(t);
    }
  }
}

std::vector<StateSequence> SequenceFinder::enumerate(
    const std::vector<double>& cost, const std::set<std::vector<TransitionIndex>>& skip,
    const std::function<bool(const StateSequence&)>& accept, std::size_t k) const {
  std::vector<StateSequence> result;
  // Partial walks ordered by (cost, transitions): popped in the order of complete sequences,
  // ties broken by transition indices, so results are deterministic.
  struct Walk {
    double cost;
    std::vector<TransitionIndex> transitions;
    std::vector<StateIndex> states;
    bool operator<(const Walk& o) const {
      return cost < o.cost || (cost == o.cost && transitions < o.transitions);
    }
  };
  std::set<Walk> open;
  open.insert(Walk{0.0, {}, {start_}});
  std::size_t expanded = 0;
  while (!open.empty() && result.size() < k && expanded < kMaxPartialWalks) {
    Walk w = std::move(open.extract(open.begin()).value());
    ++expanded;
    const StateIndex at = w.states.back();
    if (isGoal_[at] && (!w.transitions.empty() || options_.emptySequence) &&
        !skip.count(w.transitions)) {
      StateSequence sequence{w.transitions, w.states, w.cost};
      if (!accept || accept(sequence)) result.push_back(std::move(sequence));
    }
    if (static_cast<int>(w.transitions.size()) >= options_.maxLength) continue;
    const bool atWaypoint = graph_->state(at).isWaypoint();
    const StateIndex cameFrom = w.states.size() > 1 ? w.states[w.states.size() - 2] : -1;
    // The state the last motion lay in: a loop of `at` is a hop only when that motion was not
    // already free in `at` (after a grasp made by a short approach lying in the state without
    // it, the loop is where the held object moves: a drawer opened).
    const StateIndex lastContaining =
        w.transitions.empty() ? at : graph_->transition(w.transitions.back()).containingState;
    for (TransitionIndex t : out_[at]) {
      if (!std::isfinite(cost[t])) continue;
      const Transition& tr = graph_->transition(t);
      if (tr.isLoop() && lastContaining == at) continue;
      const StateIndex to = tr.to;
      if (atWaypoint && to == cameFrom) continue;
      Walk next{w.cost + cost[t], w.transitions, w.states};
      next.transitions.push_back(t);
      next.states.push_back(to);
      open.insert(std::move(next));
    }
  }
  return result;
}

std::optional<StateSequence> SequenceFinder::shortest(
    const std::vector<double>& penalty, const std::vector<char>& excluded,
    const std::set<std::vector<TransitionIndex>>& skip,
    const std::function<bool(const StateSequence&)>& accept) const {
  const std::size_t nt = base_.size();
  if (!penalty.empty() && penalty.size() != nt)
    throw std::invalid_argument("SequenceFinder::shortest: " + std::to_string(penalty.size()) +
                                " penalties for " + std::to_string(nt) + " transitions");
  if (!excluded.empty() && excluded.size() != nt)
    throw std::invalid_argument("SequenceFinder::shortest: " + std::to_string(excluded.size()) +
                                " exclusion flags for " + std::to_string(nt) + " transitions");
  std::vector<double> cost = base_;
  for (std::size_t t = 0; t < nt; ++t) {
    if (!penalty.empty()) cost[t] += penalty[t];
    if (!excluded.empty() && excluded[t]) cost[t] = kInf;
  }
  std::vector<StateSequence> found = enumerate(cost, skip, accept, 1);
  if (found.empty()) return std::nullopt;
  return std::move(found.front());
}

std::vector<StateSequence> SequenceFinder::kShortest(
    std::size_t k, const std::function<bool(const StateSequence&)>& accept) const {
  return enumerate(base_, {}, accept, k);
}

std::vector<int> objectsMoved(const Model& model, const Vector& from, const Vector& to,
                              double tolerance) {
  const Vector d = difference(model, from, to);
  std::vector<int> parts;
  for (int p = 0; p < static_cast<int>(model.parts.size()); ++p) {
    if (model.parts[p].kind != PartKind::Object) continue;
    double norm2 = 0.0;
    for (JointIndex j : model.parts[p].joints) {
      const Joint& joint = model.joints[j];
      if (joint.nv > 0) norm2 += d.segment(joint.idxV, joint.nv).squaredNorm();
    }
    if (std::sqrt(norm2) > tolerance) parts.push_back(p);
  }
  return parts;
}

bool canMoveObjects(const Graph& graph, const StateSequence& sequence,
                    const std::vector<int>& parts) {
  const Model& model = graph.model();
  for (int part : parts) {
    bool held = false;
    for (TransitionIndex t : sequence.transitions) {
      const State& s = graph.state(graph.transition(t).containingState);
      for (int h : s.assignment)
        if (h >= 0 && model.frames[model.frameIndex(model.handles[h].link)].part == part)
          held = true;
      if (held) break;
    }
    if (!held) return false;
  }
  return true;
}

}  // namespace afford::graph_search
