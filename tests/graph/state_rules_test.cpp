// Rules over whole grasp states (TaskModel::stateRules) with HPP's semantics: the first rule
// that applies to a complete grasp assignment decides, an assignment no rule applies to is
// left out, "" as a handle pattern means "holds nothing", "" as a gripper pattern selects no
// gripper. The states and transitions are checked against the romeo-placard rules applied to
// the handover cell (two grippers, a bar with two handles, like Romeo's hands and the placard).
#include <gtest/gtest.h>

#include <set>

#include "afford/cell/examples.hpp"
#include "afford/graph/state_rules.hpp"
#include "afford/planning/problem_builder.hpp"

namespace afford {
namespace {

std::shared_ptr<const Graph> graphOf(const CellDescription& cell) {
  ProblemOptions o;
  o.computeAcm = false;
  return buildProblem(cell, ImportOptions(), o)->graph;
}

std::set<std::string> graspStates(const Graph& g) {
  std::set<std::string> out;
  for (const State& s : g.states())
    if (!s.isWaypoint()) out.insert(s.name);
  return out;
}

TEST(StateRules, MatchCompleteAssignmentsFirstRuleDecidesDefaultRefuses) {
  const std::vector<std::string> grippers = {"romeo/r_hand", "romeo/l_hand"};
  const StateRuleMatcher rules(
      {{{"romeo/l_hand", "romeo/r_hand"}, {"placard/low", ""}, true},
       {{"romeo/l_hand", "romeo/r_hand"}, {"", "placard/high"}, true},
       {{"romeo/l_hand", "romeo/r_hand"}, {"placard/low", "placard/high"}, true}},
      grippers);
  // Held handles per gripper, in `grippers` order (r_hand, l_hand).
  EXPECT_FALSE(rules.allows({"", ""}));  // free: no rule applies
  EXPECT_EQ(rules.decidingRule({"", ""}), -1);
  EXPECT_TRUE(rules.allows({"", "placard/low"}));
  EXPECT_EQ(rules.decidingRule({"", "placard/low"}), 0);
  EXPECT_TRUE(rules.allows({"placard/high", ""}));
  EXPECT_EQ(rules.decidingRule({"placard/high", ""}), 1);
  EXPECT_TRUE(rules.allows({"placard/high", "placard/low"}));
  EXPECT_EQ(rules.decidingRule({"placard/high", "placard/low"}), 2);
  EXPECT_FALSE(rules.allows({"", "placard/high"}));  // left hand on the wrong handle
  EXPECT_FALSE(rules.allows({"placard/low", ""}));

  // Rule([""], [""], True) of the PR2 script: selects no gripper, so it applies everywhere.
  const StateRuleMatcher all({{{""}, {""}, true}}, grippers);
  EXPECT_TRUE(all.allows({"", ""}));
  EXPECT_TRUE(all.allows({"a/b", "c/d"}));
  // A forbidding rule before it wins; patterns are full matches.
  const StateRuleMatcher forbid({{{"romeo/.*"}, {"placard/.*"}, false}, {{""}, {""}, true}},
                                grippers);
  // Free: rule 0 needs every gripper on a placard handle, so it does not apply; rule 1 does.
  EXPECT_TRUE(forbid.allows({"", ""}));
  EXPECT_FALSE(forbid.allows({"placard/low", "placard/high"}));
  EXPECT_TRUE(forbid.allows({"placard/low", ""}));  // l_hand holds nothing: rule 0 does not apply
  EXPECT_TRUE(StateRuleMatcher({}, grippers).allows({"x", "y"}));
}

TEST(StateRules, BadRulesAreRefusedNamingTheRule) {
  const std::vector<std::string> grippers = {"a/g", "b/g"};
  EXPECT_THROW(StateRuleMatcher({{{"a/g"}, {}, true}}, grippers), std::invalid_argument);
  EXPECT_THROW(StateRuleMatcher({{{"("}, {""}, true}}, grippers), std::invalid_argument);
  EXPECT_THROW(StateRuleMatcher({{{"a/g"}, {"["}, true}}, grippers), std::invalid_argument);
  try {
    StateRuleMatcher({{{"a/.*", ".*/g"}, {"", ""}, true}}, grippers);
    FAIL() << "a gripper selected by two patterns";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'a/g' is selected by two patterns"), std::string::npos)
        << e.what();
  }
}

// The romeo-placard rules on handover: left_arm plays l_hand (end_a = low), right_arm r_hand
// (end_b = high). HPP's factory makes 3 states (free is excluded) and, between them, the two
// grasps that add the second hand, each through one pregrasp waypoint (the bar is held, so no
// placement waypoints): 3 + 2 states, 3 loops, 2 chains each way of 2 edges.
TEST(StateRules, RomeoPlacardRulesLeaveThreeStatesAndTheirTransitions) {
  CellDescription cell = exampleCell("handover");
  cell.task.stateRules = {
      {{"left_arm/gripper", "right_arm/gripper"}, {"bar/end_a", ""}, true},
      {{"left_arm/gripper", "right_arm/gripper"}, {"", "bar/end_b"}, true},
      {{"left_arm/gripper", "right_arm/gripper"}, {"bar/end_a", "bar/end_b"}, true}};
  cell.task.initialGrasps = {{"left_arm/gripper", "bar/end_a"}};
  cell.task.goalGrasps = {{"left_arm/gripper", "bar/end_a"}};
  cell.initialJointValues.erase("bar/root_joint");
  cell.goalJointValues.clear();
  const auto graph = graphOf(cell);
  EXPECT_EQ(graspStates(*graph),
            (std::set<std::string>{
                "left_arm/gripper grasps bar/end_a", "right_arm/gripper grasps bar/end_b",
                "left_arm/gripper grasps bar/end_a, right_arm/gripper grasps bar/end_b"}));
  EXPECT_EQ(graph->states().size(), 5u);
  EXPECT_EQ(graph->chains().size(), 4u);
  int loops = 0, chainEdges = 0;
  for (const Transition& t : graph->transitions()) {
    if (t.isLoop() && !t.isLevelSet()) ++loops;
    if (t.chain >= 0) ++chainEdges;
  }
  EXPECT_EQ(loops, 3);
  EXPECT_EQ(chainEdges, 8);
  // The free state is gone: a task starting there is refused.
  cell.task.initialGrasps.clear();
  EXPECT_THROW(graphOf(cell), std::invalid_argument);
}

TEST(StateRules, RulesLeavingNoStateAreRefused) {
  CellDescription cell = exampleCell("pick-place");
  cell.task.stateRules = {{{""}, {""}, false}};
  EXPECT_THROW(graphOf(cell), std::invalid_argument);
}

}  // namespace
}  // namespace afford
