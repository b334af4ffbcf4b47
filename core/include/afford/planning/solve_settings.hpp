/// @file solve_settings.hpp
/// What a user chose for a solve: planner and optimizer plugins with their parameter
/// assignments, seed and limits. Scene files and project databases store it; the CLI and the
/// studio edit it. Parameter values are kept as the user wrote them ("KEY=VALUE") and checked
/// against the plugin's declared parameters when the solve is set up, so a project stays
/// readable when a plugin is absent on this machine.
///
/// Thread safety: plain value.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace afford {

struct SolveSettings {
  std::string planner = "mrrt";
  std::vector<std::string> plannerParameters;  ///< "KEY=VALUE", applied in order
  std::string optimizer = "shortcut";          ///< "none" for no optimization
  std::vector<std::string> optimizerParameters;
  std::uint64_t seed = 1;
  double timeLimit = 60.0;          ///< seconds, > 0
  std::int64_t maxIterations = -1;  ///< -1: no cap
  int threads = 1;                  ///< planners racing, >= 1
  bool operator==(const SolveSettings&) const = default;
};

/// Throws std::invalid_argument naming the field and value when a setting is out of range
/// (empty planner name, time limit not positive or NaN, threads < 1, max iterations < -1, an
/// assignment without '=').
void validate(const SolveSettings& settings);

}  // namespace afford
