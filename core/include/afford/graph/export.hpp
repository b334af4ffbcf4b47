/// @file export.hpp
/// Exports of a constraint graph: Graphviz DOT and a plain-text summary.
#pragma once

#include <string>

#include "afford/graph/graph.hpp"

namespace afford {

/// A `digraph`: one node per state (id "s<index>", label = name, tooltip = its validation
/// constraints; waypoint states dashed ellipses, grasp states boxes) and one edge per transition
/// (label = name and weight, tooltip = its parametrization; level-set edges bold, short
/// edges dashed).
std::string toDot(const Graph& graph);

/// Every state with its constraints and parametrization, then every transition with its kind,
/// ends, containing state, weight and constraints, then the waypoint chains.
std::string summary(const Graph& graph);

}  // namespace afford
