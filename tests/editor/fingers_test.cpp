// Gripper finger joints through every layer: a scene file's `fingers` key, the project file,
// an edit, its undo, and the reloaded project; the SRDF-derived fingers the end-effector
// helper proposes; scene errors with their line.
#include <gtest/gtest.h>

#include <fstream>

#include "afford/cell/examples.hpp"
#include "afford/editor/commands.hpp"
#include "afford/editor/geometry.hpp"
#include "afford/io/import_error.hpp"
#include "afford/io/urdf.hpp"
#include "afford/scene/scene_file.hpp"
#include "afford/storage/project_database.hpp"
#include "editor_test_support.hpp"

namespace afford::editor {
namespace {

namespace fs = std::filesystem;

void writeFile(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

/// The pick-place models and a scene that edits the arm's gripper: `gripperKey` is one more
/// key of it ("fingers: [...]").
fs::path writeScene(const test::TempFolder& dir, const std::string& gripperKey) {
  for (const CellPart& part : exampleCell("pick-place").parts) {
    writeFile(dir / ("models/" + part.prefix + ".urdf"), part.source.urdf);
    writeFile(dir / ("models/" + part.prefix + ".srdf"), part.source.srdf);
  }
  const fs::path scene = dir / "cell.yaml";
  writeFile(scene, R"(name: fingers
robots:
  - name: arm
    urdf: models/arm.urdf
    srdf: models/arm.srdf
    annotations:
      grippers:
        - name: gripper
          )" + gripperKey +
                       R"(
environment:
  - name: table
    urdf: models/table.urdf
    srdf: models/table.srdf
    pose: {xyz: [0.55, 0, 0]}
objects:
  - name: box
    urdf: models/box.urdf
    srdf: models/box.srdf
    root_joint: floating
    bounds: {lower: [0, -0.6, 0], upper: [1, 0.6, 1.2]}
initial:
  box: {xyz: [0.45, 0.2, 0.45]}
)");
  return scene;
}

const std::vector<FingerJoint>& fingersOf(const ProjectState& state) {
  return state.cell.parts.at(0).annotations.value().grippers.at(0).fingers;
}

TEST(Fingers, SceneToProjectToEditToUndoKeepsEveryValue) {
  test::TempFolder dir;
  const SceneFile scene = loadSceneFile(
      writeScene(dir, "fingers: [{joint: left_finger_joint, open: 0.045, closed: 0.02}]"));
  const std::vector<FingerJoint> fromScene{{"left_finger_joint", 0.045, 0.02}};
  ProjectState start;
  start.cell = scene.cell;
  start.settings = scene.settings;
  ASSERT_EQ(fingersOf(start), fromScene);
  {
    Project project(start);
    auto db = storage::ProjectDatabase::create(dir / "p.afford");
    project.save(db);
  }
  auto db = storage::ProjectDatabase::open(dir / "p.afford");
  Project loaded = Project::load(db);
  EXPECT_EQ(fingersOf(loaded.state()), fromScene);
  // The model the planner gets: prefixed, and locked open while planning.
  EXPECT_EQ(buildCell(loaded.cell(), ImportOptions()).model->grippers.at(0).fingers,
            (std::vector<FingerJoint>{{"arm/left_finger_joint", 0.045, 0.02}}));

  GripperAnnotation edited = loaded.cell().parts[0].annotations->grippers[0];
  edited.fingers[0].closed = 0.03;
  loaded.execute(editGripper("arm", "gripper", edited));
  loaded.save(db);
  EXPECT_EQ(fingersOf(Project::load(storage::ProjectDatabase::open(dir / "p.afford")).state()),
            edited.fingers);
  loaded.undo();
  loaded.save(db);
  const Project reloaded = Project::load(storage::ProjectDatabase::open(dir / "p.afford"));
  EXPECT_EQ(fingersOf(reloaded.state()), fromScene);
}

TEST(Fingers, AGripperTheSceneDoesNotGiveFingersKeepsTheSrdfOnes) {
  test::TempFolder dir;
  const SceneFile scene = loadSceneFile(writeScene(dir, "fingers: []"));  // none: cleared
  ProjectState state;
  state.cell = scene.cell;
  EXPECT_TRUE(fingersOf(state).empty());
  // Without the key, the SRDF's (end_effector "hand", group_states open and closed).
  test::TempFolder other;
  state.cell = loadSceneFile(writeScene(other, "clearance: 0.02")).cell;
  EXPECT_EQ(fingersOf(state), (std::vector<FingerJoint>{{"left_finger_joint", 0.04, 0.025}}));
}

TEST(Fingers, TheHelperProposesTheSrdfFingersForALink) {
  const CellDescription cell = exampleCell("pick-place");
  EXPECT_EQ(suggestFingers(cell.parts[0], "hand_link"),
            (std::vector<FingerJoint>{{"left_finger_joint", 0.04, 0.025}}));
  EXPECT_TRUE(suggestFingers(cell.parts[0], "base_link").empty());  // the root
  EXPECT_THROW(suggestFingers(cell.parts[0], "no_link"), std::invalid_argument);
}

TEST(Fingers, SceneErrorsNameTheLineAndTheJoints) {
  test::TempFolder dir;
  auto message = [&](const std::string& fingers) {
    try {
      loadSceneFile(writeScene(dir, "fingers: " + fingers));
    } catch (const ImportError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string mimic = message("[{joint: right_finger_joint, open: 0.04, closed: 0}]");
  EXPECT_NE(mimic.find("cell.yaml:9"), std::string::npos) << mimic;
  EXPECT_NE(mimic.find("mimics none"), std::string::npos) << mimic;
  EXPECT_NE(mimic.find("left_finger_joint"), std::string::npos) << mimic;
  const std::string outside = message("[{joint: left_finger_joint, open: 0.2, closed: 0}]");
  EXPECT_NE(outside.find("open value 0.2 is outside its limits [0, 0.05]"), std::string::npos)
      << outside;
  const std::string missing = message("[{joint: left_finger_joint, open: 0.04}]");
  EXPECT_NE(missing.find("missing 'closed'"), std::string::npos) << missing;
}

}  // namespace
}  // namespace afford::editor
