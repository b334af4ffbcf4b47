/// @file mrrt_settings.hpp
/// The mrrt planner's parameters: one struct whose initializers are the defaults, bound by name
/// to the declared parameters (plugins/mrrt/README.md explains each).
#pragma once

#include <cstdint>

#include "afford/constraints/solver.hpp"
#include "afford/graph/graph.hpp"
#include "afford/planning/parameters.hpp"
#include "afford/planning/validation.hpp"

namespace afford::mrrt {

enum class Waypoints { Chain, Edge };
enum class Projector { Progressive, Dichotomy };

struct Settings {
  double range = 0.8;
  double goalBias = 0.1;
  std::int64_t maxNodes = 20000;
  bool leafTracking = true;
  double levelSetProbability = 1.0;
  bool followLevelSets = true;
  double leafFirst = 0.0;
  double goalLeafBias = 0.5;
  Waypoints waypoints = Waypoints::Chain;
  RestingObjects restingObjects = RestingObjects::Locked;
  Projector projector = Projector::Progressive;
  ValidationMethod validation = ValidationMethod::Progressive;
  int connectAttempts = 4;
  int goalConfigurations = 2;
  std::int64_t goalPeriod = 500;
  int hessianSamples = 20;
  double hessianBound = 10.0;
  double tolerance = 1e-4;
};

/// The declarations (names, ranges, help) bound to Settings' fields. Thread-safe.
const ParameterBindings<Settings>& settingsBindings();

}  // namespace afford::mrrt
