/// @file grasp_state.hpp
/// Naming graph states by what is held: the grasp state of a set of (gripper, handle) pairs,
/// as a task states its initial or goal state ("box held by pr2/l_gripper by box/handle").
///
/// Thread safety: reentrant; the graph is only read.
#pragma once

#include <string>
#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/graph/graph.hpp"

namespace afford {

/// The grasp state (not a waypoint) in which exactly `grasps` hold; empty `grasps`: the
/// grasp-free state. Throws std::invalid_argument naming the value for an unknown gripper or
/// handle, a gripper or a handle given twice, or an assignment the graph's rules exclude (the
/// message lists the states the rules leave).
StateIndex graspStateOf(const Graph& graph, const std::vector<HeldHandle>& grasps);

/// The grasps of grasp state `state`, in gripper order (the inverse of graspStateOf).
std::vector<HeldHandle> graspsOf(const Graph& graph, StateIndex state);

/// "g1 holds h1, g2 holds h2", or "nothing held".
std::string describeGrasps(const std::vector<HeldHandle>& grasps);

}  // namespace afford
