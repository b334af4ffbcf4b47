// Finger joints of grippers (afford/model/finger_joints.hpp): derived from the URDF tree and
// the SRDF end_effector and group_states of real robots (Panda, PR2, Romeo, Baxter from
// ../shared/data and Afford's arm), Afford's <finger> element read and written back, and the
// errors for joints that cannot be fingers.
#include "afford/model/finger_joints.hpp"

#include <gtest/gtest.h>

#include "afford/cell/cell.hpp"
#include "afford/cell/examples.hpp"
#include "afford/io/srdf.hpp"
#include "afford/io/srdf_writer.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/builder.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

namespace fs = std::filesystem;

struct Robot {
  RobotDescription urdf;
  SemanticDescription srdf;
};

Robot loadRobot(const fs::path& data, const std::string& urdf, const std::string& srdf) {
  ImportOptions o;
  o.packageRoots = {data};
  o.loadVisualMeshes = false;
  return {loadUrdfFile(data / urdf, o), loadSrdfFile(data / srdf)};
}

const std::string kRobots = "example-robot-data/robots/";

TEST(FingerJoints, PandaHandTakesItsPrismaticFingerOpenAtTheUpperLimit) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const Robot panda = loadRobot(data, kRobots + "panda_description/urdf/panda.urdf",
                                kRobots + "panda_description/srdf/panda.srdf");
  // panda.srdf's end_effector names the arm group, whose joints are all above the hand: the
  // joints below the hand decide; panda_finger_joint2 mimics joint 1. No open/closed states.
  const std::vector<FingerJoint> expected{{"panda_finger_joint1", 0.04, 0.0}};
  EXPECT_EQ(fingerJointsOf(panda.urdf, panda.srdf, "panda_hand"), expected);
  EXPECT_EQ(fingerJointsOf(panda.urdf, panda.srdf, "panda_hand_tcp"), expected);
  EXPECT_TRUE(fingerJointsOf(panda.urdf, panda.srdf, "panda_link0").empty());  // the root
  EXPECT_TRUE(fingerJointsOf(panda.urdf, panda.srdf, "no_link").empty());
}

TEST(FingerJoints, Pr2ToolFrameTakesTheEndEffectorGroupsFingersBesideIt) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  // pr2.srdf: end_effector left_eef, group left_gripper (links, among them the tool frame the
  // manipulation SRDF's gripper is on). The tool frame is fixed beside the fingers, so the
  // hand body is the wrist roll link.
  const Robot pr2 = loadRobot(data, kRobots + "pr2_description/urdf/pr2.urdf",
                              kRobots + "pr2_description/srdf/pr2.srdf");
  const std::vector<FingerJoint> fingers =
      fingerJointsOf(pr2.urdf, pr2.srdf, "l_gripper_tool_frame");
  ASSERT_FALSE(fingers.empty());
  bool leftFinger = false;
  for (const FingerJoint& f : fingers) {
    const JointDescription* j = pr2.urdf.findJoint(f.joint);
    ASSERT_NE(j, nullptr) << f.joint;
    EXPECT_FALSE(j->mimic.has_value()) << f.joint;
    EXPECT_EQ(f.joint.rfind("l_gripper_", 0), 0u) << f.joint << " is not a left gripper joint";
    if (f.joint == "l_gripper_l_finger_joint") {
      leftFinger = true;
      EXPECT_DOUBLE_EQ(f.open, 0.548);
      EXPECT_DOUBLE_EQ(f.closed, 0.0);
    }
  }
  EXPECT_TRUE(leftFinger);
}

TEST(FingerJoints, RomeoHandsTakeTheirHandJointTheFingersMimic) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const Robot romeo = loadRobot(data, kRobots + "romeo_description/urdf/romeo.urdf",
                                kRobots + "romeo_description/srdf/romeo_moveit.srdf");
  EXPECT_EQ(fingerJointsOf(romeo.urdf, romeo.srdf, "r_gripper"),
            (std::vector<FingerJoint>{{"RHand", 1.0, 0.0}}));
  EXPECT_EQ(fingerJointsOf(romeo.urdf, romeo.srdf, "l_gripper"),
            (std::vector<FingerJoint>{{"LHand", 1.0, 0.0}}));
}

TEST(FingerJoints, ArmExampleTakesOpenAndClosedFromItsGroupStates) {
  const Cell cell = buildCell(exampleCell("pick-place"), ImportOptions());
  const Model& model = *cell.model;
  ASSERT_EQ(model.grippers.size(), 1u);
  EXPECT_EQ(model.grippers[0].fingers,
            (std::vector<FingerJoint>{{"arm/left_finger_joint", 0.04, 0.025}}));
}

TEST(FingerJoints, FingerElementsReadWriteAndWinOverTheDerivedOnes) {
  const std::string srdf = R"(<robot name="r">
  <gripper name="g" clearance="0.01">
    <position>0 0 0 1 0 0 0</position>
    <link name="hand_link"/>
    <finger joint="left_finger_joint" open="0.03" closed="0.01"/>
  </gripper>
</robot>)";
  const SemanticDescription s = parseSrdfString(srdf, "g.srdf");
  ASSERT_EQ(s.grippers.size(), 1u);
  EXPECT_EQ(s.grippers[0].fingers, (std::vector<FingerJoint>{{"left_finger_joint", 0.03, 0.01}}));
  const SemanticDescription back = parseSrdfString(writeSrdf(s), "back.srdf");
  EXPECT_EQ(back.grippers[0].fingers, s.grippers[0].fingers);
  EXPECT_THROW(parseSrdfString(R"(<robot><gripper name="g"><position>0 0 0 1 0 0 0</position>
    <link name="l"/><finger joint="j" open="wide" closed="0"/></gripper></robot>)",
                               "bad.srdf"),
               ImportError);
}

TEST(FingerJoints, EndEffectorsReadAndWriteBack) {
  const SemanticDescription s = parseSrdfString(
      R"(<robot name="r"><end_effector name="hand" parent_link="flange" group="hand"
          parent_group="arm"/></robot>)",
      "ee.srdf");
  ASSERT_EQ(s.endEffectors.size(), 1u);
  EXPECT_EQ(s.endEffectors[0].parentLink, "flange");
  EXPECT_EQ(s.endEffectors[0].parentGroup, "arm");
  const SemanticDescription back = parseSrdfString(writeSrdf(s), "back.srdf");
  ASSERT_EQ(back.endEffectors.size(), 1u);
  EXPECT_EQ(back.endEffectors[0].group, "hand");
  EXPECT_EQ(back.endEffectors[0].parentGroup, "arm");
}

TEST(FingerJoints, JointsThatCannotBeFingersAreRefusedByName) {
  const CellDescription cell = exampleCell("pick-place");
  const CellPart& arm = cell.parts[0];
  ASSERT_EQ(arm.prefix, "arm");
  const RobotDescription robot = parseUrdfString(arm.source.urdf, arm.source.urdfName, "");
  auto message = [&](const FingerJoint& f) {
    try {
      checkFingerJoint(robot, f, "gripper 'g'");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({"left_finger_joint", 0.05, 0.0}), "");
  const std::string mimic = message({"right_finger_joint", 0.04, 0.0});
  EXPECT_NE(mimic.find("mimics none"), std::string::npos) << mimic;
  EXPECT_NE(mimic.find("left_finger_joint"), std::string::npos) << mimic;  // the valid ones
  const std::string unknown = message({"thumb", 0.0, 0.0});
  EXPECT_NE(unknown.find("'thumb' is not a joint"), std::string::npos) << unknown;
  const std::string outside = message({"left_finger_joint", 0.06, 0.0});
  EXPECT_NE(outside.find("open value 0.06 is outside its limits [0, 0.05]"), std::string::npos)
      << outside;
  // The builder refuses them too, naming the SRDF and the gripper.
  SemanticDescription s;
  GripperAnnotation g;
  g.name = "g";
  g.link = "hand_link";
  g.fingers = {{"left_finger_joint", 0.04, -0.01}};
  s.grippers = {g};
  s.sourcePath = "arm.srdf";
  ModelBuilder b;
  try {
    b.add("arm", robot, &s);
    FAIL() << "a closed value below the limit is accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("arm.srdf: gripper 'g'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace afford
