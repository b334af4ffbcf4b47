// Helpers shared by the planner benchmarks: the plugin registry loaded from the build's plugin
// folder (AFFORD_BENCH_PLUGIN_DIR, set per target) and summary statistics over seeds.
#pragma once

#include <iostream>
#include <string>
#include <vector>

#include "afford/math/statistics.hpp"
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

// The statistics over seeds come from core (also used by `afford bench`).
using afford::mean;
using afford::median;

}  // namespace afford::bench
