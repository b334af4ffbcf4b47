// The words of an unsolved solve (planning/outcome_explanation.hpp), per planner: mrrt's
// per-transition extension counts and graph-search's sequences, waypoint solves and legs, on
// statistics made here (each number must reach the text) and on real runs of both plugins from
// the build tree, stopped by a small iteration cap (deterministic for their seed).
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "afford/planning/outcome_explanation.hpp"
#include "afford/planning/plugin.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

bool mentions(const std::vector<std::string>& lines, const std::string& text) {
  return joined(lines).find(text) != std::string::npos;
}

TransitionStatistics transition(const std::string& name, std::int64_t tries,
                                std::int64_t projection, std::int64_t continuity,
                                std::int64_t collision, std::int64_t successes) {
  return {name, tries, projection, continuity, collision, successes};
}

PlannerStatistics graphSearchStatistics(std::int64_t sequences, std::int64_t solves,
                                        std::int64_t diverged, std::int64_t rejected,
                                        std::int64_t legs, std::int64_t legFailures) {
  PlannerStatistics st;
  st.counters = {{"sequences_tried", sequences},    {"sequence_visits", sequences + 1},
                 {"waypoint_solves", solves},       {"waypoint_solve_failures", diverged},
                 {"waypoint_rejections", rejected}, {"legs_planned", legs},
                 {"leg_failures", legFailures}};
  return st;
}

TEST(OutcomeExplanation, ASolvedRunNeedsNoWords) {
  EXPECT_TRUE(explainOutcome(PlannerStatus::Solved, "mrrt", PlannerStatistics()).empty());
  EXPECT_TRUE(explainOutcome(PlannerStatus::Solved, "graph-search", PlannerStatistics()).empty());
}

TEST(OutcomeExplanation, MrrtListsTheTransitionsNeverExtendedWithTheirDominantCause) {
  PlannerStatistics st;
  st.transitions = {transition("grasp", 5, 4, 1, 0, 0), transition("carry", 9, 1, 1, 7, 0),
                    transition("loop", 30, 0, 0, 2, 28), transition("untried", 0, 0, 0, 0, 0)};
  const auto lines = explainOutcome(PlannerStatus::TimeLimit, "mrrt", st);
  ASSERT_EQ(lines.size(), 4u) << joined(lines);
  EXPECT_EQ(lines[0], "No path was found within the time limit.");
  EXPECT_EQ(lines[1], "2 transitions were tried and never succeeded:");
  // Most tries first, each with its counts and the cause that dominates.
  EXPECT_EQ(lines[2].rfind("'carry': 9 tries (1 projection, 1 continuity, 7 collision", 0), 0u)
      << lines[2];
  EXPECT_NE(lines[2].find("the motion collided"), std::string::npos);
  EXPECT_EQ(lines[3].rfind("'grasp': 5 tries (4 projection", 0), 0u) << lines[3];
  EXPECT_NE(lines[3].find("could not be projected"), std::string::npos);
  // At most maxItems transitions.
  EXPECT_EQ(explainOutcome(PlannerStatus::TimeLimit, "mrrt", st, 1).size(), 3u);
  // Everything tried was extended once: more time.
  st.transitions = {transition("loop", 30, 0, 0, 2, 28)};
  EXPECT_TRUE(mentions(explainOutcome(PlannerStatus::IterationLimit, "mrrt", st),
                       "Every transition that was tried succeeded at least once"));
}

TEST(OutcomeExplanation, GraphSearchSaysWhereItsSequencesStoppedNotMrrtsWords) {
  // Waypoint solves that never converged: no leg at all.
  const auto minima = explainOutcome(PlannerStatus::TimeLimit, "graph-search",
                                     graphSearchStatistics(3, 40, 31, 9, 0, 0));
  EXPECT_EQ(minima[0], "No path was found within the time limit.");
  EXPECT_TRUE(mentions(minima,
                       "graph-search tried 3 sequences of states (4 visits) and made 40 waypoint "
                       "solves: 31 did not converge, 9 converged to waypoints that collide"))
      << joined(minima);
  EXPECT_TRUE(mentions(minima,
                       "No leg was planned: the stacked waypoint solves ended in local "
                       "minima"))
      << joined(minima);
  EXPECT_FALSE(mentions(minima, "Every transition that was tried")) << joined(minima);
  // Waypoints found but refused, mostly: they collide.
  const auto colliding = explainOutcome(PlannerStatus::TimeLimit, "graph-search",
                                        graphSearchStatistics(2, 12, 2, 10, 0, 0));
  EXPECT_TRUE(mentions(colliding, "No leg was planned: the waypoints found collide"))
      << joined(colliding);
  // Legs planned, and the transitions whose legs never were.
  PlannerStatistics legs = graphSearchStatistics(1, 2, 0, 0, 5, 4);
  legs.transitions = {transition("approach", 1, 0, 0, 0, 1), transition("carry", 3, 0, 0, 3, 0),
                      transition("place", 1, 0, 0, 1, 0)};
  const auto failedLegs = explainOutcome(PlannerStatus::IterationLimit, "graph-search", legs);
  EXPECT_TRUE(mentions(failedLegs, "5 legs were planned, 4 of them failed")) << joined(failedLegs);
  EXPECT_TRUE(mentions(failedLegs, "2 transitions had their legs tried and never planned:"));
  EXPECT_TRUE(mentions(failedLegs, "'carry': 3 legs tried, none planned."));
  EXPECT_TRUE(mentions(failedLegs, "'place': 1 leg tried, none planned."));
  EXPECT_LT(joined(failedLegs).find("'carry'"), joined(failedLegs).find("'place'"));
  EXPECT_FALSE(mentions(failedLegs, "collided")) << joined(failedLegs);
  // Every leg tried was planned once: later sequences are needed.
  PlannerStatistics planned = graphSearchStatistics(1, 2, 0, 0, 2, 0);
  planned.transitions = {transition("approach", 2, 0, 0, 0, 2)};
  EXPECT_TRUE(mentions(explainOutcome(PlannerStatus::IterationLimit, "graph-search", planned),
                       "Every transition whose leg was tried was planned at least once"));
  // No sequence leads to the goal: the graph is named as a possible reason.
  EXPECT_TRUE(
      mentions(explainOutcome(PlannerStatus::InvalidGoal, "graph-search", PlannerStatistics()),
               "no sequence of states of the constraint graph leads"));
}

PluginRegistry& registry() {
  static PluginRegistry r;
  static const bool loaded = [] {
    std::vector<std::string> errors;
    r.loadFolders({AFFORD_BUILD_PLUGIN_DIR}, &errors);
    for (const auto& e : errors) std::cerr << e << "\n";
    return true;
  }();
  (void)loaded;
  return r;
}

PlannerStatistics stoppedRun(const std::string& planner, const std::string& example,
                             std::int64_t iterations, PlannerStatus& status) {
  auto p = registry().createPlanner(planner);
  p->setup(test::cachedExampleProblem(example, 200), 1);
  StopCondition stop;
  stop.maxIterations = iterations;
  stop.timeLimit = 50.0;  // a guard for a loaded machine; the iteration cap decides
  status = p->solve(stop);
  return p->statistics();
}

std::int64_t counter(const PlannerStatistics& st, const std::string& name) {
  for (const auto& [n, v] : st.counters)
    if (n == name) return v;
  ADD_FAILURE() << "no counter " << name;
  return -1;
}

TEST(OutcomeExplanation, ARealGraphSearchRunStoppedEarlyIsExplainedByItsCounters) {
  ASSERT_TRUE(registry().hasPlanner("graph-search"));
  PlannerStatus status = PlannerStatus::Solved;
  const PlannerStatistics st = stoppedRun("graph-search", "pick-place", 1, status);
  ASSERT_EQ(status, PlannerStatus::IterationLimit);
  const auto lines = explainOutcome(status, "graph-search", st);
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines[0], "No path was found within the iteration cap.");
  const std::int64_t sequences = counter(st, "sequences_tried");
  const std::int64_t solves = counter(st, "waypoint_solves");
  EXPECT_EQ(lines[1].rfind("graph-search tried " + std::to_string(sequences) + " sequence", 0), 0u)
      << lines[1];
  EXPECT_NE(lines[1].find("made " + std::to_string(solves) + " waypoint solve"), std::string::npos)
      << lines[1];
  EXPECT_EQ(counter(st, "legs_planned"), 0);
  EXPECT_TRUE(mentions(lines, "No leg was planned")) << joined(lines);
  EXPECT_FALSE(mentions(lines, "Every transition that was tried")) << joined(lines);
}

TEST(OutcomeExplanation, ARealMrrtRunStoppedEarlyIsExplainedByItsTransitionCounts) {
  ASSERT_TRUE(registry().hasPlanner("mrrt"));
  PlannerStatus status = PlannerStatus::Solved;
  const PlannerStatistics st = stoppedRun("mrrt", "swap", 20, status);
  ASSERT_EQ(status, PlannerStatus::IterationLimit);
  const auto lines = explainOutcome(status, "mrrt", st);
  ASSERT_GE(lines.size(), 2u) << joined(lines);
  EXPECT_EQ(lines[0], "No path was found within the iteration cap.");
  std::size_t never = 0;
  for (const auto& t : st.transitions) never += t.tries > 0 && t.successes == 0;
  if (never == 0) {
    EXPECT_TRUE(mentions(lines, "Every transition that was tried succeeded at least once"));
  } else {
    EXPECT_EQ(lines[1].rfind(std::to_string(never) + " transition", 0), 0u) << lines[1];
    EXPECT_EQ(lines.size(), 2 + std::min<std::size_t>(never, 8));
  }
  EXPECT_FALSE(mentions(lines, "graph-search")) << joined(lines);
}

}  // namespace
}  // namespace afford
