#include "afford/planning/portfolio.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace afford {
namespace {

std::string loadedPlanners(const PluginRegistry& registry) {
  std::string s;
  for (const PluginInfo& p : registry.planners()) s += (s.empty() ? "" : ", ") + p.name;
  return s.empty() ? "none" : s;
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// "PLANNER.KEY=VALUE" → (PLANNER, "KEY=VALUE") when PLANNER is a loaded planner; otherwise
// ("", assignment): parameter names may themselves hold dots.
std::pair<std::string, std::string> splitTarget(const PluginRegistry& registry,
                                                const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string key = assignment.substr(0, eq);
  for (auto dot = key.find('.'); dot != std::string::npos; dot = key.find('.', dot + 1)) {
    const std::string planner = key.substr(0, dot);
    if (registry.hasPlanner(planner)) return {planner, assignment.substr(dot + 1)};
  }
  return {"", assignment};
}

}  // namespace

bool isPortfolio(const std::string& planner) {
  return planner == kPortfolioAuto || planner.find(',') != std::string::npos;
}

std::vector<std::string> portfolioMembers(const PluginRegistry& registry,
                                          const std::string& planner) {
  std::vector<std::string> members;
  if (planner == kPortfolioAuto) {
    for (const PluginInfo& p : registry.planners())
      if (p.origin == ModuleOrigin::BuiltIn) members.push_back(p.name);
    std::sort(members.begin(), members.end());
    if (members.empty())
      throw std::invalid_argument(
          "planner 'auto' races the built-in planners, and none is "
          "loaded (loaded: " +
          loadedPlanners(registry) + "); check the installation");
    return members;
  }
  std::stringstream items(planner);
  for (std::string item; std::getline(items, item, ',');) {
    item = trimmed(item);
    if (item.empty())
      throw std::invalid_argument("planner '" + planner +
                                  "': an empty name in the list (write names separated by "
                                  "commas, e.g. 'graph-search,mrrt')");
    if (item == kPortfolioAuto)
      throw std::invalid_argument("planner '" + planner +
                                  "': 'auto' already means every built-in planner; give it "
                                  "alone or list planners by name");
    if (std::find(members.begin(), members.end(), item) != members.end())
      throw std::invalid_argument("planner '" + planner + "' names '" + item +
                                  "' twice; give more --threads to run it several times");
    if (!registry.hasPlanner(item))
      throw std::invalid_argument("planner '" + item + "' is not loaded (loaded: " +
                                  loadedPlanners(registry) + ", or 'auto' for all built-in)");
    members.push_back(item);
  }
  if (planner.back() == ',')
    throw std::invalid_argument("planner '" + planner + "': the list ends with a comma");
  return members;
}

std::vector<RaceEntrant> raceEntrants(const PluginRegistry& registry,
                                      const SolveSettings& settings) {
  const std::vector<std::string> members = portfolioMembers(registry, settings.planner);
  const bool portfolio = isPortfolio(settings.planner);
  std::vector<std::vector<std::string>> routed(members.size());
  for (const std::string& a : settings.plannerParameters) {
    const auto [target, assignment] = splitTarget(registry, a);
    if (!target.empty()) {
      const auto it = std::find(members.begin(), members.end(), target);
      if (it == members.end())
        throw std::invalid_argument("parameter '" + a + "' is for planner '" + target +
                                    "', which does not race in '" + settings.planner + "'");
      routed[std::size_t(it - members.begin())].push_back(assignment);
      continue;
    }
    if (!portfolio) {
      routed.front().push_back(a);
      continue;
    }
    const std::string key = a.substr(0, a.find('='));
    bool taken = false;
    std::string declared;
    for (std::size_t m = 0; m < members.size(); ++m) {
      const ParameterSet params = registry.createPlanner(members[m])->parameters();
      if (params.has(key)) {
        routed[m].push_back(a);
        taken = true;
      }
      declared += "\n  " + members[m] + ":";
      for (const ParameterSpec& spec : params.specs()) declared += " " + spec.name;
    }
    if (!taken)
      throw std::invalid_argument("parameter '" + key + "' is declared by no planner of '" +
                                  settings.planner + "'; the racing planners declare:" + declared);
  }
  const int threads = std::max<int>(settings.threads, int(members.size()));
  std::vector<RaceEntrant> entrants;
  entrants.reserve(std::size_t(threads));
  for (int i = 0; i < threads; ++i) {
    const std::size_t m = std::size_t(i) % members.size();
    entrants.push_back({members[m], routed[m], settings.seed + std::uint64_t(i)});
  }
  return entrants;
}

}  // namespace afford
