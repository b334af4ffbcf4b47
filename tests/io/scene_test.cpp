// Scene files (afford/scene/scene_file.hpp): the pick-place example described through files and a
// scene, annotation edits, planner settings, every error with its line and key, and the
// documented UR5 + table + box example on the third-party models.
#include "afford/scene/scene_file.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/planning/problem_builder.hpp"
#include "io_test_util.hpp"
#include "scene_test_support.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

using test::expectImportError;
using test::kPickPlaceScene;
using test::loadText;
using test::TempDir;
using test::writePickPlaceModels;

void expectNear(const std::vector<double>& a, const std::vector<double>& b, double tolerance,
                const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_NEAR(a[i], b[i], tolerance) << what << "[" << i << "]";
}

TEST(SceneFile, PickPlaceFromFilesIsTheBuiltInExample) {
  TempDir dir;
  writePickPlaceModels(dir);
  const SceneFile scene = loadText(dir, kPickPlaceScene);
  const CellDescription builtIn = exampleCell("pick-place");
  EXPECT_EQ(scene.cell.name, "pick-place-from-files");
  ASSERT_EQ(scene.cell.parts.size(), builtIn.parts.size());
  for (std::size_t i = 0; i < builtIn.parts.size(); ++i) {
    const CellPart& a = scene.cell.parts[i];
    const CellPart& b = builtIn.parts[i];
    EXPECT_EQ(a.prefix, b.prefix);
    EXPECT_EQ(a.kind, b.kind) << a.prefix;
    EXPECT_EQ(a.rootJoint, b.rootJoint) << a.prefix;
    EXPECT_TRUE(a.basePose.isApprox(b.basePose)) << a.prefix;
    EXPECT_EQ(a.source.urdf, b.source.urdf) << a.prefix;
    EXPECT_EQ(a.source.srdf, b.source.srdf) << a.prefix;
    EXPECT_EQ(a.source.baseDirectory, (dir.path() / "models").string());
    EXPECT_FALSE(a.annotations.has_value()) << "no annotations block: the SRDF's apply";
  }
  EXPECT_EQ(scene.cell.parts[2].rootLower, builtIn.parts[2].rootLower);
  EXPECT_EQ(scene.cell.parts[2].rootUpper, builtIn.parts[2].rootUpper);
  ASSERT_EQ(scene.cell.initialJointValues.size(), builtIn.initialJointValues.size());
  for (const auto& [joint, values] : builtIn.initialJointValues)
    expectNear(scene.cell.initialJointValues.at(joint), values, 1e-15, joint);
  ASSERT_EQ(scene.cell.goalJointValues.size(), builtIn.goalJointValues.size());
  for (const auto& [joint, values] : builtIn.goalJointValues)
    expectNear(scene.cell.goalJointValues.at(joint), values, 1e-15, joint);

  ProblemOptions o;
  o.computeAcm = false;  // the graph and sizes do not depend on the sampled matrix
  const auto fromScene = buildProblem(scene.cell, ImportOptions(), o);
  const auto reference = buildProblem(builtIn, ImportOptions(), o);
  EXPECT_EQ(fromScene->model->nq, reference->model->nq);
  EXPECT_EQ(fromScene->model->nv, reference->model->nv);
  EXPECT_EQ(fromScene->model->joints.size(), reference->model->joints.size());
  EXPECT_EQ(fromScene->model->grippers.size(), reference->model->grippers.size());
  EXPECT_EQ(fromScene->model->handles.size(), reference->model->handles.size());
  EXPECT_EQ(fromScene->model->contacts.size(), reference->model->contacts.size());
  EXPECT_EQ(fromScene->graph->states().size(), reference->graph->states().size());
  EXPECT_EQ(fromScene->graph->transitions().size(), reference->graph->transitions().size());
  EXPECT_EQ(fromScene->graph->chains().size(), reference->graph->chains().size());
  ASSERT_EQ(fromScene->initial.size(), reference->initial.size());
  EXPECT_LT((fromScene->initial - reference->initial).norm(), 1e-12);
}

TEST(SceneFile, SettingsAndRules) {
  TempDir dir;
  writePickPlaceModels(dir);
  const SceneFile scene = loadText(dir, std::string(kPickPlaceScene) + R"(
rules:
  - {grippers: "arm/.*", handles: "box/top", allow: false}
  - {handles: ".*", allow: true}
planner:
  name: mrrt
  parameters: {range: 0.3, leaf_tracking: false}
  optimizer: {name: shortcut, parameters: {iterations: 50}}
  seed: 42
  time_limit: 12.5
  max_iterations: 3000
  threads: 2
)");
  ASSERT_EQ(scene.cell.graphRules.size(), 2u);
  EXPECT_EQ(scene.cell.graphRules[0].grippers, "arm/.*");
  EXPECT_EQ(scene.cell.graphRules[0].handles, "box/top");
  EXPECT_FALSE(scene.cell.graphRules[0].allow);
  EXPECT_EQ(scene.cell.graphRules[1].grippers, ".*");
  EXPECT_TRUE(scene.cell.graphRules[1].allow);
  SolveSettings expected;
  expected.planner = "mrrt";
  expected.plannerParameters = {"range=0.3", "leaf_tracking=false"};
  expected.optimizer = "shortcut";
  expected.optimizerParameters = {"iterations=50"};
  expected.seed = 42;
  expected.timeLimit = 12.5;
  expected.maxIterations = 3000;
  expected.threads = 2;
  EXPECT_EQ(scene.settings, expected);
}

TEST(SceneFile, TaskModelKeys) {
  TempDir dir;
  writePickPlaceModels(dir);
  const SceneFile scene = loadText(dir, std::string(kPickPlaceScene) + R"(
initial_grasps: [{gripper: arm/gripper, handle: box/top}]
goal_grasps:
  - {gripper: arm/gripper, handle: box/side_x_minus}
goal_configuration:
  arm/elbow_joint: 0.5
  box: {xyz: [0.6, -0.2, 0.7]}
locked_joints:
  - {joint: arm/left_finger_joint, value: 0.03}
  - {joint: arm/wrist_3_joint, value: [0.1], states: [free]}
state_rules:
  - {grippers: [arm/gripper], handles: [""], allow: true}
  - {grippers: [arm/gripper], handles: [box/top|box/side_.*], allow: true}
projection: {tolerance: 0.01, error_threshold: 1.0e-6, max_iterations: 25}
)");
  const TaskModel& t = scene.cell.task;
  EXPECT_EQ(t.initialGrasps, (std::vector<HeldHandle>{{"arm/gripper", "box/top"}}));
  EXPECT_EQ(t.goalGrasps, (std::vector<HeldHandle>{{"arm/gripper", "box/side_x_minus"}}));
  EXPECT_EQ(t.goalConfiguration.at("arm/elbow_joint"), std::vector<double>{0.5});
  EXPECT_EQ(t.goalConfiguration.at("box/root_joint"),
            (std::vector<double>{0.6, -0.2, 0.7, 0, 0, 0, 1}));
  ASSERT_EQ(t.lockedJoints.size(), 2u);
  EXPECT_EQ(t.lockedJoints[1], (LockedJoint{"arm/wrist_3_joint", {0.1}, {"free"}}));
  ASSERT_EQ(t.stateRules.size(), 2u);
  EXPECT_EQ(t.stateRules[0], (StateRule{{"arm/gripper"}, {""}, true}));
  EXPECT_EQ(t.projectionTolerance, 0.01);
  EXPECT_EQ(t.errorThreshold, 1e-6);
  EXPECT_EQ(t.maxProjectionIterations, 25);
}

TEST(SceneFile, CollisionAndPreplacementKeys) {
  TempDir dir;
  writePickPlaceModels(dir);
  const SceneFile scene = loadText(dir, std::string(kPickPlaceScene) + R"(
margins:
  - {pair_type: robot-environment, margin: 0.01}
  - {pair_type: object-environment, margin: 0.002}
  - {bodies: arm, margin: 0.02}
  - {bodies: [arm/left_finger_link, box], margin: 0}
disabled_collisions:
  - [arm/right_finger_link, box/base_link]
  - [arm/base_link, table/table_link]
preplacement:
  - {object: box, distance: 0.1}
  - {object: box, contact: box/bottom, distance: 0.03}
)");
  const TaskModel& t = scene.cell.task;
  SecurityMargins types;
  types.robotEnvironment = 0.01;
  types.objectEnvironment = 0.002;
  EXPECT_EQ(t.pairTypeMargins, types);
  EXPECT_EQ(t.marginOverrides,
            (std::vector<MarginOverride>{{"arm", "", 0.02}, {"arm/left_finger_link", "box", 0.0}}));
  EXPECT_EQ(t.disabledPairs, (std::vector<DisabledPair>{{"arm/right_finger_link", "box/base_link"},
                                                        {"arm/base_link", "table/table_link"}}));
  EXPECT_EQ(t.preplacementDistances,
            (std::vector<PreplacementDistance>{{"box", "", 0.1}, {"box", "box/bottom", 0.03}}));
  // The problem built from the scene applies them.
  ProblemOptions o;
  o.computeAcm = false;
  const auto problem = buildProblem(scene.cell, ImportOptions(), o);
  EXPECT_EQ(problem->collision->options().disabledPairs, t.disabledPairs);
  EXPECT_EQ(problem->collision->options().marginOverrides, t.marginOverrides);
}

TEST(SceneFile, BalanceKey) {
  TempDir dir;
  writePickPlaceModels(dir);
  // The built-in arm has inertials; any two of its links can be named as feet.
  const SceneFile scene = loadText(dir, std::string(kPickPlaceScene) + R"(
balance:
  - robot: arm
    left_foot: arm/wrist_1_joint
    right_foot: arm/wrist_2_link
    com_of: arm/elbow_joint
    com_mask: [true, true, false]
)");
  ASSERT_EQ(scene.cell.task.balance.size(), 1u);
  EXPECT_EQ(scene.cell.task.balance[0], (BalanceConstraint{"arm",
                                                           "arm/wrist_1_joint",
                                                           "arm/wrist_2_link",
                                                           {"arm/elbow_joint"},
                                                           {true, true, false}}));
}

TEST(SceneFile, BalanceOfARobotWithoutInertialsNamesTheRobotAndWhatToAdd) {
  TempDir dir;
  dir.write("legs.urdf", R"(<robot name="legs">
  <link name="pelvis"/><link name="left"/><link name="right"/>
  <joint name="left_hip" type="revolute"><parent link="pelvis"/><child link="left"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="right_hip" type="revolute"><parent link="pelvis"/><child link="right"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)");
  const ImportError e = expectImportError([&] {
    loadText(dir, R"(robots:
  - name: legs
    urdf: legs.urdf
    root_joint: floating
    bounds: {lower: [-1, -1, 0], upper: [1, 1, 2]}
balance: {robot: legs, left_foot: legs/left_hip, right_foot: legs/right_hip}
)");
  });
  EXPECT_EQ(e.line(), 6) << e.what();
  EXPECT_NE(std::string(e.what()).find("'legs'"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("add <inertial> elements"), std::string::npos) << e.what();
}

TEST(SceneFile, DefaultsWithoutOptionalKeys) {
  TempDir dir;
  writePickPlaceModels(dir);
  const SceneFile scene = loadText(dir, R"(
objects:
  - name: box
    urdf: models/box.urdf
)");
  EXPECT_EQ(scene.cell.name, "cell") << "the file's stem";
  EXPECT_EQ(scene.settings, SolveSettings());
  ASSERT_EQ(scene.cell.parts.size(), 1u);
  EXPECT_EQ(scene.cell.parts[0].rootJoint, JointType::Floating) << "objects float by default";
  EXPECT_TRUE(scene.cell.parts[0].source.srdf.empty());
  ASSERT_FALSE(scene.warnings.empty());
  EXPECT_NE(scene.warnings[0].find("no bounds"), std::string::npos) << scene.warnings[0];
}

TEST(SceneFile, AnnotationsAddOverrideAndRemove) {
  TempDir dir;
  writePickPlaceModels(dir);
  const PartAnnotations srdf = annotationsOf(exampleCell("pick-place").parts[2]);
  ASSERT_GE(srdf.handles.size(), 2u);
  const std::string kept = srdf.handles[0].name, removed = srdf.handles[1].name;
  const SceneFile scene = loadText(dir, R"(
objects:
  - name: box
    urdf: models/box.urdf
    srdf: models/box.srdf
    bounds: {lower: [0, 0, 0], upper: [1, 1, 1]}
    annotations:
      remove: [)" + removed + R"(]
      handles:
        - name: )" + kept + R"(
          mask: "111110"
          clearance: 0.07
        - name: corner
          link: )" + srdf.handles[0].link + R"(
          pose: {xyz: [0.1, 0, 0], quaternion: [0, 0, 0.70710678, 0.70710678]}
          mask: [true, true, true, false, false, true]
          approach: [0, 0, -2]
      grippers:
        - name: magnet
          link: )" + srdf.handles[0].link + R"(
          clearance: 0.01
      contacts:
        - name: tri
          link: )" + srdf.handles[0].link + R"(
          points: [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
          polygons: [[0, 1, 2]]
)");
  const CellPart& box = scene.cell.parts.at(0);
  ASSERT_TRUE(box.annotations.has_value());
  const PartAnnotations& a = *box.annotations;
  ASSERT_EQ(a.handles.size(), srdf.handles.size());  // one removed, one added
  const auto find = [&](const std::string& name) -> const HandleAnnotation* {
    for (const auto& h : a.handles)
      if (h.name == name) return &h;
    return nullptr;
  };
  EXPECT_EQ(find(removed), nullptr);
  const HandleAnnotation* k = find(kept);
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->mask, (DofMask{true, true, true, true, true, false}));
  EXPECT_DOUBLE_EQ(k->clearance, 0.07);
  EXPECT_TRUE(k->position.isApprox(srdf.handles[0].position)) << "not given: kept from the SRDF";
  EXPECT_EQ(k->link, srdf.handles[0].link);
  const HandleAnnotation* c = find("corner");
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->position.isApprox(SE3(Quaternion(1, 0, 0, 1), Vector3(0.1, 0, 0))));
  EXPECT_EQ(c->mask, (DofMask{true, true, true, false, false, true}));
  EXPECT_TRUE(c->approachingDirection.isApprox(-Vector3::UnitZ()));
  ASSERT_EQ(a.grippers.size(), 1u);
  EXPECT_EQ(a.grippers[0].name, "magnet");
  EXPECT_TRUE(a.grippers[0].position.isApprox(SE3()));
  ASSERT_EQ(a.contacts.size(), srdf.contacts.size() + 1);
  EXPECT_EQ(a.contacts.back().polygons, (std::vector<std::vector<int>>{{0, 1, 2}}));
  // The model built from the cell has them, prefixed.
  const Cell cell = buildCell(scene.cell, ImportOptions());
  bool found = false;
  for (const auto& h : cell.model->handles) found = found || h.name == "box/corner";
  EXPECT_TRUE(found);
}

TEST(SceneFile, PackagePathsAndCommandLineRoots) {
  TempDir dir;
  // A package "widgets" with a mesh referred to by package://, outside the scene's folder.
  dir.write("pkgs/widgets/meshes/cube.stl",
            "solid c\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
            "endloop\nendfacet\nendsolid c\n");
  dir.write("pkgs/widgets/urdf/thing.urdf", R"(<robot name="thing"><link name="base">
    <collision><geometry><mesh filename="package://widgets/meshes/cube.stl"/></geometry></collision>
    </link></robot>)");
  const std::string scene = R"(
package_paths: [../pkgs, ../missing]
environment:
  - name: thing
    urdf: package://widgets/urdf/thing.urdf
)";
  std::filesystem::create_directories(dir.path() / "scenes");
  const auto file = dir.write("scenes/s.yaml", scene);
  const SceneFile loaded = loadSceneFile(file);
  ASSERT_EQ(loaded.packageRoots.size(), 1u) << "the missing folder is skipped";
  EXPECT_EQ(loaded.packageRoots[0], (dir.path() / "pkgs").lexically_normal());
  bool warned = false;
  for (const auto& w : loaded.warnings)
    warned = warned || w.find("../missing") != std::string::npos;
  EXPECT_TRUE(warned);
  const ModelSource& source = loaded.cell.parts.at(0).source;
  ASSERT_EQ(source.meshes.size(), 1u) << "meshes are embedded";
  EXPECT_EQ(source.meshes.begin()->first, "package://widgets/meshes/cube.stl");
  // Self-contained: builds with no package root at all.
  ImportOptions none;
  none.useRosPackagePath = false;
  EXPECT_EQ(buildCell(loaded.cell, none).model->collisionGeometries.size(), 1u);

  SceneOptions cli;
  cli.packageRoots = {dir.path() / "pkgs"};
  cli.embedMeshes = false;
  const SceneFile viaCli = loadSceneFile(file, cli);
  EXPECT_EQ(viaCli.packageRoots.front(), (dir.path() / "pkgs").lexically_normal())
      << "command-line roots come first";
  EXPECT_TRUE(viaCli.cell.parts.at(0).source.meshes.empty());
}

// --- errors ----------------------------------------------------------------------------------

struct ErrorCase {
  const char* name;
  std::string scene;
  int line;
  const char* element;
  std::vector<const char*> phrases;
};

const char* kArm = R"(
robots:
  - name: arm
    urdf: models/arm.urdf
    srdf: models/arm.srdf
)";

std::vector<ErrorCase> errorCases() {
  const std::string arm = kArm;
  const std::string box = R"(
objects:
  - name: box
    urdf: models/box.urdf
    srdf: models/box.srdf
    bounds: {lower: [0, 0, 0], upper: [1, 1, 1]}
)";
  return {
      {"UnknownTopKey",
       arm + "robot: []\n",
       6,
       "robot",
       {"unknown key 'robot'", "did you mean 'robots'?", "valid keys: name, summary"}},
      {"UnknownPartKey",
       arm + "    psoe: {xyz: [0, 0, 0]}\n",
       6,
       "robots[0] (arm).psoe",
       {"unknown key 'psoe'", "did you mean 'pose'", "root_joint"}},
      {"DuplicateKey",
       arm + "    urdf: models/arm.urdf\n",
       6,
       "robots[0] (arm).urdf",
       {"given twice", "first at line 4"}},
      {"WrongType",
       arm + "    pose: {xyz: 'up'}\n",
       6,
       "robots[0] (arm).pose.xyz",
       {"expected a list of 3 numbers", "'up'"}},
      {"NotANumber",
       arm + "    pose: {xyz: [0, zero, 0]}\n",
       6,
       "robots[0] (arm).pose.xyz[1]",
       {"'zero' is not a number"}},
      {"MissingFile",
       "robots:\n  - name: arm\n    urdf: models/nope.urdf\n",
       3,
       "robots[0] (arm).urdf",
       {"cannot read the URDF file 'models/nope.urdf'", "models/nope.urdf)"}},
      {"MissingUrdfKey", "robots:\n  - name: arm\n", 2, "robots[0] (arm)", {"missing 'urdf'"}},
      {"BadRpy",
       arm + "    pose: {rpy: [0, 0]}\n",
       6,
       "robots[0] (arm).pose.rpy",
       {"expected 3 numbers (roll pitch yaw, radians), got 2"}},
      {"ZeroQuaternion",
       arm + "    pose: {quaternion: [0, 0, 0, 0]}\n",
       6,
       "robots[0] (arm).pose.quaternion",
       {"the quaternion has norm 0; a rotation quaternion must have norm 1"}},
      {"RpyAndQuaternion",
       arm + "    pose: {rpy: [0, 0, 0], quaternion: [0, 0, 0, 1]}\n",
       6,
       "robots[0] (arm).pose",
       {"both rpy and quaternion"}},
      {"BoundsInverted",
       "objects:\n  - name: box\n    urdf: models/box.urdf\n    bounds: {lower: [0, 2, 0], upper: "
       "[1, 1, 1]}\n",
       4,
       "objects[0] (box).bounds",
       {"lower y = 2", "above upper y = 1"}},
      {"BoundsOnFixedRoot",
       arm + "    bounds: {lower: [0, 0, 0], upper: [1, 1, 1]}\n",
       6,
       "robots[0] (arm).bounds",
       {"root joint is fixed"}},
      {"EnvironmentMoves",
       "environment:\n  - name: t\n    urdf: models/table.urdf\n    root_joint: floating\n",
       4,
       "environment[0] (t).root_joint",
       {"environment parts never move"}},
      {"UnknownRootJoint",
       arm + "    root_joint: wobbly\n",
       6,
       "robots[0] (arm).root_joint",
       {"unknown root joint 'wobbly'", "fixed, planar or floating"}},
      {"DuplicatePart",
       arm + "  - name: arm\n    urdf: models/arm.urdf\n",
       6,
       "robots[1] (arm).name",
       {"already defined at line 3"}},
      {"UnknownJoint",
       arm + "initial:\n  arm/shoulder_pan: 0.5\n",
       7,
       "initial.arm/shoulder_pan",
       {"no joint 'arm/shoulder_pan'", "arm/shoulder_pan_joint"}},
      {"UnknownObject",
       arm + "goal:\n  crate: {xyz: [0, 0, 0]}\n",
       7,
       "goal.crate",
       {"'crate' is neither a part nor a prefixed joint", "parts: arm"}},
      {"WrongValueCount",
       box + "initial:\n  box/root_joint: [1, 2, 3]\n",
       8,
       "initial.box/root_joint",
       {"takes 7 value(s)", "got 3"}},
      {"PoseOfFixedPart",
       arm + "initial:\n  arm: {xyz: [0, 0, 0]}\n",
       7,
       "initial.arm",
       {"fixed root"}},
      {"UnknownLink",
       box + "    annotations:\n      handles:\n        - {name: h, link: lid}\n",
       9,
       "objects[0] (box).annotations.handles[0].link",
       {"no link 'lid'", "links: "}},
      {"BadMask",
       box + "    annotations:\n      handles:\n        - {name: top, mask: \"1111\"}\n",
       9,
       "objects[0] (box).annotations.handles[0].mask",
       {"bad mask '1111'", "\"111110\""}},
      {"RemoveUnknown",
       box + "    annotations:\n      remove: [nothing]\n",
       8,
       "objects[0] (box).annotations.remove[0]",
       {"no annotation 'nothing' to remove", "top"}},
      {"PolygonIndex",
       box + "    annotations:\n      contacts:\n        - {name: c, link: base_link, points: [[0, "
             "0, 0], [1, 0, 0], [0, 1, 0]], polygons: [[0, 1, 3]]}\n",
       9,
       "objects[0] (box).annotations.contacts[0].polygons[0]",
       {"point index 3 is out of range"}},
      {"UnknownGripperOfAGrasp",
       arm + box.substr(1) + "goal_grasps:\n  - {gripper: arm/griper, handle: box/top}\n",
       12,
       "goal_grasps[0].gripper",
       {"no gripper 'arm/griper'", "did you mean 'arm/gripper'?"}},
      {"LockedValueOutsideLimits",
       arm + "locked_joints:\n  - {joint: arm/left_finger_joint, value: 0.2}\n",
       7,
       "locked_joints[0].joint",
       {"outside its limits", "[0, 0.05]"}},
      {"StateRuleListsOfUnequalLength",
       arm + "state_rules:\n  - {grippers: [arm/gripper], handles: [], allow: true}\n",
       7,
       "state_rules[0]",
       {"1 gripper patterns and 0 handle patterns"}},
      {"UnknownBalanceKey",
       arm + "balance:\n  robot: arm\n  left_fot: arm/wrist_1_joint\n",
       8,
       "balance.left_fot",
       {"did you mean 'left_foot'?"}},
      {"BalanceFootUnknown",
       arm + "balance:\n  robot: arm\n  left_foot: arm/ankle\n  right_foot: arm/wrist_2_link\n",
       7,
       "balance",
       {"balance of 'arm'", "left foot 'arm/ankle' is neither a joint nor a link"}},
      {"BalanceOfAnObject",
       arm + box.substr(1) +
           "balance:\n  robot: box\n  left_foot: box/base_link\n  right_foot: box/base_link\n",
       12,
       "balance",
       {"'box' is an object, not a robot"}},
      {"BalanceMaskKeepsNothing",
       arm + "balance:\n  robot: arm\n  left_foot: arm/wrist_1_joint\n  right_foot: "
             "arm/wrist_2_link\n  com_mask: [false, false, false]\n",
       10,
       "balance.com_mask",
       {"keeps no component"}},
      {"MarginOfAnUnknownPart",
       arm + box.substr(1) + "margins:\n  - {bodies: [arm, bx], margin: 0.01}\n",
       12,
       "margins[0]",
       {"'bx' is not a part or a link of the cell", "did you mean 'box'?"}},
      {"NegativeMargin",
       arm + "margins:\n  - {bodies: arm, margin: -0.01}\n",
       7,
       "margins[0].margin",
       {"the margin is negative"}},
      {"UnknownPairType",
       arm + "margins:\n  - {pair_type: robot-enviroment, margin: 0.01}\n",
       7,
       "margins[0].pair_type",
       {"did you mean 'robot-environment'?"}},
      {"MarginGivenTwice",
       arm + "margins:\n  - {bodies: arm, margin: 0.01}\n  - {bodies: arm, margin: 0.02}\n",
       8,
       "margins[1]",
       {"have a margin already", "first at line 7"}},
      {"UnknownMarginKey",
       arm + "margins:\n  - {bodys: arm, margin: 0.01}\n",
       7,
       "margins[0].bodys",
       {"did you mean 'bodies'?"}},
      {"DisabledPairOfAnUnknownLink",
       arm + box.substr(1) + "disabled_collisions:\n  - [arm/hand_link, box/base_lnk]\n",
       12,
       "disabled_collisions[0]",
       {"'box/base_lnk' is not a link of the cell", "did you mean 'box/base_link'?"}},
      {"DisabledPairOfOneLink",
       arm + "disabled_collisions:\n  - [arm/hand_link]\n",
       7,
       "disabled_collisions[0]",
       {"expected two prefixed link names, got 1"}},
      {"PreplacementOfAnotherPartsContact",
       arm + box.substr(1) + "preplacement:\n  - {object: box, contact: box/top, distance: 0.1}\n",
       12,
       "preplacement[0]",
       {"'box/top' is not a contact of 'box'", "its contacts: box/bottom"}},
      {"PreplacementOfARobot",
       arm + "preplacement:\n  - {object: arm, distance: 0.1}\n",
       7,
       "preplacement[0]",
       {"no object part 'arm'"}},
      {"UnknownProjectionKey",
       arm + "projection: {tolerence: 1}\n",
       6,
       "projection.tolerence",
       {"did you mean 'tolerance'?"}},
      {"BadRegex",
       arm + "rules:\n  - {grippers: \"arm/(\", allow: false}\n",
       7,
       "rules[0].grippers",
       {"not a valid regular expression"}},
      {"RuleWithoutAllow",
       arm + "rules:\n  - {grippers: \".*\"}\n",
       7,
       "rules[0]",
       {"missing 'allow'"}},
      {"BadTimeLimit", arm + "planner:\n  time_limit: -3\n", 7, "planner", {"time"}},
      {"BadSeed", arm + "planner:\n  seed: -1\n", 7, "planner.seed", {"'-1' is not an integer"}},
      {"YamlSyntax", arm + "initial: [unclosed\n", 7, "", {"YAML syntax error"}},
      {"EmptyScene", "name: nothing\n", 1, "", {"the scene has no part"}},
  };
}

class SceneFileError : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(SceneFileError, NamesFileLineKeyAndFix) {
  const ErrorCase& c = GetParam();
  TempDir dir;
  writePickPlaceModels(dir);
  const ImportError e = expectImportError([&] { loadText(dir, c.scene); });
  EXPECT_EQ(e.file(), (dir.path() / "cell.yaml").string()) << e.what();
  EXPECT_EQ(e.line(), c.line) << e.what();
  EXPECT_EQ(e.element(), c.element) << e.what();
  for (const char* phrase : c.phrases)
    EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos)
        << "'" << phrase << "' not in: " << e.what();
}

INSTANTIATE_TEST_SUITE_P(Cases, SceneFileError, ::testing::ValuesIn(errorCases()),
                         [](const auto& info) { return std::string(info.param.name); });

// --- the documented example on the third-party models ----------------------------------------

TEST(SceneFileConformance, Ur5TableBoxExampleBuildsItsProblem) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  SceneOptions options;
  options.packageRoots = {data};  // wherever the data is, not only ../../../shared/data
  options.useRosPackagePath = false;
  const SceneFile scene = loadSceneFile(
      std::filesystem::path(AFFORD_SOURCE_DIR) / "docs/examples/ur5-box.yaml", options);
  for (const auto& w : scene.warnings) std::cout << "warning: " << w << "\n";
  EXPECT_EQ(scene.cell.name, "ur5-box");
  ASSERT_EQ(scene.cell.parts.size(), 3u);
  EXPECT_FALSE(scene.cell.parts[0].source.meshes.empty()) << "UR5 meshes embedded";
  EXPECT_EQ(scene.settings.planner, "mrrt");
  EXPECT_EQ(scene.settings.plannerParameters, std::vector<std::string>{"range=0.2"});

  ProblemOptions o;
  o.acm.samples = 200;
  ImportOptions none;  // everything is embedded: no file system needed
  none.useRosPackagePath = false;
  const auto problem = buildProblem(scene.cell, none, o);
  const Model& model = *problem->model;
  EXPECT_EQ(model.nq, 6 + 7);  // six UR5 joints and the box's floating root
  ASSERT_EQ(model.grippers.size(), 1u);
  EXPECT_EQ(model.grippers[0].name, "ur5/gripper");
  EXPECT_EQ(model.handles.size(), 2u);
  EXPECT_EQ(model.handles[1].mask, (DofMask{true, true, true, true, true, false}))
      << "the scene's mask edit";
  EXPECT_GE(problem->graph->numberOfGraspStates(), 3) << "free, and a grasp per handle";
  const Vector q = problem->initial;
  const Joint& box = model.joints[model.jointIndex("box/root_joint")];
  EXPECT_NEAR(q[box.idxQ + 2], 0.745, 1e-12);
  EXPECT_NEAR(q[model.joints[model.jointIndex("ur5/elbow_joint")].idxQ], 1.5708, 1e-12);
  ASSERT_EQ(problem->goalJointValues.count("box/root_joint"), 1u);
}

}  // namespace
}  // namespace afford
