// `afford edit` as a real process on real project files: the pick-place cell of the built-in
// examples rebuilt from an empty file with edit commands solves; undo and redo across
// invocations; a failing command leaves the file as it was.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "afford/cell/examples.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/storage/project_database.hpp"
#include "afford/storage/project_writer.hpp"

#include "cli_runner.hpp"

namespace afford {
namespace {

namespace fs = std::filesystem;

using test::CliRun;

CliRun afford(const std::string& args) {
  return test::runAfford(args);
}

class EditCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("afford_edit_cli_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // The example sources, as files a user would have.
    for (const char* name : {"arm", "table", "box"})
      for (const char* ext : {".urdf", ".srdf"})
        fs::copy_file(
            fs::path(AFFORD_SOURCE_DIR) / "core/examples/common" / (name + std::string(ext)),
            dir_ / (name + std::string(ext)));
    file_ = (dir_ / "cell.afford").string();
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string in(const std::string& name) const { return (dir_ / name).string(); }
  void edit(const std::string& args) {
    const CliRun r = afford("edit " + file_ + " " + args);
    ASSERT_EQ(r.status, 0) << args << ":\n" << r.out;
  }
  /// The pick-place cell of core/src/cell/examples.cpp, by edit commands.
  void buildPickPlace() {
    edit("new");
    edit("import-robot arm " + in("arm.urdf") + " --srdf " + in("arm.srdf"));
    edit("import-environment table " + in("table.urdf") + " --srdf " + in("table.srdf") +
         " --xyz 0.55 0 0");
    edit("import-object box " + in("box.urdf") + " --srdf " + in("box.srdf") +
         " --lower 0 -0.6 0 --upper 1 0.6 1.2");
    for (const char* joint :
         {"shoulder_pan_joint 0", "shoulder_lift_joint 0", "elbow_joint 1", "wrist_1_joint 0",
          "wrist_2_joint 2.14", "wrist_3_joint 0", "left_finger_joint 0.04"})
      edit(std::string("set-joint arm/") + joint);
    edit("place box table/top 0.45 0.2");
    edit("place box table/top 0.6 -0.2 --yaw 1.5707963267948966 --goal");
  }
  storage::ProjectDatabase open() const { return storage::ProjectDatabase::open(file_); }
  fs::path dir_;
  std::string file_;
};

TEST_F(EditCli, APickPlaceCellBuiltByEditCommandsFromAnEmptyFileSolves) {
  buildPickPlace();
  const CellDescription built = open().loadCell();
  const CellDescription example = exampleCell("pick-place");
  EXPECT_EQ(built.initialJointValues.size(), example.initialJointValues.size());
  for (const auto& [joint, values] : example.initialJointValues) {
    ASSERT_TRUE(built.initialJointValues.count(joint)) << joint;
    for (std::size_t k = 0; k < values.size(); ++k)
      EXPECT_NEAR(built.initialJointValues.at(joint)[k], values[k], 1e-12) << joint;
  }
  for (std::size_t k = 0; k < 7; ++k)
    EXPECT_NEAR(built.goalJointValues.at("box/root_joint")[k],
                example.goalJointValues.at("box/root_joint")[k], 1e-12);
  const CliRun solve = afford("solve " + file_ + " --time-limit 120");
  EXPECT_EQ(solve.status, 0) << solve.out;
  // The log survived the solve, and the run is stored beside it.
  EXPECT_EQ(open().loadCommandLog().size(), 12u);
  EXPECT_EQ(open().listRuns().size(), 1u);
}

TEST_F(EditCli, UndoAndRedoWorkAcrossInvocations) {
  buildPickPlace();
  const CellDescription before = open().loadCell();
  edit("set-pose table --xyz 0.6 0 0");
  edit("rename box crate");
  EXPECT_TRUE(open().loadCell().initialJointValues.count("crate/root_joint"));
  edit("undo");
  edit("undo");
  EXPECT_EQ(open().loadCell().parts[1].basePose.t.x(), 0.55);
  EXPECT_TRUE(open().loadCell().initialJointValues.count("box/root_joint"));
  edit("redo");
  EXPECT_EQ(open().loadCell().parts[1].basePose.t.x(), 0.6);
  const auto log = open().loadCommandLog();
  ASSERT_EQ(log.size(), 14u);
  EXPECT_FALSE(log[12].undone);
  EXPECT_TRUE(log[13].undone);
  const CliRun listing = afford("edit " + file_ + " log");
  EXPECT_EQ(listing.status, 0);
  EXPECT_NE(listing.out.find("undone  rename"), std::string::npos) << listing.out;
  // A new command drops the redo branch.
  edit("set-info renamed");
  EXPECT_EQ(open().loadCommandLog().size(), 14u);
  EXPECT_FALSE(open().loadCommandLog().back().undone);
}

TEST_F(EditCli, AFailingCommandLeavesTheFileAsItWas) {
  edit("new");
  edit("import-robot arm " + in("arm.urdf") + " --srdf " + in("arm.srdf"));
  const auto logBefore = open().loadCommandLog();
  for (const char* bad : {"set-joint arm/no_such_joint 1", "rename arm table/x", "remove nothing",
                          "add-handle arm h no_link", "undo-not-a-command", "redo"}) {
    const CliRun r = afford("edit " + file_ + " " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
  }
  EXPECT_EQ(open().loadCommandLog(), logBefore);
  const CliRun suggestions = afford("edit " + file_ + " suggest-handles arm hand_link");
  EXPECT_EQ(suggestions.status, 0) << suggestions.out;
}

// A gripper added by the command line takes the SRDF's fingers; set-fingers replaces them;
// set-state applies a group_state; bad names and values exit 2 naming what is valid.
TEST_F(EditCli, FingersAndNamedConfigurations) {
  buildPickPlace();
  edit("add-gripper arm second hand_link --xyz 0 0 0.1");
  auto gripper = [&](const std::string& name) {
    // A named cell: a range-for over a temporary's member would dangle (C++20).
    const CellDescription cell = open().loadCell();
    for (const GripperAnnotation& g : cell.parts.at(0).annotations.value().grippers)
      if (g.name == name) return g;
    return GripperAnnotation();
  };
  EXPECT_EQ(gripper("second").fingers,
            (std::vector<FingerJoint>{{"left_finger_joint", 0.04, 0.025}}));
  edit("set-fingers arm second --finger left_finger_joint 0.05 0.02");
  EXPECT_EQ(gripper("second").fingers,
            (std::vector<FingerJoint>{{"left_finger_joint", 0.05, 0.02}}));
  edit("undo");
  EXPECT_EQ(gripper("second").fingers,
            (std::vector<FingerJoint>{{"left_finger_joint", 0.04, 0.025}}));
  const CliRun mimic =
      afford("edit " + file_ + " set-fingers arm second --finger right_finger_joint 0.04 0");
  EXPECT_EQ(mimic.status, 2) << mimic.out;
  EXPECT_NE(mimic.out.find("mimics none"), std::string::npos) << mimic.out;
  const CliRun word =
      afford("edit " + file_ + " set-fingers arm second --finger left_finger_joint wide 0");
  EXPECT_EQ(word.status, 2) << word.out;
  EXPECT_NE(word.out.find("'wide' is not a number"), std::string::npos) << word.out;

  edit("set-state arm home --as goal");
  EXPECT_EQ(open().loadCell().goalJointValues.at("arm/wrist_2_joint"), std::vector<double>{2.14});
  const CliRun unknown = afford("edit " + file_ + " set-state arm ready");
  EXPECT_EQ(unknown.status, 2) << unknown.out;
  EXPECT_NE(unknown.out.find("home, open, closed"), std::string::npos) << unknown.out;
  const CliRun role = afford("edit " + file_ + " set-state arm home --as start");
  EXPECT_EQ(role.status, 2) << role.out;
  // afford inspect lists the named configurations and the fingers.
  const CliRun inspect = afford("inspect --example pick-place --acm-samples 10");
  EXPECT_EQ(inspect.status, 0) << inspect.out;
  EXPECT_NE(inspect.out.find("Named configurations"), std::string::npos) << inspect.out;
  EXPECT_NE(inspect.out.find("arm/closed"), std::string::npos) << inspect.out;
  EXPECT_NE(inspect.out.find("finger arm/left_finger_joint open 0.04 closed 0.025"),
            std::string::npos)
      << inspect.out;
}

// Collision margins, disabled pairs and preplacement distances from the command line, shown
// by `afford info`; typos get the closest name and exit 2.
TEST_F(EditCli, MarginsDisabledPairsAndPreplacementDistances) {
  buildPickPlace();
  edit("set-margin 0.01 --pair-type robot-environment");
  edit("set-margin 0.02 arm");
  edit("set-margin 0 arm/left_finger_link box");
  edit("disable-collision arm/right_finger_link box/base_link");
  edit("set-preplacement box 0.1");
  edit("set-preplacement box 0.03 --contact box/bottom");
  {
    const TaskModel task = open().loadCell().task;
    EXPECT_EQ(task.pairTypeMargins.robotEnvironment, 0.01);
    EXPECT_EQ(task.marginOverrides,
              (std::vector<MarginOverride>{{"arm", "", 0.02}, {"arm/left_finger_link", "box", 0}}));
    EXPECT_EQ(task.disabledPairs,
              (std::vector<DisabledPair>{{"arm/right_finger_link", "box/base_link"}}));
    EXPECT_EQ(task.preplacementDistances,
              (std::vector<PreplacementDistance>{{"box", "", 0.1}, {"box", "box/bottom", 0.03}}));
  }
  const CliRun info = afford("info " + file_);
  ASSERT_EQ(info.status, 0) << info.out;
  for (const char* line :
       {"robot-environment 0.01", "margin 0.02 for arm (decides",
        "margin 0 for arm/left_finger_link / box (decides",
        "disabled pair arm/right_finger_link / box/base_link: disabled by the task",
        "disabled by the task", "preplacement 0.1 m for box\n",
        "preplacement 0.03 m for box, contact box/bottom"})
    EXPECT_NE(info.out.find(line), std::string::npos) << line << " not in:\n" << info.out;
  const CliRun typo = afford("edit " + file_ + " disable-collision arm/hand_link box/base_lnk");
  EXPECT_EQ(typo.status, 2) << typo.out;
  EXPECT_NE(typo.out.find("did you mean 'box/base_link'?"), std::string::npos) << typo.out;
  const CliRun type = afford("edit " + file_ + " set-margin 0.01 --pair-type robot-enviroment");
  EXPECT_EQ(type.status, 2) << type.out;
  EXPECT_NE(type.out.find("did you mean 'robot-environment'?"), std::string::npos) << type.out;
  edit("undo");
  EXPECT_EQ(open().loadCell().task.preplacementDistances.size(), 1u);
  edit("remove-preplacement box");
  edit("enable-collision box/base_link arm/right_finger_link");
  edit("remove-margin box arm/left_finger_link");
  edit("remove-margin arm");
  edit("set-margin 0 --pair-type robot-environment");
  EXPECT_EQ(open().loadCell().task, TaskModel());
}

// The studio's gizmo drag of a handle or gripper frame, from the command line: the stored
// link-local position puts the frame at the world pose given.
TEST_F(EditCli, SetWorldPoseMovesAHandleFrameToAWorldPose) {
  storage::writeProject(exampleCell("pick-place"), SolveSettings(), file_, true);
  edit("set-world-pose box handle top --xyz 0.5 0.05 0.45 --rpy 0 1.4 0.2");
  const CellDescription cell = open().loadCell();
  const Cell built = buildCell(cell, ImportOptions());
  Data data(*built.model);
  framesForwardKinematics(*built.model, data, built.initialConfiguration);
  SE3 position;
  for (const HandleAnnotation& h : annotationsOf(cell.parts[2]).handles)
    if (h.name == "top") position = data.oMf[*built.model->findFrame("box/" + h.link)] * h.position;
  const SE3 expected = SE3::fromRpy(Vector3(0.5, 0.05, 0.45), Vector3(0, 1.4, 0.2));
  EXPECT_LT((position.t - expected.t).norm(), 1e-12);
  EXPECT_LT((position.R - expected.R).norm(), 1e-12);
  const CliRun bad = afford("edit " + file_ + " set-world-pose box contact top --xyz 0 0 0");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("gripper or handle"), std::string::npos) << bad.out;
}

// The task's joint limits and speed scaling from scene to project to edit to undo: a scene's
// joint_limits and speed_scaling reach the project, `afford edit` changes them, `afford info`
// shows them, undo gives the imported task back, and bad values exit 2 naming the value.
TEST_F(EditCli, JointLimitsAndSpeedScalingFromSceneToProjectToEditToUndo) {
  std::ofstream(in("cell.yaml")) << R"(
robots:
  - {name: arm, urdf: arm.urdf, srdf: arm.srdf}
environment:
  - {name: table, urdf: table.urdf, srdf: table.srdf, pose: {xyz: [0.55, 0, 0]}}
objects:
  - {name: box, urdf: box.urdf, srdf: box.srdf}
initial:
  arm/elbow_joint: 1
  arm/wrist_2_joint: 2.14
  box: {xyz: [0.45, 0.2, 0.45]}
goal:
  box: {xyz: [0.6, -0.2, 0.45]}
joint_limits:
  - {joint: box/root_joint, bounds: [0, 1, -0.6, 0.6, 0, 1.2]}
  - {joint: arm/shoulder_pan_joint, lower: -1, upper: 1, velocity: 1.5}
speed_scaling: {velocity: 0.5, acceleration: 0.5}
)";
  const CliRun imported = afford("import " + in("cell.yaml") + " -o " + file_);
  ASSERT_EQ(imported.status, 0) << imported.out;
  const CellDescription scene = open().loadCell();
  const std::vector<JointLimitOverride> sceneLimits = {
      {"arm/shoulder_pan_joint", {-1.0}, {1.0}, {1.5}, {}}};
  EXPECT_EQ(scene.task.jointLimits, sceneLimits);
  EXPECT_EQ(scene.parts[2].rootUpper, Vector3(1, 0.6, 1.2));
  EXPECT_EQ(scene.task.velocityScaling, 0.5);

  edit("set-joint-limits arm/elbow_joint --lower -1.5 --upper 1.5 --velocity 1");
  edit("set-joint-limits box/root_joint --lower 0.2 -0.5 0.3 --upper 0.9 0.5 0.8");
  edit("set-speed-scaling --velocity 0.25");
  const CellDescription edited = open().loadCell();
  ASSERT_EQ(edited.task.jointLimits.size(), 2u);
  EXPECT_EQ(edited.task.jointLimits[1],
            (JointLimitOverride{"arm/elbow_joint", {-1.5}, {1.5}, {1.0}, {}}));
  EXPECT_EQ(edited.parts[2].rootLower, Vector3(0.2, -0.5, 0.3));
  EXPECT_EQ(edited.task.velocityScaling, 0.25);
  EXPECT_EQ(edited.task.accelerationScaling, 0.5) << "not given: kept";
  const CliRun info = afford("info " + file_);
  ASSERT_EQ(info.status, 0) << info.out;
  for (const char* shown : {"limits arm/elbow_joint: bounds [-1.5] to [1.5] velocity 1",
                            "limits box/root_joint: bounds [0.2 -0.5 0.3] to [0.9 0.5 0.8]",
                            "limits arm/shoulder_pan_joint: bounds [-1] to [1] velocity 1.5",
                            "speed scaling: velocity 0.25, acceleration 0.5"})
    EXPECT_NE(info.out.find(shown), std::string::npos) << shown << "\n" << info.out;

  for (const char* bad :
       {"set-joint-limits arm/elbow_joint --lower 1 --upper -1",
        "set-joint-limits arm/elbow_joint --lower -0.5 --upper 0.5",  // initial value 1 outside
        "set-joint-limits arm/elbw_joint --velocity 1", "set-speed-scaling --velocity 2",
        "clear-joint-limits arm/wrist_1_joint"}) {
    const CliRun r = afford("edit " + file_ + " " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
  }
  const CliRun swapped =
      afford("edit " + file_ + " set-joint-limits arm/elbow_joint --lower 1 --upper -1");
  EXPECT_NE(swapped.out.find("lower 1 is above upper -1"), std::string::npos) << swapped.out;
  const CliRun typo = afford("edit " + file_ + " set-joint-limits arm/elbw_joint --velocity 1");
  EXPECT_NE(typo.out.find("did you mean 'arm/elbow_joint'"), std::string::npos) << typo.out;
  const CliRun fast = afford("edit " + file_ + " set-speed-scaling --velocity 2");
  EXPECT_NE(fast.out.find("outside (0, 1]"), std::string::npos) << fast.out;

  edit("clear-joint-limits arm/elbow_joint");
  EXPECT_EQ(open().loadCell().task.jointLimits, sceneLimits);
  for (int k = 0; k < 4; ++k) edit("undo");
  const CellDescription undone = open().loadCell();
  EXPECT_EQ(undone.task, scene.task);
  EXPECT_EQ(undone.parts[2].rootLower, scene.parts[2].rootLower);
}

}  // namespace
}  // namespace afford
