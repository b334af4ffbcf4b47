/// @file trajectory_sampling.hpp
/// Sampling a time-parametrized trajectory between its samples: the configuration at any time,
/// interpolated on the configuration space's Lie group (model/configuration.hpp `interpolate`:
/// SO(2) and SE(3) joints along their geodesics, not component-wise), and the sample interval
/// holding a time. What replay needs (the studio's timeline, `afford render --at`, contact
/// sheets) from the samples alone: a core Trajectory (time_parametrization.hpp) or a stored
/// run's (storage/run.hpp) give their `times` and `configurations`.
///
/// Preconditions shared by these functions: `times` does not decrease (a dwell of zero
/// duration may repeat a time) and `configurations` has one entry of model.nq values per time.
///
/// Thread safety: pure functions of their arguments.
#pragma once

#include <cstddef>
#include <span>

#include "afford/model/model.hpp"

namespace afford {

/// The index k of the last sample with times[k] <= time (0 when time is before the first
/// sample, the last index at or past the end; infinite times included). Throws
/// std::invalid_argument for an empty `times` or a NaN time. Complexity: O(log samples).
std::size_t sampleIndexAt(std::span<const double> times, double time);

/// The configuration at `time`, clamped to [times.front(), times.back()]: the Lie-group
/// interpolation between the samples around it (exactly a sample at its own time; at a
/// repeated time, the later sample). Throws std::invalid_argument for a non-finite time, no
/// sample, or `configurations` not of times.size() entries. Complexity: O(log samples + nq).
Vector configurationAt(const Model& model, std::span<const double> times,
                       std::span<const Vector> configurations, double time);

}  // namespace afford
