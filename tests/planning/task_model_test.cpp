// The task model of a cell (CellDescription::task) as buildProblem states it: initial and goal
// in grasp states, a complete goal configuration projected onto its state and refused above
// the tolerance, locked joints in every or in chosen states, projection settings.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/graph/grasp_state.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/problem_builder.hpp"

namespace afford {
namespace {

std::shared_ptr<const Problem> problemOf(const CellDescription& cell) {
  ProblemOptions o;
  o.computeAcm = false;
  return buildProblem(cell, ImportOptions(), o);
}

bool hasConstraintOn(const ConstraintSet& set, const Model& model, const std::string& joint) {
  const ConstraintSet lock = lockedJoint(model, joint);
  const std::string& name = lock.implicitConstraints.front()->name();
  return std::any_of(set.implicitConstraints.begin(), set.implicitConstraints.end(),
                     [&](const ImplicitPtr& c) { return c->name() == name; });
}

std::string messageOf(const CellDescription& cell) {
  try {
    problemOf(cell);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TaskModel, AnInitialHeldObjectWithoutAPoseIsPutInItsGripper) {
  CellDescription cell = exampleCell("pick-place");
  cell.initialJointValues.erase("box/root_joint");
  cell.task.initialGrasps = {{"arm/gripper", "box/top"}};
  const auto problem = problemOf(cell);
  const Graph& graph = *problem->graph;
  const auto s = graph.stateOf(problem->initial, 1e-6, false);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(graph.state(*s).name, "arm/gripper grasps box/top");
  EXPECT_EQ(*s, graspStateOf(graph, cell.task.initialGrasps));
  // The grasp is explicit (the box follows the gripper): the arm joints the cell gives stay.
  EXPECT_LT(problem->initialProjectionDistance, 1e-9);
  const Cell built = buildCell(cell, ImportOptions());
  const Model& m = *problem->model;
  const Joint& elbow = m.joints[m.jointIndex("arm/elbow_joint")];
  EXPECT_DOUBLE_EQ(problem->initial[elbow.idxQ], built.initialConfiguration[elbow.idxQ]);
}

TEST(TaskModel, GraspStatesAreNamedByTheirGraspsBothWays) {
  const auto problem = problemOf(exampleCell("pick-place"));
  const Graph& graph = *problem->graph;
  for (StateIndex s = 0; s < static_cast<StateIndex>(graph.states().size()); ++s) {
    if (graph.state(s).isWaypoint()) continue;
    EXPECT_EQ(graspStateOf(graph, graspsOf(graph, s)), s) << graph.state(s).name;
  }
  EXPECT_THROW(graspStateOf(graph, {{"arm/gripper", "box/nothing"}}), std::invalid_argument);
  EXPECT_THROW(graspStateOf(graph, {{"arm/hand", "box/top"}}), std::invalid_argument);
}

TEST(TaskModel, AGoalStateTheRulesExcludeIsRefusedWithTheStatesTheyLeave) {
  CellDescription cell = exampleCell("pick-place");
  cell.graphRules = {{".*", "box/top", false}};
  cell.task.goalGrasps = {{"arm/gripper", "box/top"}};
  const std::string message = messageOf(cell);
  EXPECT_NE(message.find("goal state"), std::string::npos) << message;
  EXPECT_NE(message.find("arm/gripper holds box/top"), std::string::npos) << message;
  EXPECT_NE(message.find("'arm/gripper grasps box/side_x_minus'"), std::string::npos) << message;
}

TEST(TaskModel, AGoalStateMakesGoalsGeneratedThere) {
  CellDescription cell = exampleCell("pick-place");
  cell.task.goalGrasps = {{"arm/gripper", "box/top"}};
  const auto problem = problemOf(cell);
  ASSERT_EQ(problem->goalStates.size(), 1u);
  EXPECT_EQ(problem->graph->state(problem->goalStates[0]).name, "arm/gripper grasps box/top");
  EXPECT_TRUE(generatesGoals(*problem));
  EXPECT_EQ(goalGenerationStates(*problem), problem->goalStates);
  // Without goal grasps: the grasp-free state, as before.
  const auto plain = problemOf(exampleCell("pick-place"));
  ASSERT_EQ(goalGenerationStates(*plain).size(), 1u);
  EXPECT_EQ(plain->graph->state(goalGenerationStates(*plain)[0]).name, "free");
}

TEST(TaskModel, ACompleteGoalConfigurationIsProjectedAndRefusedAboveTheTolerance) {
  CellDescription cell = exampleCell("pick-place");
  std::vector<double> raised = cell.goalJointValues.at("box/root_joint");
  raised[2] += 0.002;  // 2 mm above the table: the placement pulls it down
  cell.goalJointValues.clear();
  cell.task.goalConfiguration["box/root_joint"] = raised;
  cell.task.projectionTolerance = 1e-3;
  const std::string message = messageOf(cell);
  EXPECT_NE(message.find("projection tolerance"), std::string::npos) << message;
  EXPECT_NE(message.find("box/root_joint"), std::string::npos) << message;

  cell.task.projectionTolerance = 5e-3;
  const auto problem = problemOf(cell);
  EXPECT_NEAR(problem->goalProjectionDistance, 0.002, 1e-6);
  ASSERT_EQ(problem->goalConfigurations.size(), 1u);
  EXPECT_TRUE(problem->goalStates.empty());
  EXPECT_FALSE(generatesGoals(*problem));  // the goal is that configuration
  const Model& m = *problem->model;
  const Joint& box = m.joints[m.jointIndex("box/root_joint")];
  EXPECT_NEAR(problem->goalConfigurations[0][box.idxQ + 2], raised[2] - 0.002, 1e-6);
  const auto s = problem->graph->stateOf(problem->goalConfigurations[0], 1e-6, false);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(problem->graph->state(*s).name, "free");
}

TEST(TaskModel, JointsLockedInEveryStateAreConstraintsAndParametersEverywhere) {
  CellDescription cell = exampleCell("pick-place");
  cell.task.lockedJoints = {{"arm/left_finger_joint", {0.03}, {}}};
  const auto problem = problemOf(cell);
  const Model& m = *problem->model;
  const Graph& graph = *problem->graph;
  for (const State& s : graph.states()) {
    EXPECT_TRUE(hasConstraintOn(s.constraints, m, "arm/left_finger_joint")) << s.name;
    EXPECT_TRUE(hasConstraintOn(s.parametrization, m, "arm/left_finger_joint")) << s.name;
  }
  for (const Transition& t : graph.transitions())
    EXPECT_TRUE(hasConstraintOn(t.pathConstraints, m, "arm/left_finger_joint")) << t.name;
  const Joint& finger = m.joints[m.jointIndex("arm/left_finger_joint")];
  EXPECT_DOUBLE_EQ(problem->initial[finger.idxQ], 0.03);
  EXPECT_EQ(problem->lockedJointValues.at("arm/left_finger_joint"), std::vector<double>{0.03});
  // A goal generated the way planners do keeps the locked value.
  std::mt19937_64 rng(3);
  Vector q = randomConfiguration(m, rng);
  applyGoalJointValues(*problem, q);
  EXPECT_DOUBLE_EQ(q[finger.idxQ], 0.03);
}

TEST(TaskModel, JointsLockedInChosenStatesAreFreeElsewhere) {
  CellDescription cell = exampleCell("pick-place");
  cell.task.lockedJoints = {{"arm/wrist_3_joint", {0.2}, {"arm/gripper grasps box/top"}}};
  const auto problem = problemOf(cell);
  const Model& m = *problem->model;
  const Graph& graph = *problem->graph;
  const State& held = graph.state(*graph.findState("arm/gripper grasps box/top"));
  EXPECT_TRUE(hasConstraintOn(held.constraints, m, "arm/wrist_3_joint"));
  EXPECT_TRUE(hasConstraintOn(
      graph.transition(*graph.findTransition("loop | arm/gripper grasps box/top")).pathConstraints,
      m, "arm/wrist_3_joint"));
  EXPECT_FALSE(
      hasConstraintOn(graph.state(*graph.findState("free")).constraints, m, "arm/wrist_3_joint"));
  EXPECT_FALSE(hasConstraintOn(graph.transition(*graph.findTransition("loop | f")).pathConstraints,
                               m, "arm/wrist_3_joint"));
  // Not locked in the initial (free) or goal (free) state: its value is the cell's own (only
  // the gripper's fingers are locked everywhere, open while planning).
  EXPECT_EQ(problem->lockedJointValues.count("arm/wrist_3_joint"), 0u);
  for (const auto& [joint, values] : problem->lockedJointValues)
    EXPECT_EQ(joint, "arm/left_finger_joint");
}

TEST(TaskModel, BadLocksAndSettingsAreRefusedNamingTheValue) {
  CellDescription cell = exampleCell("pick-place");
  cell.task.lockedJoints = {{"arm/left_finger_joint", {0.2}, {}}};  // limits [0, 0.05]
  std::string message = messageOf(cell);
  EXPECT_NE(message.find("outside its limits"), std::string::npos) << message;
  EXPECT_NE(message.find("arm/left_finger_joint"), std::string::npos) << message;

  cell.task.lockedJoints = {{"arm/left_finger_joint", {0.02}, {"no such state"}}};
  message = messageOf(cell);
  EXPECT_NE(message.find("no grasp state named 'no such state'"), std::string::npos) << message;

  cell.task.lockedJoints = {{"arm/no_joint", {0.0}, {}}};
  EXPECT_NE(messageOf(cell).find("arm/no_joint"), std::string::npos);

  cell.task.lockedJoints.clear();
  cell.task.errorThreshold = 0.0;
  EXPECT_NE(messageOf(cell).find("error threshold"), std::string::npos);
  cell.task.errorThreshold = 1e-4;
  cell.task.maxProjectionIterations = 40;
  const auto problem = problemOf(cell);
  EXPECT_EQ(problem->projection.errorThreshold, 1e-4);
  EXPECT_EQ(problem->projection.maxIterations, 40);
}

// The task's Newton setting reaches every solver the graph makes, so a planner that asks the
// graph for its solvers cannot forget it; a setting a caller gives still wins.
TEST(TaskModel, TheProjectionSettingReachesEverySolverOfTheGraph) {
  CellDescription cell = exampleCell("flip");
  cell.task.errorThreshold = 3e-7;
  cell.task.maxProjectionIterations = 17;
  const auto problem = problemOf(cell);
  const Graph& graph = *problem->graph;
  auto expectTaskSetting = [](const Solver& solver, const std::string& what) {
    EXPECT_EQ(solver.options().errorThreshold, 3e-7) << what;
    EXPECT_EQ(solver.options().maxIterations, 17) << what;
  };
  EXPECT_EQ(graph.projection().errorThreshold, 3e-7);
  for (StateIndex s = 0; s < StateIndex(graph.states().size()); ++s)
    expectTaskSetting(graph.stateSolver(s), "state " + graph.state(s).name);
  int levelSets = 0;
  for (TransitionIndex t = 0; t < TransitionIndex(graph.transitions().size()); ++t) {
    const std::string name = graph.transition(t).name;
    expectTaskSetting(graph.pathSolver(t), "path of " + name);
    expectTaskSetting(graph.pathSolver(t, &problem->initial, std::nullopt, RestingObjects::Locked),
                      "locked path of " + name);
    expectTaskSetting(graph.targetSolver(t, &problem->initial), "target of " + name);
    if (graph.transition(t).levelSet) {
      ++levelSets;
      expectTaskSetting(graph.levelSetSolver(t, problem->initial, problem->initial),
                        "level set of " + name);
    }
  }
  EXPECT_GT(levelSets, 0) << "flip has level-set transitions: the test needs one";
  SolverOptions mine;
  mine.maxIterations = 3;
  EXPECT_EQ(graph.pathSolver(0, nullptr, mine).options().maxIterations, 3);

  // The defaults when the task says nothing.
  const auto plain = problemOf(exampleCell("flip"));
  EXPECT_EQ(plain->graph->projection().maxIterations, SolverOptions().maxIterations);
  EXPECT_EQ(plain->graph->pathSolver(0).options().errorThreshold, SolverOptions().errorThreshold);
}

}  // namespace
}  // namespace afford
