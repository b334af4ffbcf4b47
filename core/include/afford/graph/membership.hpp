/// @file membership.hpp
/// Within what error a configuration is in a state of the graph, for every classification of
/// what the graph's projections produce (planners, the solution checker).
#pragma once

#include <algorithm>

#include "afford/graph/graph.hpp"

namespace afford {

/// The error norm within which planners and checkers classify configurations into the states
/// of `graph` (Graph::stateOf, Graph::contains, Solver::isSatisfied): the error threshold of
/// the graph's projections (Graph::projection(), the task's), at least 1e-6. A configuration a
/// projection of this graph accepted as converged is thereby in its state, as in HPP, whose
/// graph classifies with the projection's threshold; a fixed 1e-6 refused every node
/// projected to a task's 1e-3 (pr2-two-hand, HPP's threshold). Thread-safe.
inline double membershipTolerance(const Graph& graph) {
  return std::max(1e-6, graph.projection().errorThreshold);
}

}  // namespace afford
