/// @file collision_filter.hpp
/// Which collision pairs need no check along a transition of the constraint graph, or in one
/// of its states (HPP's relative-motion matrix, simplified to what the graph states):
///  1. pairs of bodies that do not move along the motion (environment, objects not held):
///     their relative pose is constant, so they are as valid as at the motion's start;
///  2. a held object against its gripper's link and the gripper's `disabledCollisionLinks`
///     (the fingers that touch it), on every motion where that grasp holds at either end;
///  3. an object against the static support bodies (parts owning a support contact) on the
///     motions that take it from resting on a support to carried in the air or back (lift and
///     put-down edges of grasp and release chains): it leaves or reaches the support by
///     design. Transfers that carry it (in the air at both ends) still check it, and so does
///     any motion of another object over it.
/// Along a motion where nothing of rule 3 applies every pair stays checked.
///
/// Thread safety: immutable once built.
#pragma once

#include <vector>

#include "afford/collision/collision.hpp"
#include "afford/graph/graph.hpp"

namespace afford {

class CollisionFilters {
 public:
  /// Precomputes a mask (indexed like collision.activePairs(), nonzero = skip) per transition
  /// and per state. Precondition: both are built on the same Model.
  CollisionFilters(const Graph& graph, const CollisionModel& collision);

  const std::vector<char>& transition(TransitionIndex t) const { return transitions_.at(t); }
  const std::vector<char>& state(StateIndex s) const { return states_.at(s); }
  /// Number of skipped pairs along t (for reports).
  std::size_t skippedAlong(TransitionIndex t) const;

 private:
  std::vector<std::vector<char>> transitions_, states_;
};

}  // namespace afford
