// The task's collision statements and preplacement distances as buildProblem applies them:
// margins and disabled pairs reach the problem's collision model (and with it every validator,
// the checker and the diagnostics), preplacement distances reach the graph's preplacement
// constraints per object and per contact.
#include <gtest/gtest.h>

#include <algorithm>

#include "afford/cell/examples.hpp"
#include "afford/constraints/functions.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/planning/problem_builder.hpp"

namespace afford {
namespace {

std::shared_ptr<const Problem> problemOf(const CellDescription& cell) {
  ProblemOptions o;
  o.computeAcm = false;
  return buildProblem(cell, ImportOptions(), o);
}

std::string messageOf(const CellDescription& cell) {
  try {
    problemOf(cell);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

int geometryOn(const Model& model, const std::string& link) {
  for (int i = 0; i < static_cast<int>(model.collisionGeometries.size()); ++i)
    if (model.collisionGeometries[i].name.rfind(link + "/", 0) == 0) return i;
  ADD_FAILURE() << "no geometry on " << link;
  return -1;
}

TEST(TaskCollision, MarginsAndDisabledPairsReachTheProblemsCollisionModel) {
  CellDescription cell = exampleCell("pick-place");
  cell.task.pairTypeMargins.robotEnvironment = 0.004;
  cell.task.marginOverrides = {{"arm", "box", 0.01}, {"arm/left_finger_link", "box", 0.002}};
  cell.task.disabledPairs = {{"arm/right_finger_link", "box/base_link"}};
  const auto problem = problemOf(cell);
  const CollisionModel& cm = *problem->collision;
  const Model& model = *problem->model;
  const int box = geometryOn(model, "box/base_link"),
            left = geometryOn(model, "arm/left_finger_link"),
            right = geometryOn(model, "arm/right_finger_link"),
            hand = geometryOn(model, "arm/hand_link"),
            table = geometryOn(model, "table/table_link");
  EXPECT_DOUBLE_EQ(cm.pairMargin(hand, box), 0.01);
  EXPECT_DOUBLE_EQ(cm.pairMargin(left, box), 0.002);
  EXPECT_DOUBLE_EQ(cm.pairMargin(hand, table), 0.004);
  EXPECT_EQ(cm.filter(right, box), PairFilter::Task);
  bool sawHandBox = false;
  for (const CollisionPair& p : cm.activePairs()) {
    EXPECT_DOUBLE_EQ(p.margin, cm.pairMargin(p.geometry1, p.geometry2));
    sawHandBox |= p.geometry1 == std::min(hand, box) && p.geometry2 == std::max(hand, box);
  }
  EXPECT_TRUE(sawHandBox);
}

TEST(TaskCollision, BadStatementsNameTheCellAndTheClosestName) {
  CellDescription cell = exampleCell("pick-place");
  cell.task.marginOverrides = {{"arm/left_fingr_link", "", 0.01}};
  EXPECT_NE(messageOf(cell).find("cell 'pick-place': margins"), std::string::npos);
  EXPECT_NE(messageOf(cell).find("did you mean 'arm/left_finger_link'?"), std::string::npos)
      << messageOf(cell);
  cell.task.marginOverrides.clear();
  cell.task.disabledPairs = {{"arm/hand_link", "tabel/table_link"}};
  EXPECT_NE(messageOf(cell).find("did you mean 'table/table_link'?"), std::string::npos)
      << messageOf(cell);
  cell.task.disabledPairs.clear();
  cell.task.preplacementDistances = {{"bx", "", 0.1}};
  EXPECT_NE(messageOf(cell).find("no object part 'bx' (did you mean 'box'?)"), std::string::npos)
      << messageOf(cell);
  cell.task.preplacementDistances = {{"box", "table/top", 0.1}};
  EXPECT_NE(messageOf(cell).find("'table/top' is not a contact of 'box'"), std::string::npos)
      << messageOf(cell);
  cell.task.preplacementDistances = {{"box", "", -0.1}};
  EXPECT_NE(messageOf(cell).find("distance -0.1 (must be finite and >= 0"), std::string::npos);
  cell.task.preplacementDistances = {{"box", "", 0.1}, {"box", "", 0.2}};
  EXPECT_NE(messageOf(cell).find("given twice"), std::string::npos);
}

/// Every distinct preplacement constraint of the graph's states.
std::vector<ImplicitPtr> preplacements(const Graph& graph) {
  std::vector<ImplicitPtr> out;
  for (const State& s : graph.states())
    for (const ImplicitPtr& c : s.constraints.implicitConstraints)
      if (c->name().rfind("preplacement ", 0) == 0 &&
          std::find(out.begin(), out.end(), c) == out.end())
        out.push_back(c);
  return out;
}

/// The height row (kTz: height above the support minus the lift) at q.
double heightRow(const Problem& problem, const ImplicitPtr& c, const Vector& q) {
  Data data(*problem.model);
  forwardKinematics(*problem.model, data, q);
  Vector out;
  c->function()->value(*problem.model, data, q, out);
  return out[ContactPlacement::kTz];
}

SE3 rootPose(const Model& model, const Vector& q, const std::string& joint) {
  Data data(model);
  forwardKinematics(model, data, q);
  return data.oMi[std::size_t(model.jointIndex(joint))];
}

TEST(TaskCollision, ThePreplacementConstraintLiftsTheObjectByItsDistance) {
  for (const auto& [statements, expected] :
       std::vector<std::pair<std::vector<PreplacementDistance>, double>>{
           {{}, GraphOptions().preplacementDistance},
           {{{"box", "", 0.12}}, 0.12},
           {{{"box", "", 0.2}, {"box", "box/bottom", 0.08}}, 0.08},  // the contact wins
       }) {
    SCOPED_TRACE(expected);
    CellDescription cell = exampleCell("pick-place");
    cell.task.preplacementDistances = statements;
    const auto problem = problemOf(cell);
    const auto found = preplacements(*problem->graph);
    ASSERT_EQ(found.size(), 1u);
    // The box rests on the table at the start: the height row is minus the lift.
    EXPECT_NEAR(heightRow(*problem, found[0], problem->initial), -expected, 1e-9);
    // Projected onto the preplacement, the box is lifted straight up by the distance.
    ConstraintSet set;
    set.add(found[0]);
    const Solver solver(problem->model, set, problem->projection);
    SolverData data(solver);
    Vector q = problem->initial;
    ASSERT_TRUE(solver.solve(data, q).converged());
    const SE3 before = rootPose(*problem->model, problem->initial, "box/root_joint");
    const SE3 after = rootPose(*problem->model, q, "box/root_joint");
    EXPECT_NEAR(after.t.z() - before.t.z(), expected, 1e-8);
    EXPECT_NEAR((after.t - before.t).head<2>().norm(), 0.0, 1e-8);
    EXPECT_TRUE(after.R.isApprox(before.R, 1e-8));
  }
  // Zero: no preplacement waypoint for that object.
  CellDescription cell = exampleCell("pick-place");
  cell.task.preplacementDistances = {{"box", "", 0.0}};
  EXPECT_TRUE(preplacements(*problemOf(cell)->graph).empty());
}

// The block of "flip" rests on its bottom face at the start and on its top face at the goal:
// a distance per contact lifts each face by its own distance.
TEST(TaskCollision, EachContactOfAnObjectGetsItsOwnPreplacementDistance) {
  CellDescription cell = exampleCell("flip");
  cell.task.preplacementDistances = {{"block", "", 0.07}, {"block", "block/bottom", 0.03}};
  const auto problem = problemOf(cell);
  const auto found = preplacements(*problem->graph);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(heightRow(*problem, found[0], problem->initial), -0.03, 1e-9);
  Vector goal = problem->initial;
  for (const auto& [joint, values] : cell.goalJointValues)
    setJointConfiguration(*problem->model, problem->model->jointIndex(joint), values, goal);
  EXPECT_NEAR(heightRow(*problem, found[0], goal), -0.07, 1e-9);
}

}  // namespace
}  // namespace afford
