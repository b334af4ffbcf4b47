/// @file portfolio.hpp
/// A planner portfolio: several planner plugins race on one problem, the first solution wins.
/// A solve's planner setting names one planner ("mrrt"), every built-in planner ("auto"), or a
/// comma-separated list of planners ("graph-search,mrrt"). Racing different algorithms pays
/// because their run times on one problem differ by orders of magnitude from problem to problem
/// (StatesPathFinder vs Manipulation-RRT on HPP's benchmarks), and which is faster is not known
/// in advance.
///
/// Thread i runs member i mod n with seed baseSeed + i; a portfolio runs at least one thread
/// per member. The winning (planner, seed) is recorded with the run, so a raced run is
/// replayed exactly by solving with that planner and seed on one thread.
///
/// Parameter assignments: "PLANNER.KEY=VALUE" goes to that member only; "KEY=VALUE" goes to
/// every member that declares KEY (to the planner itself for a single planner).
///
/// Thread safety: free functions over a registry that is no longer being filled.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "afford/planning/plugin.hpp"
#include "afford/planning/solve_settings.hpp"

namespace afford {

/// The planner setting that names every built-in planner.
inline constexpr const char* kPortfolioAuto = "auto";

/// One racing planner: the plugin, the assignments meant for it, its seed.
struct RaceEntrant {
  std::string planner;
  std::vector<std::string> assignments;  ///< "KEY=VALUE", applied in order
  std::uint64_t seed = 0;
  bool operator==(const RaceEntrant&) const = default;
};

/// Whether `planner` names several planners ("auto" or a comma-separated list).
bool isPortfolio(const std::string& planner);

/// The planners `planner` names: itself; for "auto" the registry's built-in planners in name
/// order; for a list, its items in the order given. Throws std::invalid_argument naming the
/// item when one is empty, repeated or not loaded (listing the loaded planners), and when
/// "auto" finds no built-in planner.
std::vector<std::string> portfolioMembers(const PluginRegistry& registry,
                                          const std::string& planner);

/// The entrants of a solve with `settings`: max(threads, members) threads, thread i runs member
/// i mod n with seed settings.seed + i and the assignments routed to it (file comment). Throws
/// std::invalid_argument as portfolioMembers, for "PLANNER.KEY=VALUE" naming a planner that
/// does not race, and in a portfolio for a KEY no member declares (listing each member's
/// parameters); the values themselves are checked when the planners are set up.
std::vector<RaceEntrant> raceEntrants(const PluginRegistry& registry,
                                      const SolveSettings& settings);

}  // namespace afford
