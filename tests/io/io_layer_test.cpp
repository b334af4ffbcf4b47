// The io library on its own: this executable links afford::io (and, through it, afford::model)
// and nothing above, so it proves the layering of core (core/CMakeLists.txt). A reader that
// called into the cell, graph or planning code would leave this link unresolved, and one that
// included their headers would not compile, since afford::io sees only its own and the
// model's include folders. The checks themselves are analytic: what the files say comes back.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "afford/io/import.hpp"
#include "afford/io/import_error.hpp"
#include "afford/io/srdf_writer.hpp"
#include "afford/io/yaml_reader.hpp"
#include "afford/model/builder.hpp"
#include "afford/model/kinematics.hpp"

namespace afford {
namespace {

// A base, a revolute joint about z half a metre along x, and a tool 0.3 m further along the
// moving link's x (a fixed joint, merged into the moving joint's frames).
const char* const kArmUrdf = R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="link1">
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link1"/><child link="tool"/>
    <origin xyz="0.3 0 0"/>
  </joint>
</robot>
)";

const char* const kArmSrdf = R"(<?xml version="1.0"?>
<robot name="arm">
  <gripper name="hand" clearance="0.02">
    <position>0 0 0.1 1 0 0 0</position>
    <link name="tool"/>
  </gripper>
</robot>
)";

TEST(IoLayer, UrdfAndSrdfBuildAModelWhoseForwardKinematicsIsAnalytic) {
  const RobotDescription robot = parseUrdfString(kArmUrdf, "arm.urdf", ".");
  ASSERT_EQ(robot.name, "arm");
  const SemanticDescription semantics = parseSrdfString(kArmSrdf, "arm.srdf");
  ASSERT_EQ(semantics.grippers.size(), 1u);
  EXPECT_DOUBLE_EQ(semantics.grippers[0].clearance, 0.02);

  ModelBuilder builder;
  builder.add("arm", robot, &semantics);
  const std::shared_ptr<const Model> model = builder.build();
  ASSERT_EQ(model->nq, 1);
  Data data(*model);
  for (const double angle : {0.0, 0.7, M_PI / 2, -2.5}) {
    Vector q(1);
    q << angle;
    forwardKinematics(*model, data, q);
    const Vector3 tool = framePlacement(*model, data, model->frameIndex("arm/tool")).t;
    EXPECT_NEAR(tool.x(), 0.5 + 0.3 * std::cos(angle), 1e-12) << "at " << angle;
    EXPECT_NEAR(tool.y(), 0.3 * std::sin(angle), 1e-12) << "at " << angle;
    EXPECT_NEAR(tool.z(), 0.0, 1e-12) << "at " << angle;
  }
}

TEST(IoLayer, TheSrdfWriterGivesTheAnnotationsBackAndKeepsTheRestOfTheDocument) {
  PartAnnotations annotations;
  annotations.grippers = parseSrdfString(kArmSrdf, "arm.srdf").grippers;
  annotations.grippers[0].clearance = 0.05;
  const std::string srdf =
      "<robot name=\"arm\"><!-- kept --><group name=\"g\"><link "
      "name=\"link1\"/></group><gripper name=\"old\"/></robot>";
  const std::string written =
      writeAnnotatedSrdf(srdf, "arm.srdf", kArmUrdf, "arm.urdf", annotations);
  EXPECT_NE(written.find("<!-- kept -->"), std::string::npos) << written;
  const SemanticDescription back = parseSrdfString(written, "written.srdf");
  ASSERT_EQ(back.groups.size(), 1u);
  EXPECT_EQ(back.groups[0].name, "g");
  ASSERT_EQ(back.grippers.size(), 1u);
  EXPECT_EQ(back.grippers[0].name, "hand");
  EXPECT_DOUBLE_EQ(back.grippers[0].clearance, 0.05);

  // Without an SRDF the document is named after the URDF's robot.
  const SemanticDescription bare =
      parseSrdfString(writeAnnotatedSrdf("", "", kArmUrdf, "arm.urdf", annotations), "bare");
  EXPECT_EQ(bare.robotName, "arm");
  EXPECT_EQ(bare.grippers.size(), 1u);
}

TEST(IoLayer, BadInputNamesTheFileAndLine) {
  const std::string broken = "<robot name=\"arm\">\n  <link name=\"base\">\n</robot>\n";
  try {
    parseUrdfString(broken, "broken.urdf", ".");
    FAIL() << "a malformed URDF was accepted";
  } catch (const ImportError& e) {
    EXPECT_EQ(e.file(), "broken.urdf");
    EXPECT_GT(e.line(), 0);
  }
  const YAML::Node doc = parseYaml("a: 1\nb: [2, 3]\nc: x\n", "doc.yaml");
  const YamlReader reader("doc.yaml");
  EXPECT_DOUBLE_EQ(reader.number(doc["a"], "a"), 1.0);
  EXPECT_EQ(reader.numbers(doc["b"], "b", 2, "two numbers"), (std::vector<double>{2.0, 3.0}));
  try {
    reader.number(doc["c"], "c");
    FAIL() << "'x' was read as a number";
  } catch (const ImportError& e) {
    EXPECT_EQ(e.file(), "doc.yaml");
    EXPECT_EQ(e.line(), 3);
  }
}

}  // namespace
}  // namespace afford
