// The scene file's joint_limits and speed_scaling keys (docs/scene-file.md): overrides and
// scalings read into the task, a free root's bounds as HPP's setJointBounds writes them read
// into its part like the part's `bounds`, and every bad value refused at its line.
#include <gtest/gtest.h>

#include <algorithm>

#include "afford/planning/problem_builder.hpp"
#include "scene_test_support.hpp"

namespace afford {
namespace {

using test::expectImportError;
using test::kPickPlaceScene;
using test::loadText;
using test::TempDir;
using test::writePickPlaceModels;

/// The 1-based line of the first line of `text` holding `needle`.
int lineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + int(std::count(text.begin(), text.begin() + std::ptrdiff_t(at), '\n'));
}

/// kPickPlaceScene without the box's `bounds` line.
std::string withoutBoxBounds() {
  std::string text = kPickPlaceScene;
  const std::size_t at = text.find("    bounds:");
  text.erase(at, text.find('\n', at) + 1 - at);
  return text;
}

TEST(SceneLimits, OverridesAndScalingAreReadIntoTheTask) {
  TempDir dir;
  writePickPlaceModels(dir);
  const SceneFile scene = loadText(dir, std::string(kPickPlaceScene) + R"(
joint_limits:
  - {joint: arm/shoulder_pan_joint, lower: -1, upper: 1, velocity: 0.5, acceleration: 2}
  - {joint: arm/elbow_joint, bounds: [-2, 2]}
  - {joint: box/root_joint, velocity: [0.3, 0.3, 0.3, 1, 1, 1]}
speed_scaling: {velocity: 0.5, acceleration: 0.25}
)");
  const TaskModel& task = scene.cell.task;
  const std::vector<JointLimitOverride> expected = {
      {"arm/shoulder_pan_joint", {-1.0}, {1.0}, {0.5}, {2.0}},
      {"arm/elbow_joint", {-2.0}, {2.0}, {}, {}},
      {"box/root_joint", {}, {}, {0.3, 0.3, 0.3, 1.0, 1.0, 1.0}, {}}};
  EXPECT_EQ(task.jointLimits, expected);
  EXPECT_EQ(task.velocityScaling, 0.5);
  EXPECT_EQ(task.accelerationScaling, 0.25);
  ProblemOptions o;
  o.computeAcm = false;
  const auto problem = buildProblem(scene.cell, ImportOptions(), o);
  const Model& m = *problem->model;
  const Joint& elbow = m.joints[m.jointIndex("arm/elbow_joint")];
  EXPECT_EQ(m.upperPositionLimit[elbow.idxQ], 2.0);
  EXPECT_EQ(problem->velocityScaling, 0.5);
}

TEST(SceneLimits, AFreeRootsBoundsAsHppWritesThemAreThePartsBounds) {
  TempDir dir;
  writePickPlaceModels(dir);
  // HPP's setJointBounds("box/root_joint", [...]): (lower, upper) per coordinate, the
  // quaternion's four pairs unbounding it.
  const SceneFile scene = loadText(dir, withoutBoxBounds() + R"(
joint_limits:
  - joint: box/root_joint
    bounds: [0, 1, -0.6, 0.6, 0, 1.2, -1.0001, 1.0001, -1.0001, 1.0001, -1.0001, 1.0001, -1, 1]
)");
  const CellPart& box = scene.cell.parts[2];
  EXPECT_EQ(box.rootLower, Vector3(0, -0.6, 0));
  EXPECT_EQ(box.rootUpper, Vector3(1, 0.6, 1.2));
  EXPECT_TRUE(scene.cell.task.jointLimits.empty()) << "the bounds are the part's, not an override";
  for (const std::string& w : scene.warnings)
    EXPECT_EQ(w.find("no bounds"), std::string::npos) << w;
  // lower/upper say the same.
  const SceneFile same = loadText(dir, withoutBoxBounds() + R"(
joint_limits:
  - {joint: box/root_joint, lower: [0, -0.6, 0], upper: [1, 0.6, 1.2]}
)");
  EXPECT_EQ(same.cell.parts[2].rootLower, box.rootLower);
  EXPECT_EQ(same.cell.parts[2].rootUpper, box.rootUpper);
  // Without either, the root cannot be sampled: warned.
  const SceneFile unbounded = loadText(dir, withoutBoxBounds());
  ASSERT_FALSE(unbounded.warnings.empty());
  EXPECT_NE(unbounded.warnings[0].find("no bounds"), std::string::npos) << unbounded.warnings[0];
}

TEST(SceneLimits, BadLimitsAreRefusedAtTheirLine) {
  TempDir dir;
  writePickPlaceModels(dir);
  struct Case {
    std::string scene, lineWith;
    std::vector<std::string> said;
  };
  const std::string base = kPickPlaceScene;
  const std::vector<Case> cases = {
      {base + "joint_limits:\n  - {joint: arm/elbow_joint, velocty: 1}\n",
       "velocty",
       {"unknown key 'velocty'", "did you mean 'velocity'"}},
      {base + "joint_limits:\n  - {joint: arm/elbow_jiont, velocity: 1}\n",
       "elbow_jiont",
       {"no joint 'arm/elbow_jiont'", "arm/elbow_joint"}},
      {base + "joint_limits:\n  - {joint: arm/elbow_joint, lower: 1, upper: -1}\n",
       "lower: 1",
       {"arm/elbow_joint", "lower 1 is above upper -1"}},
      {base + "joint_limits:\n  - {joint: arm/elbow_joint, bounds: [-3, 2]}\n",
       "bounds: [-3",
       {"wider than the URDF's limits [-2.6, 2.6]"}},
      {base + "joint_limits:\n  - {joint: arm/elbow_joint, velocity: 9}\n",
       "velocity: 9",
       {"above the URDF's 2.5"}},
      {base + "joint_limits:\n  - {joint: arm/elbow_joint, velocity: .nan}\n",
       "velocity: .nan",
       {"not a number"}},
      {base + "joint_limits:\n  - {joint: arm/elbow_joint, lower: 0}\n",
       "lower: 0",
       {"missing 'upper'"}},
      {base + "joint_limits:\n  - {joint: arm/elbow_joint}\n",
       "{joint: arm/elbow_joint}",
       {"overrides nothing"}},
      {base + "joint_limits:\n  - {joint: arm/elbow_joint, velocity: 1}\n"
              "  - {joint: arm/elbow_joint, velocity: 2}\n",
       "velocity: 2",
       {"given twice"}},
      {base + "joint_limits:\n  - {joint: box/root_joint, lower: [0, 0, 0], upper: [1, 1, 1]}\n",
       "box/root_joint",
       {"already given by the part's 'bounds' at line " +
        std::to_string(lineOf(base, "    bounds:"))}},
      {withoutBoxBounds() +
           "joint_limits:\n  - {joint: box/root_joint, bounds: [0, 1, 0, 1, 0, 1, -0.5, 0.5, "
           "-1, 1, -1, 1, -1, 1]}\n",
       "box/root_joint",
       {"rotation coordinate 3", "give [-1, 1] or wider"}},
      {withoutBoxBounds() + "joint_limits:\n  - {joint: box/root_joint, bounds: [0, 1, 0, 1]}\n",
       "box/root_joint",
       {"a floating root takes 3 (lower, upper) pairs", "got 4 numbers"}},
      // The initial elbow value 1 outside the override.
      {base + "joint_limits:\n  - {joint: arm/elbow_joint, lower: -0.5, upper: 0.5}\n",
       "arm/elbow_joint: 1",
       {"limits overridden by joint_limits", "outside its limits [-0.5, 0.5]"}},
      // A locked value outside the override.
      {base + "locked_joints:\n  - {joint: arm/wrist_1_joint, value: 0.8}\n"
              "joint_limits:\n  - {joint: arm/wrist_1_joint, lower: -0.5, upper: 0.5}\n",
       "value: 0.8",
       {"locked joint 'arm/wrist_1_joint'", "outside its limits [-0.5, 0.5]"}},
      {base + "speed_scaling: {velocity: 1.5}\n", "speed_scaling", {"outside (0, 1]"}},
      {base + "speed_scaling: {acceleration: 0}\n", "speed_scaling", {"outside (0, 1]"}},
      {base + "speed_scaling: {velocity: 0.5, jerk: 1}\n", "speed_scaling", {"unknown key 'jerk'"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.scene.substr(c.scene.find(c.lineWith)));
    const ImportError e = expectImportError([&] { loadText(dir, c.scene); });
    EXPECT_EQ(e.line(), lineOf(c.scene, c.lineWith)) << e.what();
    EXPECT_NE(std::string(e.what()).find("cell.yaml"), std::string::npos) << e.what();
    for (const std::string& s : c.said)
      EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace afford
