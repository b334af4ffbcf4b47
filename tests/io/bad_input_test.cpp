// Every bad-input case of the importers: the message names the file, line, element and value.
#include <gtest/gtest.h>

#include "afford/io/import.hpp"
#include "afford/io/package_resolver.hpp"
#include "io_test_util.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

using test::expectImportError;
using test::TempDir;

std::string has(const ImportError& e, const std::string& part) {
  return std::string(e.what()).find(part) != std::string::npos
             ? std::string()
             : "missing '" + part + "' in: " + e.what();
}
#define EXPECT_MSG(e, part) EXPECT_EQ(has(e, part), "")

ImportOptions noRos() {
  ImportOptions o;
  o.useRosPackagePath = false;
  return o;
}

const char* kTwoLinks = R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <joint name="j1" type="%TYPE%">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="%XYZ%" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="%VEL%"/>
  </joint>
</robot>
)";

std::string twoLinks(const std::string& type, const std::string& xyz = "0 0 0",
                     const std::string& vel = "1") {
  std::string s = kTwoLinks;
  auto rep = [&](const std::string& key, const std::string& value) {
    s.replace(s.find(key), key.size(), value);
  };
  rep("%TYPE%", type);
  rep("%XYZ%", xyz);
  rep("%VEL%", vel);
  return s;
}

TEST(BadUrdf, TheTemplateIsGood) {
  TempDir dir;
  const auto r = loadUrdfFile(dir.write("ok.urdf", twoLinks("revolute")), noRos());
  ASSERT_EQ(r.joints.size(), 1u);
  EXPECT_EQ(r.rootLink, "a");
}

TEST(BadUrdf, MalformedXml) {
  TempDir dir;
  const auto p = dir.write("bad.urdf", "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n");
  const auto e = expectImportError([&] { loadUrdfFile(p, noRos()); });
  EXPECT_EQ(e.file(), p.string());
  EXPECT_GT(e.line(), 0);
  EXPECT_MSG(e, p.string() + ":" + std::to_string(e.line()) + ": malformed XML");
}

TEST(BadUrdf, UnknownJointType) {
  TempDir dir;
  const auto p = dir.write("spin.urdf", twoLinks("spinny"));
  const auto e = expectImportError([&] { loadUrdfFile(p, noRos()); });
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.element(), "<joint name=\"j1\">");
  EXPECT_MSG(e, p.string() +
                    ":4: <joint name=\"j1\">: unknown joint type 'spinny' (expected revolute, "
                    "continuous, prismatic, fixed, floating, planar)");
}

TEST(BadUrdf, NanAndInfiniteNumbers) {
  TempDir dir;
  auto p = dir.write("nan.urdf", twoLinks("revolute", "0 nan 0"));
  auto e = expectImportError([&] { loadUrdfFile(p, noRos()); });
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.element(), "<joint name=\"j1\"> <origin>");
  EXPECT_MSG(e, "attribute xyz '0 nan 0': 'nan' is NaN");
  EXPECT_MSG(e, p.string() + ":7:");

  p = dir.write("inf.urdf", twoLinks("revolute", "0 0 0", "inf"));
  e = expectImportError([&] { loadUrdfFile(p, noRos()); });
  EXPECT_EQ(e.line(), 9);
  EXPECT_MSG(e, "<joint name=\"j1\"> <limit>: attribute velocity 'inf': 'inf' is infinite");

  p = dir.write("word.urdf", twoLinks("revolute", "0 zero 0"));
  e = expectImportError([&] { loadUrdfFile(p, noRos()); });
  EXPECT_MSG(e, "'zero' is not a number");

  p = dir.write("count.urdf", twoLinks("revolute", "0 0"));
  e = expectImportError([&] { loadUrdfFile(p, noRos()); });
  EXPECT_MSG(e, "attribute xyz '0 0' has 2 numbers, expected 3");
}

TEST(BadUrdf, DuplicateLinkAndJointNames) {
  TempDir dir;
  std::string text = twoLinks("revolute");
  text.replace(text.find("<link name=\"b\"/>"), 16, "<link name=\"a\"/>");
  auto p = dir.write("duplink.urdf", text);
  auto e = expectImportError([&] { loadUrdfFile(p, noRos()); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_MSG(e, ":3: <link name=\"a\">: duplicate link name 'a' (first defined at line 2)");

  text = twoLinks("revolute");
  text.replace(text.find("</robot>"), 8,
               "  <link name=\"c\"/>\n  <joint name=\"j1\" type=\"fixed\"><parent link=\"b\"/>"
               "<child link=\"c\"/></joint>\n</robot>");
  p = dir.write("dupjoint.urdf", text);
  e = expectImportError([&] { loadUrdfFile(p, noRos()); });
  EXPECT_EQ(e.line(), 12);
  EXPECT_MSG(e, "<joint name=\"j1\">: duplicate joint name 'j1' (first defined at line 4)");
}

TEST(BadUrdf, MissingRequiredAttributesAndLimits) {
  TempDir dir;
  auto p = dir.write("noname.urdf", "<robot name=\"r\">\n  <link/>\n</robot>\n");
  auto e = expectImportError([&] { loadUrdfFile(p, noRos()); });
  EXPECT_MSG(e, ":2: <link>: missing required attribute 'name'");

  std::string text = twoLinks("prismatic");
  text.replace(text.find("    <limit"), text.find("</joint>") - text.find("    <limit"), "");
  p = dir.write("nolimit.urdf", text);
  e = expectImportError([&] { loadUrdfFile(p, noRos()); });
  EXPECT_MSG(e, ":4: <joint name=\"j1\">: a prismatic joint needs <limit");
}

std::string meshRobot(const std::string& visualUri, const std::string& collisionUri) {
  return "<robot name=\"m\">\n  <link name=\"a\">\n    <visual>\n      <geometry>\n        <mesh "
         "filename=\"" +
         visualUri +
         "\"/>\n      </geometry>\n    </visual>\n    <collision>\n      <geometry>\n        "
         "<mesh filename=\"" +
         collisionUri +
         "\" scale=\"2 2 2\"/>\n      </geometry>\n    </collision>\n  </link>\n</robot>\n";
}

const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

TEST(BadUrdf, MissingCollisionMeshIsAnError) {
  TempDir dir;
  dir.write("meshes/tri.obj", kTriangleObj);
  const auto p = dir.write("m.urdf", meshRobot("meshes/tri.obj", "meshes/absent.stl"));
  const auto e = expectImportError([&] { loadUrdfFile(p, noRos()); });
  EXPECT_EQ(e.line(), 10);
  EXPECT_EQ(e.element(), "<link name=\"a\"> <collision> <geometry> <mesh>");
  EXPECT_MSG(e, (dir.path() / "meshes/absent.stl").string() + "' does not exist");
}

TEST(BadUrdf, MissingVisualMeshIsAWarning) {
  TempDir dir;
  dir.write("meshes/tri.obj", kTriangleObj);
  const auto p = dir.write(
      "m.urdf",
      meshRobot("meshes/absent.dae", "file://" + (dir.path() / "meshes/tri.obj").string()));
  const RobotDescription r = loadUrdfFile(p, noRos());
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find(p.string() + ":5: <link name=\"a\"> <visual> <geometry> <mesh>"),
            std::string::npos)
      << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("absent.dae"), std::string::npos);
  EXPECT_TRUE(r.links[0].visuals.empty());
  ASSERT_EQ(r.links[0].collisions.size(), 1u);
  const auto& m = std::get<MeshShape>(r.links[0].collisions[0].shape);
  EXPECT_EQ(m.scale, Vector3(2, 2, 2));
  ASSERT_TRUE(m.mesh);
  EXPECT_EQ(m.mesh->vertices[1], Vector3(2, 0, 0));
}

TEST(BadUrdf, UnresolvablePackageListsTheRoots) {
  TempDir dir;
  dir.write("pkgs/mine/tri.obj", kTriangleObj);
  const auto p =
      dir.write("m.urdf", meshRobot("package://mine/tri.obj", "package://nowhere/x.stl"));
  ImportOptions o = noRos();
  o.packageRoots = {dir.path() / "pkgs", dir.path() / "other"};
  const auto e = expectImportError([&] { loadUrdfFile(p, o); });
  EXPECT_EQ(e.line(), 10);
  EXPECT_MSG(e, "cannot resolve 'package://nowhere/x.stl': package 'nowhere'");
  EXPECT_MSG(e, (dir.path() / "pkgs").string() + ", " + (dir.path() / "other").string());
}

TEST(PackageResolver, OrderRootNamedAsPackageAndRosPackagePath) {
  TempDir dir;
  dir.write("a/pkg/f.stl", "x");
  dir.write("b/pkg/g.stl", "x");
  dir.write("ros/rospkg/h.stl", "x");
  const PackageResolver r({dir.path() / "a", dir.path() / "b" / "pkg"}, false);
  EXPECT_EQ(r.resolve("package://pkg/f.stl", "/"), dir.path() / "a/pkg/f.stl");
  // b/pkg is itself named 'pkg'; g.stl only exists there.
  EXPECT_EQ(r.resolve("package://pkg/g.stl", "/"), dir.path() / "b/pkg/g.stl");
  // Present nowhere: the first root holding the package gives the path.
  EXPECT_EQ(r.resolve("package://pkg/none.stl", "/"), dir.path() / "a/pkg/none.stl");
  EXPECT_EQ(r.resolve("sub/x.stl", dir.path()), dir.path() / "sub/x.stl");
  EXPECT_EQ(r.resolve("file:///abs/x.stl", dir.path()), std::filesystem::path("/abs/x.stl"));
  expectImportError([&] { r.resolve("http://example.com/x.stl", "/"); });

  setenv("ROS_PACKAGE_PATH",
         ((dir.path() / "nothing").string() + ":" + (dir.path() / "ros").string()).c_str(), 1);
  const PackageResolver withRos({dir.path() / "a"}, true);
  EXPECT_EQ(withRos.resolve("package://rospkg/h.stl", "/"), dir.path() / "ros/rospkg/h.stl");
  ASSERT_EQ(withRos.searchRoots().size(), 3u);
  const PackageResolver withoutRos({dir.path() / "a"}, false);
  const auto e = expectImportError([&] { withoutRos.resolve("package://rospkg/h.stl", "/"); });
  EXPECT_MSG(e, (dir.path() / "a").string());
  unsetenv("ROS_PACKAGE_PATH");
}

// ---------------------------------------------------------------------------------------------

SemanticDescription srdf(const TempDir& dir, const std::string& body) {
  return loadSrdfFile(dir.write("s.srdf", "<robot name=\"r\">\n" + body + "</robot>\n"));
}

TEST(BadSrdf, MalformedXml) {
  TempDir dir;
  const auto e = expectImportError([&] { srdf(dir, "  <handle name=\"h\">\n"); });
  EXPECT_GT(e.line(), 0);
  EXPECT_MSG(e, "s.srdf:" + std::to_string(e.line()) + ": malformed XML");
}

TEST(BadSrdf, BadMask) {
  TempDir dir;
  const std::string pre =
      "  <handle name=\"h\">\n    <position>0 0 0 1 0 0 0</position>\n"
      "    <link name=\"a\"/>\n    <mask>";
  auto e = expectImportError(
      [&] { srdf(dir, pre + "true true yes true true true</mask>\n  </handle>\n"); });
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.element(), "<handle name=\"h\"> <mask>");
  EXPECT_MSG(e, "mask 'true true yes true true true' has 'yes', not a boolean");
  e = expectImportError([&] { srdf(dir, pre + "true true true</mask>\n  </handle>\n"); });
  EXPECT_MSG(e, "has 3 values, expected 6");
}

TEST(BadSrdf, BadPositionForms) {
  TempDir dir;
  auto wrap = [](const std::string& pos) {
    return "  <gripper name=\"g\">\n    " + pos + "\n    <link name=\"a\"/>\n  </gripper>\n";
  };
  auto e = expectImportError([&] { srdf(dir, wrap("<position>0 0 0 1 0 0</position>")); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_MSG(e,
             "<gripper name=\"g\"> <position>: position '0 0 0 1 0 0' has 6 numbers, expected 7");
  e = expectImportError(
      [&] { srdf(dir, wrap("<position xyz=\"0 0 0\" rpy=\"0 0 0\" wxyz=\"1 0 0 0\"/>")); });
  EXPECT_MSG(e, "more than one of rpy, wxyz, xyzw");
  e = expectImportError(
      [&] { srdf(dir, wrap("<position xyz=\"0 0 0\">0 0 0 1 0 0 0</position>")); });
  EXPECT_MSG(e, "both as text");
  e = expectImportError([&] { srdf(dir, wrap("<position xyzw=\"0 0 0\"/>")); });
  EXPECT_MSG(e, "attribute xyzw '0 0 0' has 3 numbers, expected 4");
  e = expectImportError([&] { srdf(dir, wrap("<position>0 0 nan 1 0 0 0</position>")); });
  EXPECT_MSG(e, "'nan' is NaN");
  e = expectImportError([&] { srdf(dir, wrap("")); });
  EXPECT_MSG(e, "missing <position>");
}

TEST(Srdf, EveryPositionFormGivesTheSameFrame) {
  TempDir dir;
  // 90 degrees about z at (1, 2, 3).
  const std::string hs = "0.7071067811865476";
  const auto s = srdf(
      dir,
      "  <gripper name=\"a\"><position>1 2 3 " + hs + " 0 0 " + hs +
          "</position><link name=\"l\"/></gripper>\n"
          "  <gripper name=\"b\"><position xyz=\"1 2 3\" rpy=\"0 0 1.5707963267948966\"/><link "
          "name=\"l\"/></gripper>\n"
          "  <gripper name=\"c\"><position xyz=\"1 2 3\" wxyz=\"" +
          hs + " 0 0 " + hs +
          "\"/><link name=\"l\"/></gripper>\n"
          "  <gripper name=\"d\"><position xyz=\"1 2 3\" xyzw=\"0 0 " +
          hs + " " + hs +
          "\"/><link name=\"l\"/></gripper>\n"
          "  <handle name=\"h\" clearance=\"0.1\"><position xyz=\"0 0 0\" rpy=\"0 0 0\"/><link "
          "name=\"l\"/>"
          "<mask>1 1 1 0 0 1</mask><mask_complement>false false false true true "
          "false</mask_complement>"
          "<approaching_direction>0 0 2</approaching_direction></handle>\n"
          "  <group name=\"arm\"><chain base_link=\"l\" tip_link=\"t\"/><joint name=\"j\"/><link "
          "name=\"l\"/><group name=\"sub\"/></group>\n"
          "  <group_state name=\"home\" group=\"arm\"><joint name=\"j\" value=\"0.5\"/><joint "
          "name=\"f\" value=\"1 2 3 0 0 0 1\"/></group_state>\n"
          "  <virtual_joint name=\"v\" type=\"floating\" parent_frame=\"w\" child_link=\"l\"/>\n"
          "  <end_effector name=\"e\" parent_link=\"l\" group=\"arm\"/>\n  <passive_joint "
          "name=\"p\"/>\n");
  ASSERT_EQ(s.grippers.size(), 4u);
  for (const auto& g : s.grippers) {
    EXPECT_LT((g.position.t - Vector3(1, 2, 3)).norm(), 1e-15) << g.name;
    EXPECT_LT((g.position.R * Vector3::UnitX() - Vector3(0, 1, 0)).norm(), 1e-12) << g.name;
  }
  ASSERT_EQ(s.handles.size(), 1u);
  EXPECT_EQ(s.handles[0].mask, (DofMask{true, true, true, false, false, true}));
  EXPECT_EQ(*s.handles[0].maskComplement, (DofMask{false, false, false, true, true, false}));
  EXPECT_EQ(s.handles[0].approachingDirection, Vector3::UnitZ());
  ASSERT_EQ(s.groups.size(), 1u);
  EXPECT_EQ(s.groups[0].chains.at(0), std::make_pair(std::string("l"), std::string("t")));
  EXPECT_EQ(s.groups[0].subgroups, std::vector<std::string>{"sub"});
  ASSERT_EQ(s.groupStates.size(), 1u);
  EXPECT_EQ(s.groupStates[0].jointValues.at(1).second.size(), 7u);
  EXPECT_TRUE(s.warnings.empty());  // virtual_joint, end_effector, passive_joint: silent
}

TEST(BadSrdf, PolygonIndexOutOfRange) {
  TempDir dir;
  const auto e = expectImportError([&] {
    srdf(dir,
         "  <contact name=\"top\">\n    <link name=\"a\"/>\n    <point>0 0 0 1 0 0 0 1 0</point>\n"
         "    <shape>3 0 1 3</shape>\n  </contact>\n");
  });
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.element(), "<contact name=\"top\"> <shape>");
  EXPECT_MSG(e, "point index 3 is out of range (the contact has 3 points, indices 0..2)");
  const auto e2 = expectImportError([&] {
    srdf(dir,
         "  <contact name=\"top\">\n    <link name=\"a\"/>\n    <point>0 0 0 1 0 0 0 1</point>\n"
         "    <shape>3 0 1 2</shape>\n  </contact>\n");
  });
  EXPECT_MSG(e2, "point list has 8 numbers, expected a non-empty multiple of 3");
}

TEST(BadSrdf, UnknownLinkIsReportedByModelBuilderNamingTheSrdf) {
  TempDir dir;
  const auto urdf = loadUrdfFile(dir.write("ok.urdf", twoLinks("revolute")), noRos());
  const auto s = srdf(dir,
                      "  <handle name=\"h\">\n    <position>0 0 0 1 0 0 0</position>\n"
                      "    <link name=\"nope\"/>\n  </handle>\n");
  ModelBuilder b;
  try {
    b.add("r", urdf, &s);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find((dir.path() / "s.srdf").string() + ": handle 'h' names unknown link 'nope'"),
              std::string::npos)
        << w;
    EXPECT_NE(w.find("ok.urdf"), std::string::npos) << w;
  }
}

}  // namespace
}  // namespace afford
