// Imports every third-party URDF/SRDF in ../shared/data and builds it into a Model.
#include <gtest/gtest.h>

#include <chrono>

#include "afford/io/import.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

namespace fs = std::filesystem;

struct Case {
  const char* name;
  const char* urdf;
  const char* srdf;  // nullptr when the part has none
  PartKind kind;
  int links, joints, movingJoints, nq, nv;
};

const Case kCases[] = {
    {"ur3", "example-robot-data/robots/ur_description/urdf/ur3_gripper.urdf",
     "example-robot-data/robots/ur_description/srdf/ur3_gripper.srdf", PartKind::Robot, 11, 10, 6,
     6, 6},
    {"ur5g", "example-robot-data/robots/ur_description/urdf/ur5_gripper.urdf",
     "example-robot-data/robots/ur_description/srdf/ur5_gripper.srdf", PartKind::Robot, 11, 10, 6,
     6, 6},
    {"ur5", "example-robot-data/robots/ur_description/urdf/ur5_robot.urdf",
     "example-robot-data/robots/ur_description/srdf/ur5.srdf", PartKind::Robot, 11, 10, 6, 6, 6},
    // PR2: 4 continuous (nq 2 each), 25 revolute of which 10 mimic (no q), 1 prismatic.
    {"pr2", "example-robot-data/robots/pr2_description/urdf/pr2.urdf",
     "example-robot-data/robots/pr2_description/srdf/pr2_manipulation.srdf", PartKind::Robot, 82,
     81, 30, 24, 20},
    {"baxter", "example-robot-data/robots/baxter_description/urdf/baxter.urdf",
     "example-robot-data/robots/baxter_description/srdf/baxter_manipulation.srdf", PartKind::Robot,
     57, 56, 19, 17, 17},
    {"panda", "example-robot-data/robots/panda_description/urdf/panda.urdf",
     "example-robot-data/robots/panda_description/srdf/panda.srdf", PartKind::Robot, 13, 12, 9, 8,
     8},
    {"panda_c", "example-robot-data/robots/panda_description/urdf/panda_collision.urdf",
     "example-robot-data/robots/panda_description/srdf/panda.srdf", PartKind::Robot, 13, 12, 9, 8,
     8},
    {"kitchen", "hpp_tutorial/urdf/kitchen_area.urdf", "hpp_tutorial/srdf/kitchen_area.srdf",
     PartKind::Object, 174, 173, 22, 22, 22},
    {"door", "hpp_tutorial/urdf/door.urdf", "hpp_tutorial/srdf/door.srdf", PartKind::Object, 4, 3,
     1, 1, 1},
    {"desk", "hpp_environments/urdf/drawer_desk/desk.urdf",
     "hpp_environments/srdf/drawer_desk/desk.srdf", PartKind::Object, 17, 16, 1, 1, 1},
    {"tbox", "hpp_tutorial/urdf/box.urdf", "hpp_tutorial/srdf/box.srdf", PartKind::Object, 1, 0, 0,
     0, 0},
    {"tbox_color", "hpp_tutorial/urdf/box_color.urdf", nullptr, PartKind::Object, 1, 0, 0, 0, 0},
    {"ttable", "hpp_tutorial/urdf/table.urdf", "hpp_tutorial/srdf/table.srdf",
     PartKind::Environment, 7, 6, 0, 0, 0},
    {"cup", "hpp_tutorial/urdf/cup.urdf", "hpp_tutorial/srdf/cup.srdf", PartKind::Object, 1, 0, 0,
     0, 0},
    {"rod", "hpp_tutorial/urdf/rod.urdf", "hpp_tutorial/srdf/rod.srdf", PartKind::Object, 1, 0, 0,
     0, 0},
    {"bbox", "hpp-baxter/urdf/box.urdf", "hpp-baxter/srdf/box.srdf", PartKind::Object, 1, 0, 0, 0,
     0},
    {"sphere", "hpp_environments/urdf/construction_set/sphere.urdf",
     "hpp_environments/srdf/construction_set/sphere.srdf", PartKind::Object, 1, 0, 0, 0, 0},
    {"cyl08", "hpp_environments/urdf/construction_set/cylinder_08.urdf",
     "hpp_environments/srdf/construction_set/cylinder_08.srdf", PartKind::Object, 1, 0, 0, 0, 0},
    {"cyl13", "hpp_environments/urdf/construction_set/cylinder_13.urdf",
     "hpp_environments/srdf/construction_set/cylinder_13.srdf", PartKind::Object, 1, 0, 0, 0, 0},
    {"cground", "hpp_environments/urdf/construction_set/ground.urdf",
     "hpp_environments/srdf/construction_set/ground.srdf", PartKind::Environment, 1, 0, 0, 0, 0},
    {"placard", "hpp_environments/urdf/placard.urdf", "hpp_environments/srdf/placard.srdf",
     PartKind::Object, 1, 0, 0, 0, 0},
    {"placard_v", "hpp_environments/urdf/placard-vertical.urdf", nullptr, PartKind::Object, 5, 4, 4,
     4, 4},
    {"ubox", "hpp_environments/urdf/ur_benchmark/box.urdf",
     "hpp_environments/srdf/ur_benchmark/box.srdf", PartKind::Object, 1, 0, 0, 0, 0},
    {"uground", "hpp_environments/urdf/ur_benchmark/ground.urdf",
     "hpp_environments/srdf/ur_benchmark/ground.srdf", PartKind::Environment, 1, 0, 0, 0, 0},
    {"pokeball", "hpp_environments/urdf/ur_benchmark/pokeball.urdf",
     "hpp_environments/srdf/ur_benchmark/pokeball.srdf", PartKind::Object, 1, 0, 0, 0, 0},
    {"utable", "hpp_environments/urdf/ur_benchmark/table.urdf", nullptr, PartKind::Environment, 2,
     1, 0, 0, 0},
    {"wall", "hpp_environments/urdf/ur_benchmark/wall.urdf", nullptr, PartKind::Environment, 4, 3,
     0, 0, 0},
    {"obstacles", "hpp_environments/urdf/ur_benchmark/obstacles.urdf", nullptr,
     PartKind::Environment, 2, 1, 0, 0, 0},
    {"obstacle_sphere", "hpp_environments/urdf/ur_benchmark/obstacle_sphere.urdf", nullptr,
     PartKind::Environment, 2, 1, 0, 0, 0},
};

ImportOptions optionsFor(const fs::path& data, MeshCache* cache = nullptr) {
  ImportOptions o;
  o.packageRoots = {data};
  o.useRosPackagePath = false;
  o.meshCache = cache;
  return o;
}

struct Loaded {
  PartDescription part;
  std::shared_ptr<const Model> model;
};

Loaded loadAndBuild(const fs::path& data, const Case& c, MeshCache* cache = nullptr) {
  Loaded out;
  std::optional<fs::path> srdf;
  if (c.srdf) srdf = data / c.srdf;
  out.part = loadPart(data / c.urdf, srdf, optionsFor(data, cache));
  PartOptions po;
  po.kind = c.kind;
  ModelBuilder b;
  b.add(c.name, out.part.robot, c.srdf ? &out.part.semantics : nullptr, po);
  out.model = b.build();
  return out;
}

TEST(Conformance, EveryThirdPartyModelImportsAndBuilds) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  MeshCache cache;
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.urdf);
    Loaded l;
    ASSERT_NO_THROW(l = loadAndBuild(data, c, &cache));
    EXPECT_EQ(static_cast<int>(l.part.robot.links.size()), c.links);
    EXPECT_EQ(static_cast<int>(l.part.robot.joints.size()), c.joints);
    EXPECT_EQ(static_cast<int>(l.model->joints.size()) - 1, c.movingJoints);  // minus universe
    EXPECT_EQ(l.model->nq, c.nq);
    EXPECT_EQ(l.model->nv, c.nv);
    EXPECT_EQ(l.model->parts.at(0).bodies.size(), static_cast<std::size_t>(c.links));
    EXPECT_EQ(l.part.robot.sourcePath, (data / c.urdf).string());
    if (std::string(c.name) != "baxter") {
      EXPECT_TRUE(l.part.robot.warnings.empty()) << l.part.robot.warnings.front();
    }
    // kitchen_area.srdf repeats URDF <material> and <link> tags: skipped, one warning each.
    for (const auto& w : l.part.semantics.warnings)
      EXPECT_TRUE(w.find("unknown SRDF tag <material> ignored") != std::string::npos ||
                  w.find("unknown SRDF tag <link> ignored") != std::string::npos)
          << w;
    if (std::string(c.name) != "kitchen") {
      EXPECT_TRUE(l.part.semantics.warnings.empty());
    }
    // Every collision mesh was loaded; visual meshes too except where a warning says so.
    for (const auto& g : l.model->collisionGeometries)
      if (const auto* m = std::get_if<MeshShape>(&g.shape)) {
        ASSERT_TRUE(m->mesh) << g.name;
        EXPECT_FALSE(m->mesh->triangles.empty()) << g.name;
      }
  }
  // Meshes shared between URDFs (UR5 gripper/robot, Panda) were loaded once.
  EXPECT_GT(cache.size(), 0u);
}

const Case& caseNamed(const std::string& name) {
  for (const Case& c : kCases)
    if (name == c.name) return c;
  throw std::out_of_range(name);
}

SE3 neutralFrame(const Model& m, const std::string& frame) {
  Data d(m);
  framesForwardKinematics(m, d, m.neutralConfiguration());
  return d.oMf[m.frameIndex(frame)];
}

TEST(Conformance, Ur5NeutralPlacementsAndGripper) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const Loaded l = loadAndBuild(data, caseNamed("ur5g"));
  const Model& m = *l.model;
  // By hand from ur5_gripper.urdf (Ry(pi/2) maps (x, y, z) to (z, y, -x)); the file's
  // 1.570796325 is pi/2 to 9 digits, hence 1e-8.
  const double tol = 1e-8;
  EXPECT_LT((neutralFrame(m, "ur5g/shoulder_link").t - Vector3(0, 0, 0.089159)).norm(), tol);
  EXPECT_LT((neutralFrame(m, "ur5g/forearm_link").t - Vector3(0.425, 0.01615, 0.089159)).norm(),
            tol);
  EXPECT_LT((neutralFrame(m, "ur5g/wrist_3_link").t - Vector3(0.81725, 0.10915, -0.005491)).norm(),
            tol);
  const SE3 tool0 = neutralFrame(m, "ur5g/tool0");
  EXPECT_LT((tool0.t - Vector3(0.81725, 0.19145, -0.005491)).norm(), tol);

  ASSERT_EQ(l.part.semantics.grippers.size(), 1u);
  const GripperAnnotation& g = l.part.semantics.grippers[0];
  EXPECT_EQ(g.name, "gripper");
  EXPECT_EQ(g.link, "tool0");
  EXPECT_DOUBLE_EQ(g.clearance, 0.03);
  EXPECT_LT((g.position.t - Vector3(0, 0, 0.055)).norm(), 1e-15);
  const Quaternion q = g.position.quaternion();  // 0.5 -0.5 -0.5 -0.5, w first (or its negation)
  const Eigen::Vector4d wxyz(q.w(), q.x(), q.y(), q.z());
  EXPECT_LT(std::min((wxyz - Eigen::Vector4d(0.5, -0.5, -0.5, -0.5)).norm(),
                     (wxyz + Eigen::Vector4d(0.5, -0.5, -0.5, -0.5)).norm()),
            1e-12);
  // The gripper frame: tool0 * position; tool0's z axis is world +y at q = 0.
  const SE3 gw = neutralFrame(m, "ur5g/gripper");
  EXPECT_LT((gw.t - Vector3(0.81725, 0.24645, -0.005491)).norm(), tol);
  EXPECT_LT((gw.R - tool0.R * g.position.R).norm(), 1e-12);
  EXPECT_EQ(l.part.semantics.disabledCollisions.size(), 17u);
}

TEST(Conformance, SphereHandleMasks) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const Loaded l = loadAndBuild(data, caseNamed("sphere"));
  const auto& h = l.part.semantics.handles;
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].name, "handle");
  EXPECT_EQ(h[0].mask, (DofMask{true, true, true, true, true, true}));
  EXPECT_EQ(h[1].name, "magnet");
  EXPECT_EQ(h[1].link, "base_link");
  EXPECT_DOUBLE_EQ(h[1].clearance, 0.025);
  EXPECT_EQ(h[1].mask, (DofMask{true, true, true, false, false, false}));
  EXPECT_FALSE(h[1].maskComplement.has_value());
  EXPECT_EQ(h[1].complement(), (DofMask{false, false, false, true, true, true}));
  EXPECT_EQ(h[0].approachingDirection, Vector3::UnitX());
  // handle: 0.7071 0 0.7071 0 (w first) = +90 degrees about y: its x axis is -z.
  EXPECT_LT((h[0].position.R * Vector3::UnitX() - Vector3(0, 0, -1)).norm(), 1e-12);
  EXPECT_EQ(l.model->handles.size(), 2u);
  EXPECT_EQ(l.model->handles[1].link, "sphere/base_link");
}

TEST(Conformance, TableContactPolygon) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const Loaded l = loadAndBuild(data, caseNamed("ttable"));
  ASSERT_EQ(l.part.semantics.contacts.size(), 1u);
  const ContactAnnotation& c = l.part.semantics.contacts[0];
  EXPECT_EQ(c.name, "pancake_table_table_top");
  EXPECT_EQ(c.link, "pancake_table_table_top_link");
  ASSERT_EQ(c.points.size(), 4u);
  EXPECT_EQ(c.points[0], Vector3(0.8, 0.3, 0.0125));
  EXPECT_EQ(c.points[3], Vector3(-0.8, -0.3, 0.0125));
  ASSERT_EQ(c.polygons.size(), 1u);
  EXPECT_EQ(c.polygons[0], (std::vector<int>{0, 2, 3, 1}));
  EXPECT_EQ(l.model->contacts.at(0).link, "ttable/pancake_table_table_top_link");
}

TEST(Conformance, DoorHandlesFollowTheDoor) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const Loaded l = loadAndBuild(data, caseNamed("door"));
  const Model& m = *l.model;
  const auto& h = l.part.semantics.handles;
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].name, "handle1");
  EXPECT_EQ(h[1].name, "handle2");
  EXPECT_EQ(h[0].link, "door_link");
  EXPECT_EQ(l.part.semantics.disabledCollisions.size(), 3u);
  EXPECT_EQ(l.part.semantics.disabledCollisions[0].reason, "Default");
  // handle1: 0.9 0.075 0.9, quaternion 0.7071 0 0 -0.7071 (normalized): -90 degrees about z.
  EXPECT_LT((neutralFrame(m, "door/handle1").t - Vector3(0.9, 0.075, 0.9)).norm(), 1e-12);
  EXPECT_LT((h[0].position.R * Vector3::UnitX() - Vector3(0, -1, 0)).norm(), 1e-12);
  EXPECT_LT((h[1].position.R * Vector3::UnitX() - Vector3(0, 1, 0)).norm(), 1e-12);
  EXPECT_LT((neutralFrame(m, "door/wall2_link").t - Vector3(1.07, 0, 0)).norm(), 1e-15);
  // Door opened by -90 degrees about z: (x, y) -> (y, -x).
  ASSERT_EQ(m.nq, 1);
  Vector q(1);
  q << -M_PI / 2;
  Data d(m);
  framesForwardKinematics(m, d, q);
  EXPECT_LT((d.oMf[m.frameIndex("door/handle1")].t - Vector3(0.075, -0.9, 0.9)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(m.lowerPositionLimit[0], -3.14);
  EXPECT_DOUBLE_EQ(m.upperPositionLimit[0], 0.0);
}

TEST(Conformance, BaxterGrippersAndMissingPedestalVisual) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const Loaded l = loadAndBuild(data, caseNamed("baxter"));
  const auto& g = l.part.semantics.grippers;
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].name, "l_gripper");
  EXPECT_EQ(g[0].link, "left_gripper");
  EXPECT_EQ(g[1].name, "r_gripper");
  EXPECT_EQ(g[1].link, "right_gripper");
  EXPECT_DOUBLE_EQ(g[1].clearance, 0.025);
  EXPECT_LT((g[0].position.t - Vector3(0, 0, -0.005)).norm(), 1e-15);
  // -0.7071 0 0.7071 0: -90 degrees about y; the approach axis x points along +z of the link.
  EXPECT_LT((g[0].position.R * Vector3::UnitX() - Vector3(0, 0, 1)).norm(), 1e-12);
  ASSERT_EQ(l.part.robot.warnings.size(), 1u);
  const std::string& w = l.part.robot.warnings[0];
  EXPECT_NE(w.find("PEDESTAL.DAE"), std::string::npos) << w;
  EXPECT_NE(w.find("baxter.urdf:"), std::string::npos) << w;  // with the URDF line
  EXPECT_NE(w.find("visual is dropped"), std::string::npos) << w;
  EXPECT_EQ(l.model->warnings, l.part.robot.warnings);
  // Baxter's two finger joints mimic the other finger with multiplier -1.
  const Model& m = *l.model;
  const Joint& rf = m.joints[m.jointIndex("baxter/l_gripper_r_finger_joint")];
  EXPECT_EQ(rf.mimicMaster, m.jointIndex("baxter/l_gripper_l_finger_joint"));
  EXPECT_DOUBLE_EQ(rf.mimicMultiplier, -1.0);
  // The torso mesh is tagged Y_UP but is tall along z: read as written (see mesh_loader.hpp).
  const LinkDescription* torso = l.part.robot.findLink("torso");
  ASSERT_TRUE(torso && !torso->visuals.empty());
  const auto& mesh = std::get<MeshShape>(torso->visuals[0].shape).mesh;
  ASSERT_TRUE(mesh);
  double zmax = -1e9;
  for (const auto& v : mesh->vertices) zmax = std::max(zmax, v.z());
  EXPECT_NEAR(zmax, 0.87525, 1e-5);
}

TEST(Conformance, Pr2MimicJointsTakeNoConfiguration) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const Loaded l = loadAndBuild(data, caseNamed("pr2"));
  const Model& m = *l.model;
  int mimics = 0;
  for (const auto& j : l.part.robot.joints) mimics += j.mimic.has_value();
  EXPECT_EQ(mimics, 10);
  const JointDescription* jd = l.part.robot.findJoint("r_gripper_r_parallel_root_joint");
  ASSERT_TRUE(jd && jd->mimic);
  EXPECT_EQ(jd->mimic->joint, "r_gripper_l_finger_joint");
  EXPECT_DOUBLE_EQ(jd->mimic->multiplier, -1.0);
  EXPECT_DOUBLE_EQ(jd->mimic->offset, 0.0);
  const JointIndex master = m.jointIndex("pr2/r_gripper_l_finger_joint");
  const JointIndex slave = m.jointIndex("pr2/r_gripper_r_parallel_root_joint");
  EXPECT_EQ(m.joints[slave].mimicMaster, master);
  EXPECT_EQ(m.joints[slave].nq, 0);
  Vector q = m.neutralConfiguration();
  q[m.joints[master].idxQ] = 0.3;
  EXPECT_DOUBLE_EQ(jointValue(m, slave, q), -0.3);
  EXPECT_DOUBLE_EQ(jointValue(m, m.jointIndex("pr2/r_gripper_r_finger_joint"), q), 0.3);
  ASSERT_EQ(l.part.semantics.grippers.size(), 2u);
  EXPECT_EQ(l.part.semantics.grippers[0].link, "l_gripper_tool_frame");
}

TEST(Conformance, VisualMeshesCanBeSkipped) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  ImportOptions o = optionsFor(data);
  o.loadVisualMeshes = false;
  const RobotDescription r = loadUrdfFile(data / caseNamed("baxter").urdf, o);
  EXPECT_TRUE(r.warnings.empty());
  const auto& v = std::get<MeshShape>(r.findLink("torso")->visuals.at(0).shape);
  EXPECT_FALSE(v.mesh);
  EXPECT_NE(v.resolvedPath.find("torso/base_link.DAE"), std::string::npos);
}
}  // namespace
}  // namespace afford
