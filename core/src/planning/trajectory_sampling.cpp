#include "afford/planning/trajectory_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "afford/model/configuration.hpp"

namespace afford {

std::size_t sampleIndexAt(std::span<const double> times, double time) {
  if (std::isnan(time)) throw std::invalid_argument("the time is NaN");
  if (times.empty()) throw std::invalid_argument("the trajectory has no sample");
  const auto it = std::upper_bound(times.begin(), times.end(), time);
  return it == times.begin() ? 0 : static_cast<std::size_t>(it - times.begin()) - 1;
}

Vector configurationAt(const Model& model, std::span<const double> times,
                       std::span<const Vector> configurations, double time) {
  if (!std::isfinite(time))
    throw std::invalid_argument("time " + std::to_string(time) + " is not a finite number");
  if (times.empty()) throw std::invalid_argument("the trajectory has no sample");
  if (configurations.size() != times.size())
    throw std::invalid_argument("the trajectory has " + std::to_string(configurations.size()) +
                                " configurations for " + std::to_string(times.size()) +
                                " sample times");
  const double t = std::clamp(time, times.front(), times.back());
  const std::size_t k = sampleIndexAt(times, t);
  if (k + 1 >= times.size()) return configurations.back();
  const double t0 = times[k], t1 = times[k + 1];
  const double alpha = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
  return interpolate(model, configurations[k], configurations[k + 1], alpha);
}

}  // namespace afford
