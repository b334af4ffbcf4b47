// Manipulation steps that achieve nothing: a solution path that leaves a grasp state and comes
// back to it in the same leaf of its loop transition (the object put down where it was taken,
// or taken again by the same grasp) has made grasps and releases for nothing. The part of the
// path between the two visits is replaced by one direct piece of the loop transition when one
// is valid.
#pragma once

#include <cstdint>

#include "afford/planning/path.hpp"
#include "afford/planning/planner.hpp"
#include "direct_piece.hpp"

namespace afford {

/// One stay of a flattened path in a grasp state (waypoint states count as the grasp state
/// they refine): the path parameters of the segment ends inside it, in order.
struct GraspStateVisit {
  StateIndex state = -1;
  std::vector<double> times;
  std::vector<Vector> configurations;
};

/// The visits of `flat` (flattened: no nested path vectors) in order; the segment ends are
/// classified with Graph::stateOf among grasp states at `tolerance`. A segment end in no grasp
/// state ends the current visit.
std::vector<GraspStateVisit> graspStateVisits(const Graph& graph, const PathVector& flat,
                                              double tolerance);

/// How removeRevisits went.
struct RevisitStats {
  int removed = 0;   ///< detours replaced by a direct piece
  int attempts = 0;  ///< direct pieces tried
};

/// Replaces, while one is found, the longest detour between two visits of one grasp state in
/// one leaf of its loop transition by a direct piece of that transition, trying up to
/// `attemptsPerPair` pairs of segment ends (the ends nearest the detour first). Returns the
/// new flattened path (`flat` itself when nothing was removed). Stops between attempts when
/// `watch` says so.
PathVector::Ptr removeRevisits(const Problem& problem, const PathVector::Ptr& flat,
                               DirectPieces& pieces, int attemptsPerPair, double leafTolerance,
                               const StopWatch& watch, RevisitStats* stats = nullptr);

}  // namespace afford
