/// @file statistics.hpp
/// Summary statistics over repeated runs (seeds), as planner benchmarks report them.
/// Thread safety: pure functions.
#pragma once

#include <vector>

namespace afford {

/// Arithmetic mean; 0 for an empty sample.
double mean(const std::vector<double>& values);
/// Median (mean of the two middle values for an even count); 0 for an empty sample.
double median(std::vector<double> values);

}  // namespace afford
