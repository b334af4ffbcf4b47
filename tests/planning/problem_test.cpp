#include <gtest/gtest.h>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/problem_builder.hpp"

namespace afford {
namespace {

TEST(ProblemBuilder, EveryExampleGivesAProblemWhoseStartIsInAGraspFreeState) {
  for (const ExampleInfo& e : listExamples()) {
    SCOPED_TRACE(e.name);
    ProblemOptions o;
    o.acm.samples = 300;
    const auto problem = buildProblem(exampleCell(e.name), ImportOptions(), o);
    ASSERT_TRUE(problem->graph);
    EXPECT_GT(problem->graph->states().size(), 1u);
    EXPECT_FALSE(problem->goalJointValues.empty());
    const auto s = problem->graph->stateOf(problem->initial, 1e-6, false);
    ASSERT_TRUE(s.has_value()) << "initial configuration in no state";
    EXPECT_EQ(problem->graph->state(*s).name, "free");
    std::cout << e.name << ": " << problem->graph->numberOfGraspStates() << " grasp states, "
              << problem->graph->states().size() << " states, "
              << problem->graph->transitions().size() << " transitions, "
              << problem->graph->chains().size() << " chains\n";
  }
}

TEST(ProblemBuilder, GoalConfigurationFromInitialAppliesTheGoalValues) {
  ProblemOptions o;
  o.computeAcm = false;
  o.goalConfigurationFromInitial = true;
  const CellDescription cell = exampleCell("pick-place");
  const auto problem = buildProblem(cell, ImportOptions(), o);
  ASSERT_EQ(problem->goalConfigurations.size(), 1u);
  const Model& m = *problem->model;
  for (const auto& [joint, values] : cell.goalJointValues) {
    const Joint& j = m.joints[m.jointIndex(joint)];
    ASSERT_EQ(j.type, JointType::Floating);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(problem->goalConfigurations[0][j.idxQ + k], values[k], 1e-15);
  }
}

TEST(ProblemBuilder, SwapStartAndGoalLieInDifferentLeavesOfTheTransit) {
  // The boxes exchange pads A and B: a transit (boxes fixed) must not connect start and goal,
  // so the placement parameters must differ although each box is centred on a pad both times.
  ProblemOptions o;
  o.computeAcm = false;
  o.goalConfigurationFromInitial = true;
  const auto problem = buildProblem(exampleCell("swap"), ImportOptions(), o);
  const Graph& g = *problem->graph;
  const StateIndex free = *g.findState("free");
  const Transition* loop = nullptr;
  for (TransitionIndex t : g.outgoing(free))
    if (g.transition(t).isLoop()) loop = &g.transition(t);
  ASSERT_NE(loop, nullptr);
  const auto a = g.leafOf(loop->parametrization, problem->initial);
  const auto b = g.leafOf(loop->parametrization, problem->goalConfigurations[0]);
  ASSERT_EQ(a.size(), b.size());
  double gap = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) gap = std::max(gap, (a[k] - b[k]).norm());
  EXPECT_GT(gap, 0.05) << "start and goal in the same transit leaf";
}

TEST(ProblemBuilder, UnknownGoalJointIsRefusedNamingIt) {
  CellDescription cell = exampleCell("pick-place");
  cell.goalJointValues["nobody/root_joint"] = {0, 0, 0, 0, 0, 0, 1};
  ProblemOptions o;
  o.computeAcm = false;
  try {
    buildProblem(cell, ImportOptions(), o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nobody/root_joint"), std::string::npos);
  }
}

}  // namespace
}  // namespace afford
