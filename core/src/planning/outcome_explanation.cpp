#include "afford/planning/outcome_explanation.hpp"

#include <algorithm>
#include <sstream>

namespace afford {
namespace {

std::string statusInWords(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::TimeLimit:
      return "No path was found within the time limit.";
    case PlannerStatus::IterationLimit:
      return "No path was found within the iteration cap.";
    case PlannerStatus::Cancelled:
      return "The solve was cancelled before a path was found.";
    case PlannerStatus::InvalidStart:
      return "The initial configuration is invalid: it collides or lies in no state of the "
             "constraint graph (check the object poses and the joint values).";
    case PlannerStatus::InvalidGoal:
      return "The goal is invalid: no goal configuration satisfies the goal poses (check "
             "them against the contact surfaces).";
    case PlannerStatus::Solved:
      break;
  }
  return {};
}

// "1 leg" / "3 legs".
std::string count(std::int64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// The transitions tried that never succeeded, most tries first.
std::vector<const TransitionStatistics*> neverSucceeded(const PlannerStatistics& statistics) {
  std::vector<const TransitionStatistics*> failing;
  for (const auto& t : statistics.transitions)
    if (t.tries > 0 && t.successes == 0) failing.push_back(&t);
  std::stable_sort(failing.begin(), failing.end(),
                   [](const auto* a, const auto* b) { return a->tries > b->tries; });
  return failing;
}

std::string neverSucceededHead(std::size_t n, const char* what) {
  std::ostringstream head;
  head << n << " transition" << (n == 1 ? "" : "s") << " " << what << ":";
  return head.str();
}

// The extension counts of an RRT over the graph (mrrt's, and any planner's that fills only the
// per-transition statistics).
void explainExtensions(const PlannerStatistics& statistics, std::size_t maxItems,
                       std::vector<std::string>& lines) {
  const auto failing = neverSucceeded(statistics);
  if (failing.empty()) {
    if (!statistics.transitions.empty())
      lines.push_back(
          "Every transition that was tried succeeded at least once: the planner "
          "needs more time or iterations to connect them.");
    return;
  }
  lines.push_back(neverSucceededHead(failing.size(), failing.size() == 1
                                                         ? "was tried and never succeeded"
                                                         : "were tried and never succeeded"));
  for (std::size_t i = 0; i < failing.size() && i < maxItems; ++i) {
    const TransitionStatistics& t = *failing[i];
    const std::int64_t worst =
        std::max({t.projectionFailures, t.continuityFailures, t.collisionFailures});
    std::string cause;
    if (worst == 0)
      cause = "no failure was attributed to a cause";
    else if (worst == t.projectionFailures)
      cause =
          "mostly because its target could not be projected onto the constraints "
          "(unreachable grasp or placement)";
    else if (worst == t.collisionFailures)
      cause =
          "mostly because the motion collided (too little clearance around the handle or "
          "surface)";
    else
      cause = "mostly because the constrained path could not be certified continuous";
    std::ostringstream os;
    os << "'" << t.name << "': " << t.tries << " tries (" << t.projectionFailures << " projection, "
       << t.continuityFailures << " continuity, " << t.collisionFailures << " collision failures), "
       << cause << ".";
    lines.push_back(os.str());
  }
}

std::int64_t counter(const PlannerStatistics& statistics, const std::string& name) {
  for (const auto& [n, value] : statistics.counters)
    if (n == name) return value;
  return 0;
}

// graph-search: sequences, then one stacked waypoint solve per attempt, then legs
// (plugins/graph-search/README.md, "Statistics").
void explainGraphSearch(PlannerStatus status, const PlannerStatistics& statistics,
                        std::size_t maxItems, std::vector<std::string>& lines) {
  if (status == PlannerStatus::InvalidGoal) {
    lines.push_back(
        "graph-search also ends so when no sequence of states of the constraint graph leads "
        "from the start's state to a goal state (check the graph rules and the task's "
        "grasps).");
    return;
  }
  const std::int64_t sequences = counter(statistics, "sequences_tried");
  const std::int64_t visits = counter(statistics, "sequence_visits");
  const std::int64_t solves = counter(statistics, "waypoint_solves");
  const std::int64_t diverged = counter(statistics, "waypoint_solve_failures");
  const std::int64_t rejected = counter(statistics, "waypoint_rejections");
  const std::int64_t legs = counter(statistics, "legs_planned");
  const std::int64_t legFailures = counter(statistics, "leg_failures");
  if (sequences == 0) {
    lines.push_back("graph-search stopped before it tried a sequence of states.");
    return;
  }
  std::ostringstream tried;
  tried << "graph-search tried " << count(sequences, "sequence", "sequences") << " of states ("
        << count(visits, "visit", "visits") << ") and made "
        << count(solves, "waypoint solve", "waypoint solves");
  if (diverged + rejected > 0)
    tried << ": " << diverged << " did not converge, " << rejected
          << " converged to waypoints that collide, leave the joint bounds or leave their state";
  tried << ".";
  lines.push_back(tried.str());
  if (legs == 0) {
    if (diverged + rejected == 0)
      lines.push_back(
          "No leg was planned: the search stopped while it solved for the first waypoints "
          "(give it more time or iterations).");
    else if (diverged >= rejected)
      lines.push_back(
          "No leg was planned: the stacked waypoint solves ended in local minima (raise "
          "restarts or newton_iterations, or check that the grasps and placements of the "
          "sequence can be reached together).");
    else
      lines.push_back(
          "No leg was planned: the waypoints found collide or leave their states (an object or "
          "an arm is in the way at the sequence's grasps and placements; a longer sequence, "
          "with an intermediate placement, comes later in the search: give it more time or "
          "iterations).");
    return;
  }
  lines.push_back(count(legs, "leg was", "legs were") + " planned, " + std::to_string(legFailures) +
                  " of them failed (the leg's trees did not meet "
                  "within leg_iterations, or a level-set leg was invalid as a whole).");
  const auto failing = neverSucceeded(statistics);
  if (failing.empty()) {
    lines.push_back(
        "Every transition whose leg was tried was planned at least once: the goal needs a "
        "sequence or waypoint solution further down the search (more time or iterations).");
    return;
  }
  lines.push_back(neverSucceededHead(failing.size(), failing.size() == 1
                                                         ? "had its legs tried and never planned"
                                                         : "had their legs tried and never "
                                                           "planned"));
  for (std::size_t i = 0; i < failing.size() && i < maxItems; ++i)
    lines.push_back("'" + failing[i]->name + "': " +
                    count(failing[i]->tries, "leg tried", "legs tried") + ", none planned.");
}

}  // namespace

std::vector<std::string> explainOutcome(PlannerStatus status, const std::string& planner,
                                        const PlannerStatistics& statistics, std::size_t maxItems) {
  std::vector<std::string> lines;
  if (status == PlannerStatus::Solved) return lines;
  lines.push_back(statusInWords(status));
  if (planner == "graph-search")
    explainGraphSearch(status, statistics, maxItems, lines);
  else
    explainExtensions(statistics, maxItems, lines);
  return lines;
}

}  // namespace afford
