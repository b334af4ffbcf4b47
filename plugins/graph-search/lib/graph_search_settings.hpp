/// @file graph_search_settings.hpp
/// The graph-search planner's parameters: one struct whose initializers are the defaults, bound
/// by name to the declared parameters (plugins/graph-search/README.md explains each).
#pragma once

#include <cstdint>

#include "afford/graph/graph.hpp"
#include "afford/planning/parameters.hpp"
#include "afford/planning/validation.hpp"

namespace afford::graph_search {

struct Settings {
  // Sequences.
  int maxSequenceLength = 40;
  bool levelSets = false;
  double failurePenalty = 1.0;
  double sequencePenalty = 1.0;
  int maxTransitionFailures = 20;
  // Waypoint solve.
  int waypointSolutions = 2;
  int restarts = 6;
  int newtonIterations = 80;
  // Legs.
  std::int64_t legIterations = 300;
  double range = 0.8;
  RestingObjects restingObjects = RestingObjects::Locked;
  ValidationMethod validation = ValidationMethod::Progressive;
  int hessianSamples = 20;
  double hessianBound = 10.0;
  double tolerance = 1e-4;
};

/// The declarations (names, ranges, help) bound to Settings' fields. Thread-safe.
const ParameterBindings<Settings>& settingsBindings();

}  // namespace afford::graph_search
