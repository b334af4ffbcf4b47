// Task diagnostics: the built-in examples get no Error (their Info findings are listed), each
// check fires on a cell broken in one way and names the objects concerned, and the same seed
// gives the same findings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/planning/diagnostics.hpp"
#include "afford/planning/problem_builder.hpp"

namespace afford {
namespace {

std::shared_ptr<const Problem> problemOf(const CellDescription& cell) {
  ProblemOptions po;
  po.acm.samples = 500;  // the self-collision matrix, as afford solve samples it
  return buildProblem(cell, ImportOptions(), po);
}

CellDiagnosis run(const CellDescription& cell, const DiagnosticOptions& o = {}) {
  return diagnoseCell(cell, problemOf, o);
}

std::string listing(const std::vector<Diagnostic>& list) {
  std::string out;
  for (const Diagnostic& d : list) out += toString(d) + "\n";
  return out;
}

const Diagnostic* find(const std::vector<Diagnostic>& list, const std::string& code) {
  const auto it =
      std::find_if(list.begin(), list.end(), [&](const Diagnostic& d) { return d.code == code; });
  return it == list.end() ? nullptr : &*it;
}

bool names(const Diagnostic& d, const std::string& subject) {
  return std::find(d.subjects.begin(), d.subjects.end(), subject) != d.subjects.end() &&
         d.message.find(subject) != std::string::npos;
}

/// Expects a finding `code` of `severity` naming every one of `subjects` (in its subjects and
/// its message), with a fix.
void expectFinding(const CellDiagnosis& diagnosis, const std::string& code, Severity severity,
                   const std::vector<std::string>& subjects) {
  const Diagnostic* d = find(diagnosis.diagnostics, code);
  ASSERT_NE(d, nullptr) << "no " << code << " in:\n" << listing(diagnosis.diagnostics);
  EXPECT_EQ(d->severity, severity) << toString(*d);
  for (const std::string& s : subjects) EXPECT_TRUE(names(*d, s)) << s << " in " << toString(*d);
  EXPECT_FALSE(d->fix.empty()) << toString(*d);
}

std::vector<double>& box(CellDescription& cell, bool goal = false) {
  return (goal ? cell.goalJointValues : cell.initialJointValues).at("box/root_joint");
}

// ---------------------------------------------------------------------------------------------
// The built-in examples

class ExampleDiagnostics : public ::testing::TestWithParam<std::string> {};

TEST_P(ExampleDiagnostics, HaveNoErrorAndOnlyInfoOnUnreachableHandles) {
  const CellDiagnosis d = run(exampleCell(GetParam()));
  ASSERT_NE(d.problem, nullptr);
  EXPECT_FALSE(d.hasErrors()) << listing(d.diagnostics);
  for (const Diagnostic& x : d.diagnostics) {
    // The only findings an example may have: handles out of reach while others are reachable
    // (pick-place's side handles facing away from the arm, for instance).
    EXPECT_EQ(x.severity, Severity::Info) << toString(x);
    EXPECT_TRUE(x.code == "handle-unreachable" || x.code == "goal-handle-unreachable")
        << toString(x);
  }
  std::cout << GetParam() << ": " << d.diagnostics.size() << " finding(s)\n"
            << listing(d.diagnostics);
}

INSTANTIATE_TEST_SUITE_P(Examples, ExampleDiagnostics,
                         ::testing::Values("pick-place", "swap", "flip", "flip-crossed", "drawer",
                                           "handover", "stack"),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(Diagnostics, PickPlaceListsItsUnreachableSideHandles) {
  // The side handles facing away from the arm need the hand to point back past the wrist's
  // limit (tests/cell/examples_test.cpp lists the reachable ones).
  const CellDiagnosis d = run(exampleCell("pick-place"));
  const Diagnostic* initial = find(d.diagnostics, "handle-unreachable");
  ASSERT_NE(initial, nullptr) << listing(d.diagnostics);
  EXPECT_TRUE(names(*initial, "box")) << toString(*initial);
  for (const Diagnostic& x : d.diagnostics)
    for (const char* reachable : {"box/top", "box/top_crossed", "box/side_x_minus"})
      EXPECT_TRUE(x.subjects.front() != reachable) << toString(x);
}

// ---------------------------------------------------------------------------------------------
// Crafted cells, one thing broken each

TEST(Diagnostics, AGripperFrameTurnedBackIsNamedInsteadOfMovingTheBox) {
  CellDescription cell = exampleCell("pick-place");
  for (CellPart& part : cell.parts)
    if (part.prefix == "arm") {
      PartAnnotations a = annotationsOf(part);
      ASSERT_EQ(a.grippers.size(), 1u);
      // Half a turn about the frame's z-axis: x (the approach) now points into the hand.
      a.grippers.front().position.R =
          a.grippers.front().position.R * Eigen::AngleAxisd(M_PI, Vector3::UnitZ()).matrix();
      part.annotations = a;
    }
  const CellDiagnosis d = run(cell);
  expectFinding(d, "gripper-frame-reversed", Severity::Warning, {"arm/gripper"});
  const Diagnostic* unreachable = find(d.diagnostics, "handle-unreachable");
  ASSERT_NE(unreachable, nullptr) << listing(d.diagnostics);
  EXPECT_NE(unreachable->fix.find("the gripper frame points away"), std::string::npos)
      << toString(*unreachable);
  EXPECT_EQ(unreachable->fix.find("within reach"), std::string::npos) << toString(*unreachable);
  // The example's own frame is not reversed.
  EXPECT_EQ(find(run(exampleCell("pick-place")).diagnostics, "gripper-frame-reversed"), nullptr);
}

TEST(Diagnostics, BoxInTheTableCollides) {
  CellDescription cell = exampleCell("pick-place");
  box(cell)[2] -= 0.02;
  const CellDiagnosis d = run(cell);
  expectFinding(d, "initial-collision", Severity::Error, {"box"});
  const Diagnostic* c = find(d.diagnostics, "initial-collision");
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(std::any_of(c->subjects.begin(), c->subjects.end(), [](const std::string& s) {
    return s.rfind("table", 0) == 0;
  })) << toString(*c);
  expectFinding(d, "initial-unstable", Severity::Error, {"box", "table/top"});
  EXPECT_TRUE(d.hasErrors());
}

TEST(Diagnostics, BoxInTheAirFloats) {
  CellDescription cell = exampleCell("pick-place");
  box(cell)[2] += 0.3;
  const CellDiagnosis d = run(cell);
  expectFinding(d, "initial-floating", Severity::Error, {"box", "table/top"});
  EXPECT_NE(d.diagnostics.front().message.find("0.3 m above"), std::string::npos)
      << listing(d.diagnostics);
  expectFinding(d, "initial-state-unknown", Severity::Error, {});
  EXPECT_EQ(find(d.diagnostics, "initial-collision"), nullptr) << listing(d.diagnostics);
}

// The same goal in the air, in a state where the gripper holds the box: no floating verdict
// and no unreachable handle; the goal state is reachable from the start.
TEST(Diagnostics, AGoalHeldInTheAirIsNotFloating) {
  CellDescription cell = exampleCell("pick-place");
  box(cell, true)[2] += 0.15;
  cell.task.goalGrasps = {{"arm/gripper", "box/top"}};
  const CellDiagnosis d = run(cell);
  EXPECT_FALSE(d.hasErrors()) << listing(d.diagnostics);
  EXPECT_EQ(find(d.diagnostics, "goal-floating"), nullptr) << listing(d.diagnostics);
  EXPECT_EQ(find(d.diagnostics, "goal-handle-unreachable"), nullptr) << listing(d.diagnostics);
}

TEST(Diagnostics, AnInitialHeldObjectIsNotFloating) {
  CellDescription cell = exampleCell("pick-place");
  cell.initialJointValues.erase("box/root_joint");
  cell.task.initialGrasps = {{"arm/gripper", "box/top"}};
  const CellDiagnosis d = run(cell);
  EXPECT_EQ(find(d.diagnostics, "initial-floating"), nullptr) << listing(d.diagnostics);
  EXPECT_EQ(find(d.diagnostics, "initial-state-unknown"), nullptr) << listing(d.diagnostics);
}

TEST(Diagnostics, GoalInTheAirFloats) {
  CellDescription cell = exampleCell("pick-place");
  box(cell, true)[2] += 0.25;
  const CellDiagnosis d = run(cell);
  expectFinding(d, "goal-floating", Severity::Error, {"box", "table/top"});
  EXPECT_EQ(find(d.diagnostics, "initial-floating"), nullptr) << listing(d.diagnostics);
}

TEST(Diagnostics, TiltedGoalIsUnstableAndCollides) {
  CellDescription cell = exampleCell("pick-place");
  std::vector<double>& pose = box(cell, true);
  const Quaternion q = Quaternion(pose[6], pose[3], pose[4], pose[5]) *
                       Quaternion(Eigen::AngleAxisd(0.35, Vector3::UnitX()));
  pose[3] = q.x(), pose[4] = q.y(), pose[5] = q.z(), pose[6] = q.w();
  const CellDiagnosis d = run(cell);
  expectFinding(d, "goal-unstable", Severity::Error, {"box", "table/top"});
  EXPECT_NE(find(d.diagnostics, "goal-unstable")->message.find("tilted by 20"), std::string::npos)
      << listing(d.diagnostics);
  expectFinding(d, "goal-collision", Severity::Error, {"box"});
}

TEST(Diagnostics, GoalOverhangingTheTableEdgeIsUnstable) {
  CellDescription cell = exampleCell("pick-place");
  box(cell, true)[1] = 5.0;  // far beyond the table's edge, at the table's height
  const CellDiagnosis d = run(cell);
  const Diagnostic* u = find(d.diagnostics, "goal-floating");
  if (!u) u = find(d.diagnostics, "goal-unstable");
  ASSERT_NE(u, nullptr) << listing(d.diagnostics);
  EXPECT_NE(u->message.find("outside"), std::string::npos) << toString(*u);
}

TEST(Diagnostics, RulesForbiddingEveryGraspStopTheObject) {
  CellDescription cell = exampleCell("pick-place");
  cell.graphRules = {{".*", ".*", false}};
  const CellDiagnosis d = run(cell);
  expectFinding(d, "object-cannot-move", Severity::Error, {"box", "box/top"});
  EXPECT_NE(find(d.diagnostics, "object-cannot-move")->message.find("forbid"), std::string::npos);
  expectFinding(d, "handle-not-graspable", Severity::Warning, {"box/top", "rule 0"});
  expectFinding(d, "gripper-grasps-nothing", Severity::Warning, {"arm/gripper"});
  // No gripper may hold the box: no reachability finding for it.
  EXPECT_EQ(find(d.diagnostics, "handle-unreachable"), nullptr) << listing(d.diagnostics);
}

TEST(Diagnostics, RuleWithATypoMatchesNothing) {
  CellDescription cell = exampleCell("pick-place");
  cell.graphRules.push_back({"arm/.*", "bxo/.*", false});
  const CellDiagnosis d = run(cell);
  expectFinding(d, "rule-matches-nothing", Severity::Warning,
                {"rule " + std::to_string(cell.graphRules.size() - 1)});
  EXPECT_NE(find(d.diagnostics, "rule-matches-nothing")->message.find("handle pattern"),
            std::string::npos);
  EXPECT_FALSE(d.hasErrors()) << listing(d.diagnostics);
}

TEST(Diagnostics, JointOutOfLimits) {
  CellDescription cell = exampleCell("pick-place");
  cell.initialJointValues["arm/elbow_joint"] = {10.0};
  cell.goalJointValues["arm/wrist_1_joint"] = {-20.0};
  const CellDiagnosis d = run(cell);
  expectFinding(d, "initial-out-of-limits", Severity::Error, {"arm/elbow_joint"});
  EXPECT_NE(find(d.diagnostics, "initial-out-of-limits")->message.find("is 10, outside"),
            std::string::npos);
  expectFinding(d, "goal-out-of-limits", Severity::Error, {"arm/wrist_1_joint"});
}

// An override that leaves the task's values outside: the finding says the override narrowed
// the limits, and the fix points at it rather than at the model.
TEST(Diagnostics, AnOverrideThatExcludesTheInitialValue) {
  CellDescription cell = exampleCell("pick-place");
  cell.task.jointLimits = {{"arm/elbow_joint", {-0.5}, {0.5}, {}, {}}};  // the arm starts at 1
  const CellDiagnosis d = run(cell);
  expectFinding(d, "initial-out-of-limits", Severity::Error, {"arm/elbow_joint"});
  const Diagnostic* f = find(d.diagnostics, "initial-out-of-limits");
  ASSERT_NE(f, nullptr);
  EXPECT_NE(f->message.find("outside its limits [-0.5, 0.5]"), std::string::npos) << f->message;
  EXPECT_NE(f->fix.find("the task's override of its limits"), std::string::npos) << f->fix;
}

TEST(Diagnostics, NotFiniteJointValue) {
  CellDescription cell = exampleCell("pick-place");
  cell.initialJointValues["arm/elbow_joint"] = {std::numeric_limits<double>::quiet_NaN()};
  box(cell, true)[0] = std::numeric_limits<double>::infinity();
  const CellDiagnosis d = run(cell);
  ASSERT_NE(d.problem, nullptr) << listing(d.diagnostics);  // built without those values
  expectFinding(d, "joint-value-not-finite", Severity::Error, {"arm/elbow_joint"});
  EXPECT_EQ(std::count_if(d.diagnostics.begin(), d.diagnostics.end(),
                          [](const Diagnostic& x) { return x.code == "joint-value-not-finite"; }),
            2)
      << listing(d.diagnostics);
  EXPECT_TRUE(std::any_of(d.diagnostics.begin(), d.diagnostics.end(), [](const Diagnostic& x) {
    return x.code == "joint-value-not-finite" && names(x, "box/root_joint");
  })) << listing(d.diagnostics);
}

TEST(Diagnostics, CellThatDoesNotBuild) {
  CellDescription cell = exampleCell("pick-place");
  cell.initialJointValues["arm/no_such_joint"] = {0.0};
  const CellDiagnosis d = run(cell);
  EXPECT_EQ(d.problem, nullptr);
  expectFinding(d, "cell-does-not-build", Severity::Error, {});
  EXPECT_NE(d.diagnostics.front().message.find("arm/no_such_joint"), std::string::npos);
}

/// The box's annotations with some handles moved `offset` away (in the box frame).
void moveHandles(CellDescription& cell, const std::vector<std::string>& which,
                 const Vector3& offset) {
  for (CellPart& part : cell.parts) {
    if (part.prefix != "box") continue;
    PartAnnotations a = annotationsOf(part);
    for (HandleAnnotation& h : a.handles)
      if (which.empty() || std::find(which.begin(), which.end(), h.name) != which.end())
        h.position.t += offset;
    part.annotations = a;
  }
}

TEST(Diagnostics, OneHandleOutOfReachIsInfo) {
  CellDescription cell = exampleCell("pick-place");
  moveHandles(cell, {"top"}, Vector3(0.0, 0.0, 3.0));  // names in the part's own annotations
  const CellDiagnosis d = run(cell);
  EXPECT_FALSE(d.hasErrors()) << listing(d.diagnostics);
  const auto it = std::find_if(d.diagnostics.begin(), d.diagnostics.end(), [](const Diagnostic& x) {
    return x.code == "handle-unreachable" && names(x, "box/top");
  });
  ASSERT_NE(it, d.diagnostics.end()) << listing(d.diagnostics);
  EXPECT_EQ(it->severity, Severity::Info);
}

TEST(Diagnostics, EveryHandleOutOfReachIsError) {
  CellDescription cell = exampleCell("pick-place");
  moveHandles(cell, {}, Vector3(0.0, 0.0, 3.0));
  const CellDiagnosis d = run(cell);
  expectFinding(d, "handle-unreachable", Severity::Error, {"box", "box/top", "arm/gripper"});
}

TEST(Diagnostics, GoalOutOfReachIsError) {
  // A second table far from the arm, and the box's goal on it.
  CellDescription cell = exampleCell("pick-place");
  CellPart far = *std::find_if(cell.parts.begin(), cell.parts.end(),
                               [](const CellPart& p) { return p.prefix == "table"; });
  far.prefix = "far_table";
  far.basePose.t.x() = 3.0;
  cell.parts.push_back(far);
  for (CellPart& part : cell.parts)
    if (part.prefix == "box") part.rootUpper.x() = 4.0;
  box(cell, true)[0] = 3.0;
  box(cell, true)[1] = 0.0;
  const CellDiagnosis d = run(cell);
  EXPECT_EQ(find(d.diagnostics, "goal-floating"), nullptr) << listing(d.diagnostics);
  expectFinding(d, "goal-handle-unreachable", Severity::Error, {"box", "box/top", "arm/gripper"});
  EXPECT_EQ(find(d.diagnostics, "handle-unreachable")->severity, Severity::Info);
}

TEST(Diagnostics, GoalStateWithoutPathIsUnreachable) {
  // The goal holds the box in the gripper (the arm where it starts), and the graph keeps its
  // states but only their loops: no transition leads to the grasp state of the goal.
  CellDescription cell = exampleCell("pick-place");
  const auto built = problemOf(cell);
  const Model& model = *built->model;
  Data data(model);
  forwardKinematics(model, data, built->initial);
  const GripperAnnotation& gripper = model.grippers.at(0);
  const auto handle = std::find_if(model.handles.begin(), model.handles.end(),
                                   [](const HandleAnnotation& h) { return h.name == "box/top"; });
  ASSERT_NE(handle, model.handles.end());
  const Frame& link = model.frames[model.frameIndex(handle->link)];
  const SE3 oMgripper =
      framePlacement(model, data, model.frameIndex(gripper.link)) * gripper.position;
  const SE3 oMroot = oMgripper * (link.placement * handle->position).inverse();
  Vector goal = built->initial;
  setFloatingPose(goal, model.joints[model.jointIndex("box/root_joint")].idxQ, oMroot);
  const int i = model.joints[model.jointIndex("box/root_joint")].idxQ;
  cell.goalJointValues["box/root_joint"] = {goal[i],     goal[i + 1], goal[i + 2], goal[i + 3],
                                            goal[i + 4], goal[i + 5], goal[i + 6]};

  const auto full = problemOf(cell);
  std::vector<Transition> loops;
  for (Transition t : full->graph->transitions())
    if (t.isLoop() && !t.isLevelSet()) {
      t.chain = t.chainStep = t.realizedBy = -1;
      loops.push_back(t);
    }
  auto problem = std::make_shared<Problem>(*full);
  problem->graph = std::make_shared<const Graph>(full->model, full->graph->states(), loops,
                                                 std::vector<WaypointChain>());
  const std::vector<Diagnostic> list = diagnose(cell, *problem);
  const Diagnostic* d = find(list, "goal-state-unreachable");
  ASSERT_NE(d, nullptr) << listing(list);
  EXPECT_EQ(d->severity, Severity::Error);
  EXPECT_TRUE(names(*d, "free")) << toString(*d);
  EXPECT_NE(d->message.find("arm/gripper grasps box/top"), std::string::npos) << toString(*d);
  // With the full graph the same goal is reachable.
  EXPECT_EQ(find(diagnose(cell, *full), "goal-state-unreachable"), nullptr);
}

TEST(Diagnostics, Deterministic) {
  CellDescription cell = exampleCell("pick-place");
  moveHandles(cell, {"top"}, Vector3(0.0, 0.0, 3.0));
  DiagnosticOptions o;
  o.seed = 42;
  const auto problem = problemOf(cell);
  const std::vector<Diagnostic> a = diagnose(cell, *problem, o);
  const std::vector<Diagnostic> b = diagnose(cell, *problem, o);
  EXPECT_EQ(listing(a), listing(b));
  EXPECT_FALSE(a.empty());
}

TEST(Diagnostics, BadOptionsThrow) {
  const CellDescription cell = exampleCell("pick-place");
  const auto problem = problemOf(cell);
  DiagnosticOptions o;
  o.reachabilitySamples = -1;
  EXPECT_THROW(diagnose(cell, *problem, o), std::invalid_argument);
  EXPECT_THROW(diagnose(cell, Problem()), std::invalid_argument);
  EXPECT_THROW(diagnoseCell(cell, ProblemFactory()), std::invalid_argument);
}

TEST(Diagnostics, ToStringShowsSeverityCodeSubjectsAndFix) {
  const Diagnostic d{Severity::Warning, "some-code", "what is wrong", {"a/b", "c"}, "do this"};
  EXPECT_EQ(toString(d), "warning some-code: what is wrong [a/b, c] (fix: do this)");
}

}  // namespace
}  // namespace afford
