// Place and grasp: the configurations they produce are accepted by buildCell, the placed
// object rests on its support (placement constraint satisfied, contact polygon in the support
// plane) and the gripper frame is on the handle (forward kinematics).
#include <gtest/gtest.h>

#include <cmath>

#include "afford/cell/examples.hpp"
#include "afford/constraints/solver.hpp"
#include "afford/editor/commands.hpp"
#include "afford/editor/task_solvers.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/kinematics.hpp"
#include "editor_test_support.hpp"

namespace afford::editor {
namespace {

TEST(Place, TheObjectRestsOnItsSupportWhereAsked) {
  Project project(test::pickPlace());
  PlaceRequest r;
  r.object = "box";
  r.support = "table/top";
  r.x = 0.5;
  r.y = -0.15;
  r.yaw = 0.7;
  project.execute(placeObject(r));
  const Cell cell = buildCell(project.cell(), ImportOptions());
  const Model& model = *cell.model;
  Data data(model);
  framesForwardKinematics(model, data, cell.initialConfiguration);
  // The bottom polygon is in the table-top plane (z = 0.4), centred at (x, y).
  const ContactAnnotation* bottom = nullptr;
  for (const auto& c : model.contacts)
    if (c.name == "box/bottom") bottom = &c;
  ASSERT_NE(bottom, nullptr);
  const SE3& link = data.oMf[std::size_t(model.frameIndex(bottom->link))];
  Vector3 centroid = Vector3::Zero();
  for (const Vector3& p : bottom->points) {
    EXPECT_NEAR(link.act(p).z(), 0.4, 1e-9);
    centroid += link.act(p) / double(bottom->points.size());
  }
  EXPECT_NEAR(centroid.x(), 0.5, 1e-9);
  EXPECT_NEAR(centroid.y(), -0.15, 1e-9);
  // Turned by the yaw about the vertical.
  EXPECT_NEAR(std::atan2(link.R(1, 0), link.R(0, 0)), 0.7, 1e-9);
  // The graph's placement constraint holds.
  Solver solver(cell.model, placement(model, "box/bottom", {"table/top"}));
  SolverData sd(solver);
  EXPECT_TRUE(solver.isSatisfied(sd, cell.initialConfiguration, 1e-9));
}

TEST(Place, InCollisionOrOnAnUnknownSupportIsRefused) {
  ProjectState swap;
  swap.cell = exampleCell("swap");
  Project project(swap);
  PlaceRequest onB;
  onB.object = "box_a";
  onB.support = "table/pad_b";
  onB.x = 0.5;
  onB.y = 0.0;  // box_b stands there
  try {
    solvePlacement(project.cell(), onB);
    ADD_FAILURE() << "placing box_a where box_b stands was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("collision"), std::string::npos) << e.what();
  }
  onB.support = "table/nothing";
  EXPECT_THROW(solvePlacement(project.cell(), onB), std::invalid_argument);
}

// The placement projection would pull a point off the support back onto it, somewhere the
// user did not ask for: such a position is refused, naming the support and where it is.
TEST(Place, APositionOffTheSupportIsRefusedNotMoved) {
  Project project(test::pickPlace());
  PlaceRequest r;
  r.object = "box";
  r.support = "table/top";
  r.x = 2.5;
  r.y = 0.1;
  try {
    solvePlacement(project.cell(), r);
    ADD_FAILURE() << "a position 2 m off the table was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("off support 'table/top'"), std::string::npos) << e.what();
  }
  r.support = "table/nothing";
  try {
    solvePlacement(project.cell(), r);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("its contact surfaces: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("table/top"), std::string::npos) << e.what();
  }
}

TEST(Grasp, TheGripperFrameIsOnTheHandle) {
  for (const char* handle : {"box/top", "box/side_y_minus"}) {
    SCOPED_TRACE(handle);
    Project project(test::pickPlace());
    GraspRequest r;
    r.gripper = "arm/gripper";
    r.handle = handle;
    r.seed = 3;
    project.execute(graspHandle(r));
    const Cell cell = buildCell(project.cell(), ImportOptions());
    const Model& model = *cell.model;
    Data data(model);
    framesForwardKinematics(model, data, cell.initialConfiguration);
    const SE3 gripper = data.oMf[std::size_t(model.frameIndex("arm/gripper"))];
    const SE3 onHandle = data.oMf[std::size_t(model.frameIndex(handle))];
    EXPECT_LT(log6(onHandle.inverse() * gripper).norm(), 1e-8);
    EXPECT_TRUE(withinBounds(model, cell.initialConfiguration, 1e-9));
    // Only the arm's chain moved; the box stayed where it was.
    EXPECT_EQ(project.cell().initialJointValues.at("box/root_joint"),
              test::pickPlace().cell.initialJointValues.at("box/root_joint"));
    EXPECT_EQ(project.cell().initialJointValues.at("arm/left_finger_joint"),
              std::vector<double>{0.04});
  }
  // Deterministic: the same seed gives the same joint values.
  GraspRequest r;
  r.gripper = "arm/gripper";
  r.handle = "box/top";
  EXPECT_EQ(solveGrasp(test::pickPlace().cell, r).jointValues,
            solveGrasp(test::pickPlace().cell, r).jointValues);
}

// The arm's SRDF names "home" (the manipulator group) and "open"/"closed" (the hand): each
// sets exactly its group's joints, as initial values, goal values or both.
TEST(NamedState, SetsTheGroupStatesJointsInTheChosenRoles) {
  Project project(test::pickPlace());
  project.execute(setJointValues(JointRole::Initial, "arm/elbow_joint", {0.3}));
  project.execute(setNamedState("arm", "home", NamedStateRole::Initial));
  EXPECT_EQ(project.cell().initialJointValues.at("arm/elbow_joint"), std::vector<double>{1.0});
  EXPECT_EQ(project.cell().initialJointValues.at("arm/wrist_2_joint"), std::vector<double>{2.14});
  EXPECT_FALSE(project.cell().goalJointValues.count("arm/elbow_joint"));
  project.execute(setNamedState("arm", "closed", NamedStateRole::Home));
  EXPECT_EQ(project.cell().initialJointValues.at("arm/left_finger_joint"),
            std::vector<double>{0.025});
  EXPECT_EQ(project.cell().goalJointValues.at("arm/left_finger_joint"), std::vector<double>{0.025});
  EXPECT_FALSE(project.cell().goalJointValues.count("arm/elbow_joint"));  // not in "closed"
  project.undo();
  EXPECT_EQ(project.cell().initialJointValues.at("arm/left_finger_joint"),
            std::vector<double>{0.04});
}

TEST(NamedState, AnUnknownNameListsTheValidOnes) {
  Project project(test::pickPlace());
  try {
    project.execute(setNamedState("arm", "ready", NamedStateRole::Goal));
    FAIL() << "an unknown state is accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(its SRDF group_states: home, open, closed)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(namedStateRoleFromString("start"), std::invalid_argument);
  EXPECT_EQ(namedStateRoleFromString("home"), NamedStateRole::Home);
}

}  // namespace
}  // namespace afford::editor
