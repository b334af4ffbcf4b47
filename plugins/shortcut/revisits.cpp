#include "revisits.hpp"

#include <algorithm>
#include <optional>
#include <utility>

#include "afford/graph/graph.hpp"

namespace afford {
namespace {

// The loop transition of a grasp state (transit or transfer), not a level set.
std::optional<TransitionIndex> loopOf(const Graph& graph, StateIndex state) {
  for (TransitionIndex t = 0; t < TransitionIndex(graph.transitions().size()); ++t) {
    const Transition& tr = graph.transition(t);
    if (tr.from == state && tr.isLoop() && !tr.isLevelSet()) return t;
  }
  return std::nullopt;
}

// Pairs (a, b) of indices into visit i's ends (counted from its last) and visit j's (from its
// first), those nearest the detour first, at most `limit`.
std::vector<std::pair<std::size_t, std::size_t>> endPairs(std::size_t na, std::size_t nb,
                                                          int limit) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t sum = 0; sum + 2 <= na + nb && int(out.size()) < limit; ++sum)
    for (std::size_t a = 0; a <= sum && int(out.size()) < limit; ++a)
      if (a < na && sum - a < nb) out.emplace_back(na - 1 - a, sum - a);
  return out;
}

}  // namespace

std::vector<GraspStateVisit> graspStateVisits(const Graph& graph, const PathVector& flat,
                                              double tolerance) {
  std::vector<GraspStateVisit> visits;
  bool open = false;
  auto add = [&](double t, const Vector& q) {
    const std::optional<StateIndex> s = graph.stateOf(q, tolerance, false);
    if (!s) {
      open = false;
      return;
    }
    if (!open || visits.back().state != *s) visits.push_back({*s, {}, {}});
    open = true;
    visits.back().times.push_back(t);
    visits.back().configurations.push_back(q);
  };
  if (flat.segments().empty()) return visits;
  add(0.0, flat.segments().front()->initial());
  double t = 0.0;
  for (const PathPtr& segment : flat.segments()) {
    t += segment->length();
    add(t, segment->end());
  }
  return visits;
}

PathVector::Ptr removeRevisits(const Problem& problem, const PathVector::Ptr& flat,
                               DirectPieces& pieces, int attemptsPerPair, double leafTolerance,
                               const StopWatch& watch, RevisitStats* stats) {
  const Graph& graph = *problem.graph;
  RevisitStats counts;
  PathVector::Ptr current = flat;
  PlannerStatus why;
  bool removed = true;
  while (removed && attemptsPerPair > 0) {
    removed = false;
    const std::vector<GraspStateVisit> visits = graspStateVisits(graph, *current, leafTolerance);
    // Two visits of one state with another state between them, the longest detour first.
    std::vector<std::pair<std::size_t, std::size_t>> detours;
    for (std::size_t i = 0; i < visits.size(); ++i)
      for (std::size_t j = i + 2; j < visits.size(); ++j)
        if (visits[i].state == visits[j].state) detours.emplace_back(i, j);
    std::stable_sort(detours.begin(), detours.end(), [](const auto& x, const auto& y) {
      return x.second - x.first > y.second - y.first;
    });
    for (const auto& [i, j] : detours) {
      const std::optional<TransitionIndex> loop = loopOf(graph, visits[i].state);
      if (!loop) continue;
      const GraspStateVisit& before = visits[i];
      const GraspStateVisit& after = visits[j];
      for (const auto& [a, b] :
           endPairs(before.times.size(), after.times.size(), attemptsPerPair)) {
        if (watch.shouldStop(counts.attempts, why)) {
          if (stats) *stats = counts;
          return current;
        }
        const Vector& qa = before.configurations[a];
        const Vector& qb = after.configurations[b];
        // Resting objects locked where they are at qa: qb must have them at the same place.
        auto solver = std::make_shared<const Solver>(
            graph.pathSolver(*loop, &qa, std::nullopt, RestingObjects::Locked));
        SolverData data(*solver);
        if (solver->errorNorm(data, qa) > leafTolerance ||
            solver->errorNorm(data, qb) > leafTolerance)
          continue;  // another leaf: the object was moved, or taken by another grasp
        ++counts.attempts;
        // Never longer than what it replaces, so the optimizer never lengthens a path.
        const ConstrainedPath::Ptr piece =
            pieces.connect(solver, *loop, qa, qb, after.times[b] - before.times[a]);
        if (!piece) continue;
        auto segments = splice(*current, before.times[a], after.times[b], piece);
        if (!segments) continue;
        current = PathVector::create(std::move(*segments), 1e-6);
        ++counts.removed;
        removed = true;
        break;
      }
      if (removed) break;
    }
  }
  if (stats) *stats = counts;
  return current;
}

}  // namespace afford
