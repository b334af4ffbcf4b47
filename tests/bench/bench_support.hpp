// Helpers shared by the planner benchmarks: the plugin registry loaded from the build's plugin
// folder (AFFORD_BENCH_PLUGIN_DIR, set per target) and summary statistics over seeds.
#pragma once

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "afford/planning/plugin.hpp"

namespace afford::bench {

inline PluginRegistry& registry() {
  static PluginRegistry r;
  static const bool loaded = [] {
    std::vector<std::string> errors;
    r.loadFolders({AFFORD_BENCH_PLUGIN_DIR}, &errors);
    for (const auto& e : errors) std::cerr << e << "\n";
    return true;
  }();
  (void)loaded;
  return r;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

inline double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace afford::bench
