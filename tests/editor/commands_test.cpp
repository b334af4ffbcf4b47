// The editor's commands on the pick-place example: each applied, undone and redone gives back
// the exact states before and after; failures change nothing; drags merge; notifications;
// the command log replays to the same project, also through a real project file.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "afford/cell/examples.hpp"
#include "afford/editor/commands.hpp"
#include "afford/editor/import.hpp"
#include "afford/editor/serialization.hpp"
#include "afford/io/urdf.hpp"
#include "afford/planning/problem_builder.hpp"
#include "editor_test_support.hpp"

namespace afford::editor {
namespace {

using test::pickPlace;

CellPart secondBox() {
  CellPart box = exampleCell("pick-place").parts[2];
  box.prefix = "box2";
  return box;
}

HandleAnnotation someHandle(const std::string& name, double z) {
  HandleAnnotation h;
  h.name = name;
  h.link = "base_link";
  h.position = SE3::fromRpy(Vector3(0, 0, z), Vector3(0, 1.5707963267948966, 0));
  h.clearance = 0.02;
  h.mask = {true, true, true, false, true, true};
  return h;
}

ContactAnnotation someContact(const std::string& name) {
  ContactAnnotation c;
  c.name = name;
  c.link = "base_link";
  c.points = {
      {0.025, 0.025, 0.05}, {-0.025, 0.025, 0.05}, {-0.025, -0.025, 0.05}, {0.025, -0.025, 0.05}};
  c.polygons = {{0, 1, 2, 3}};
  return c;
}

GripperAnnotation someGripper(const std::string& name) {
  GripperAnnotation g;
  g.name = name;
  g.link = "base_link";
  g.position = SE3::translation(Vector3(0, 0, 0.05));
  g.clearance = 0.01;
  return g;
}

struct Case {
  const char* name;
  std::function<CommandPtr()> make;
};

std::vector<Case> everyCommand() {
  PlaceRequest place;
  place.object = "box";
  place.support = "table/top";
  place.x = 0.5;
  place.y = -0.1;
  place.yaw = 0.4;
  PlaceRequest placeGoal = place;
  placeGoal.role = JointRole::Goal;
  GraspRequest grasp;
  grasp.gripper = "arm/gripper";
  grasp.handle = "box/top";
  SolveSettings settings;
  settings.planner = "mrrt";
  settings.plannerParameters = {"range=0.2"};
  settings.seed = 7;
  return {
      {"import", [] { return importPart(secondBox()); }},
      {"remove", [] { return removePart("box"); }},
      {"rename", [] { return renamePart("box", "crate"); }},
      {"set-pose", [] { return setBasePose("table", SE3::translation(Vector3(0.6, 0.1, 0))); }},
      {"set-info", [] { return setCellInfo("mine", "a cell of mine"); }},
      {"add-gripper", [] { return addGripper("box", someGripper("magnet")); }},
      {"edit-gripper",
       [] {
         return editGripper("arm", "gripper", [] {
           GripperAnnotation g = someGripper("gripper");
           g.link = "hand_link";
           return g;
         }());
       }},
      {"edit-gripper (fingers)",
       [] {
         GripperAnnotation g = annotationsOf(exampleCell("pick-place").parts[0]).grippers[0];
         g.fingers = {{"left_finger_joint", 0.045, 0.02}};
         return editGripper("arm", "gripper", g);
       }},
      {"remove-gripper", [] { return removeGripper("arm", "gripper"); }},
      {"add-handle", [] { return addHandle("box", someHandle("extra", 0.01)); }},
      {"edit-handle", [] { return editHandle("box", "top", someHandle("top", 0.02)); }},
      {"remove-handle", [] { return removeHandle("box", "side_x_plus"); }},
      {"add-contact", [] { return addContact("box", someContact("lid")); }},
      {"edit-contact", [] { return editContact("box", "bottom", someContact("bottom")); }},
      {"remove-contact", [] { return removeContact("table", "top"); }},
      {"set-world-pose (handle)",
       [] {
         return setAnnotationWorldPose(
             "box", FrameAnnotation::Handle, "top",
             SE3::fromRpy(Vector3(0.5, 0.05, 0.47), Vector3(0, 1.4, 0.2)));
       }},
      {"set-world-pose (gripper)",
       [] {
         return setAnnotationWorldPose(
             "arm", FrameAnnotation::Gripper, "gripper",
             SE3::fromRpy(Vector3(0.3, 0.2, 0.6), Vector3(0.1, 0.2, 0.3)));
       }},
      {"set-joint", [] { return setJointValues(JointRole::Initial, "arm/elbow_joint", {0.8}); }},
      {"set-state", [] { return setNamedState("arm", "home", NamedStateRole::Goal); }},
      {"set-state (home)", [] { return setNamedState("arm", "closed", NamedStateRole::Home); }},
      {"clear-joint", [] { return setJointValues(JointRole::Initial, "arm/elbow_joint", {}); }},
      {"set-goal-joint",
       [] { return setJointValues(JointRole::Goal, "arm/shoulder_pan_joint", {0.3}); }},
      {"set-object-pose",
       [] {
         return setObjectPose(JointRole::Goal, "box",
                              SE3::fromRpy(Vector3(0.5, 0.1, 0.45), Vector3(0, 0, 1)));
       }},
      {"place", [place] { return placeObject(place); }},
      {"place-goal", [placeGoal] { return placeObject(placeGoal); }},
      {"grasp", [grasp] { return graspHandle(grasp); }},
      {"set-rules",
       [] {
         return setGraphRules({{"arm/.*", "box/side_.*", false}});
       }},
      {"set-weight", [] { return setGraphWeight("loop | f", 3.0); }},
      {"set-planner", [settings] { return setSolveSettings(settings); }},
      {"set-grasps",
       [] {
         return setTaskGrasps(JointRole::Goal, {{"arm/gripper", "box/top"}});
       }},
      {"set-goal-configuration",
       [] {
         return setGoalConfiguration({{"arm/elbow_joint", {0.7}}});
       }},
      {"lock-joint",
       [] {
         return lockJoint({"arm/wrist_1_joint", {0.1}, {"free"}});
       }},
      {"set-state-rules",
       [] {
         return setStateRules({{{"arm/gripper"}, {"box/side_.*"}, false}, {{""}, {""}, true}});
       }},
      {"set-projection", [] { return setProjectionSettings(0.02, 1e-6, 30); }},
      {"set-joint-limits",
       [] {
         return setJointLimits({"arm/elbow_joint", {-1.5}, {1.5}, {1.0}, {4.0}});
       }},
      // A free root: the bounds go to the part, the velocity stays an override.
      {"set-joint-limits (free root)",
       [] {
         return setJointLimits({"box/root_joint", {0.2, -0.5, 0.3}, {0.9, 0.5, 0.8}, {0.5}, {}});
       }},
      {"set-speed-scaling", [] { return setSpeedScaling(0.5, 0.25); }},
      // Any two links of a robot with inertials can be "feet": the command checks names and
      // masses, not whether the robot can stand.
      {"set-balance",
       [] {
         return setBalance({"arm",
                            "arm/wrist_1_joint",
                            "arm/wrist_2_link",
                            {"arm/elbow_joint"},
                            {true, true, false}});
       }},
      {"set-type-margin", [] { return setPairTypeMargin(PairType::RobotEnvironment, 0.01); }},
      {"set-margin",
       [] {
         return setMarginOverride({"arm", "", 0.02});
       }},
      {"set-margin (link and part)",
       [] {
         return setMarginOverride({"arm/left_finger_link", "box", 0.0});
       }},
      {"disable-collision",
       [] {
         return disableCollisionPair({"arm/right_finger_link", "box/base_link"});
       }},
      {"set-preplacement",
       [] {
         return setPreplacementDistance({"box", "", 0.1});
       }},
      {"set-preplacement (contact)",
       [] {
         return setPreplacementDistance({"box", "box/bottom", 0.02});
       }},
  };
}

TEST(EditorCommands, EveryCommandUndoesAndRedoesToTheExactStates) {
  for (const Case& c : everyCommand()) {
    SCOPED_TRACE(c.name);
    Project project(pickPlace());
    const ProjectState before = project.state();
    project.execute(c.make());
    const ProjectState after = project.state();
    EXPECT_FALSE(differences(before, after).empty()) << "the command changed nothing";
    // The result is still a cell buildCell accepts.
    EXPECT_NO_THROW(buildCell(after.cell, ImportOptions()));
    project.undo();
    EXPECT_SAME_STATE(project.state(), before);
    project.redo();
    EXPECT_SAME_STATE(project.state(), after);
    project.undo();
    EXPECT_SAME_STATE(project.state(), before);
    // The log form recreates the command: replayed on the state before, the same after.
    Project replayed(before);
    replayed.replay(nlohmann::json::array(
        {toJson(*commandFromJson(nlohmann::json::parse(project.commandLog().back().command)))}));
    EXPECT_SAME_STATE(replayed.state(), after);
  }
}

TEST(EditorCommands, RefusedCommandsChangeNothing) {
  HandleAnnotation noLink = someHandle("h", 0);
  noLink.link = "no_such_link";
  ContactAnnotation badPolygon = someContact("c");
  badPolygon.polygons = {{0, 1, 7}};
  PlaceRequest nowhere;
  nowhere.object = "box";
  nowhere.support = "no/support";
  GraspRequest noGripper;
  noGripper.gripper = "arm/none";
  noGripper.handle = "box/top";
  SolveSettings badSettings;
  badSettings.threads = 0;
  CellPart duplicate = secondBox();
  duplicate.prefix = "box";
  const std::vector<std::function<CommandPtr()>> refused = {
      [&] { return importPart(duplicate); },
      [] { return removePart("nothing"); },
      [] { return renamePart("box", "arm"); },
      [] { return renamePart("box", "a/b"); },
      [] { return setBasePose("nothing", SE3()); },
      [&] { return addHandle("box", noLink); },
      [] { return addHandle("box", someHandle("top", 0)); },  // name taken
      [&] { return addContact("box", badPolygon); },
      [] { return removeGripper("arm", "nothing"); },
      [] { return setAnnotationWorldPose("box", FrameAnnotation::Handle, "nothing", SE3()); },
      [] { return setAnnotationWorldPose("box", FrameAnnotation::Gripper, "top", SE3()); },
      [] { return setAnnotationWorldPose("nobody", FrameAnnotation::Handle, "top", SE3()); },
      [] {
        return setAnnotationWorldPose("box", FrameAnnotation::Handle, "top",
                                      SE3::translation(Vector3(std::nan(""), 0, 0)));
      },
      [] { return setNamedState("arm", "nowhere", NamedStateRole::Initial); },
      [] { return setNamedState("nobody", "home", NamedStateRole::Initial); },
      [] {  // a mimic joint is no finger
        GripperAnnotation g = someGripper("g");
        g.fingers = {{"right_finger_joint", 0.04, 0.0}};
        return addGripper("arm", g);
      },
      [] {  // closed beyond the joint's limits
        GripperAnnotation g = someGripper("g");
        g.fingers = {{"left_finger_joint", 0.04, -0.01}};
        return addGripper("arm", g);
      },
      [] { return setJointValues(JointRole::Initial, "arm/no_joint", {1.0}); },
      [] {
        return setJointValues(JointRole::Initial, "arm/elbow_joint", {1.0, 2.0});
      },
      [] { return setObjectPose(JointRole::Initial, "arm", SE3()); },  // fixed root
      [&] { return placeObject(nowhere); },
      [&] { return graspHandle(noGripper); },
      [] {
        return setGraphRules({{"(", ".*", true}});
      },
      [] { return setGraphWeight("no such transition", 1.0); },
      [] { return setGraphWeight("loop | f", -1.0); },
      [&] { return setSolveSettings(badSettings); },
      [] {
        return setTaskGrasps(JointRole::Goal, {{"arm/gripper", "box/no_such_handle"}});
      },
      [] {
        return setTaskGrasps(JointRole::Initial,
                             {{"arm/gripper", "box/top"}, {"arm/gripper", "box/top_crossed"}});
      },
      [] {
        return setGoalConfiguration({{"arm/no_joint", {0.1}}});
      },
      [] {
        return lockJoint({"arm/wrist_1_joint", {100.0}, {}});
      },  // outside the limits
      [] {
        return lockJoint({"arm/wrist_1_joint", {0.1}, {"no such state"}});
      },
      [] { return unlockJoint("arm/wrist_1_joint"); },  // not locked
      [] {
        return setBalance({"box", "box/base_link", "box/base_link", {}, {true, true, true}});
      },
      [] {
        return setBalance({"arm", "arm/no_joint", "arm/wrist_2_link", {}, {true, true, true}});
      },
      [] {
        return setBalance({"arm", "box/base_link", "arm/wrist_2_link", {}, {true, true, true}});
      },                                    // a foot off the robot
      [] { return removeBalance("arm"); },  // not balanced
      [] { return setProjectionSettings(-1.0, std::nullopt, std::nullopt); },
      [] { return setPairTypeMargin(PairType::RobotRobot, -0.01); },
      [] { return setPairTypeMargin(PairType::RobotRobot, std::nan("")); },
      [] {
        return setMarginOverride({"bx", "", 0.01});
      },  // no such part or link
      [] {
        return setMarginOverride({"arm", "box", -1.0});
      },
      [] { return removeMarginOverride("arm", ""); },  // not stated
      [] {
        return disableCollisionPair({"arm/hand_link", "box/base_lnk"});
      },
      [] {
        return disableCollisionPair({"arm/hand_link", "arm/hand_link"});
      },
      [] {
        return enableCollisionPair({"arm/hand_link", "box/base_link"});
      },  // not disabled
      [] {
        return setPreplacementDistance({"table", "", 0.1});
      },  // not an object
      [] {
        return setPreplacementDistance({"box", "table/top", 0.1});
      },
      [] {
        return setPreplacementDistance({"box", "", -0.1});
      },
      [] { return removePreplacementDistance("box", ""); },  // not stated
      [] {
        return setJointLimits({"arm/elbow_jiont", {-1.0}, {1.0}, {}, {}});
      },  // unknown joint
      [] {
        return setJointLimits({"arm/elbow_joint", {1.0}, {-1.0}, {}, {}});
      },  // lower > upper
      [] {
        return setJointLimits({"arm/elbow_joint", {-3.0}, {1.5}, {}, {}});
      },  // wider than the URDF
      [] {
        return setJointLimits({"arm/elbow_joint", {-0.5}, {0.5}, {}, {}});
      },  // the initial value 1.0 outside
      [] {
        return setJointLimits({"arm/elbow_joint", {}, {}, {std::nan("")}, {}});
      },
      [] {
        return setJointLimits({"arm/elbow_joint", {}, {}, {}, {}});
      },  // sets nothing
      [] {
        return setJointLimits({"box/root_joint", {0.5, -0.5, 0.3}, {0.9, 0.5, 0.8}, {}, {}});
      },                                                   // the box starts at x = 0.45
      [] { return clearJointLimits("arm/elbow_joint"); },  // no override
      [] { return setSpeedScaling(0.0, 1.0); },
      [] { return setSpeedScaling(1.0, 1.5); },
      [] {
        return setStateRules({{{"arm/gripper"}, {"("}, true}});
      },
      [] {
        return setStateRules({{{"arm/gripper"}, {}, true}});
      },
      [] {
        return setStateRules({{{""}, {""}, false}});
      },  // leaves no state
  };
  Project project(pickPlace());
  const ProjectState before = project.state();
  int notified = 0;
  project.subscribe([&](const ChangeSet&) { ++notified; });
  for (std::size_t k = 0; k < refused.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_THROW(project.execute(refused[k]()), std::exception);
    EXPECT_SAME_STATE(project.state(), before);
  }
  EXPECT_EQ(project.revision(), 0u);
  EXPECT_FALSE(project.dirty());
  EXPECT_FALSE(project.canUndo());
  EXPECT_EQ(notified, 0);
}

TEST(EditorCommands, DragsMergeIntoOneUndoStep) {
  Project project(pickPlace());
  const ProjectState before = project.state();
  for (int k = 1; k <= 5; ++k)
    project.execute(setBasePose("table", SE3::translation(Vector3(0.5 + 0.01 * k, 0, 0))));
  ASSERT_EQ(project.commandLog().size(), 2u);  // the base snapshot and one merged set-pose
  EXPECT_EQ(project.cell().parts[1].basePose.t.x(), 0.55);
  EXPECT_EQ(project.revision(), 5u);
  // The merged entry logs the end of the drag.
  const auto logged = nlohmann::json::parse(project.commandLog().back().command);
  EXPECT_EQ(poseFromJson(logged["parameters"]["pose"]).t.x(), 0.55);
  project.undo();
  EXPECT_SAME_STATE(project.state(), before);
  project.redo();
  EXPECT_EQ(project.cell().parts[1].basePose.t.x(), 0.55);

  // Another target, another kind, or a closed drag: separate steps.
  Project other(pickPlace());
  other.execute(setBasePose("table", SE3::translation(Vector3(0.6, 0, 0))));
  other.execute(setBasePose("arm", SE3::translation(Vector3(0.0, 0.1, 0))));
  other.execute(setJointValues(JointRole::Initial, "arm/elbow_joint", {0.9}));
  other.execute(setJointValues(JointRole::Initial, "arm/elbow_joint", {0.8}));
  other.closeMerge();
  other.execute(setJointValues(JointRole::Initial, "arm/elbow_joint", {0.7}));
  EXPECT_EQ(other.commandLog().size(), 5u);  // base, 2 poses, 2 joint steps
  other.undo();
  EXPECT_EQ(other.cell().initialJointValues.at("arm/elbow_joint"), std::vector<double>{0.8});
  other.undo();
  EXPECT_EQ(other.cell().initialJointValues.at("arm/elbow_joint"), std::vector<double>{1.0});
  // Edits of one handle while dragging its frame merge too.
  Project handle(pickPlace());
  for (double z : {0.01, 0.02, 0.03})
    handle.execute(editHandle("box", "top", someHandle("top", z)));
  EXPECT_EQ(handle.commandLog().size(), 2u);
  handle.undo();
  EXPECT_SAME_STATE(handle.state(), pickPlace());
}

TEST(EditorCommands, DirtyFollowsTheSavedHistoryPositionAndUndoTextsDescribeTheEntries) {
  test::TempFolder dir;
  auto db = storage::ProjectDatabase::create(dir / "p.afford");
  Project project(pickPlace());
  EXPECT_FALSE(project.dirty());
  EXPECT_EQ(project.undoDescription(), "");
  project.execute(setBasePose("table", SE3::translation(Vector3(0.6, 0, 0))));
  const std::string moved = project.undoDescription();
  EXPECT_FALSE(moved.empty());
  EXPECT_TRUE(project.dirty());
  project.undo();
  EXPECT_FALSE(project.dirty());  // back where it was constructed
  EXPECT_EQ(project.redoDescription(), moved);
  project.redo();
  project.save(db);
  EXPECT_FALSE(project.dirty());
  // A drag after the save does not merge into the saved entry: undo goes back to the save.
  project.execute(setBasePose("table", SE3::translation(Vector3(0.7, 0, 0))));
  EXPECT_TRUE(project.dirty());
  project.undo();
  EXPECT_FALSE(project.dirty());
  EXPECT_EQ(project.cell().parts[1].basePose.t.x(), 0.6);
  // Undo past the save, then a new edit: the saved position is gone for good.
  project.undo();
  EXPECT_TRUE(project.dirty());
  project.execute(setJointValues(JointRole::Initial, "arm/elbow_joint", {0.5}));
  project.undo();
  EXPECT_TRUE(project.dirty());
  // Loaded from the file, the stored entries describe themselves like live ones.
  Project loaded = Project::load(db);
  EXPECT_FALSE(loaded.dirty());
  EXPECT_EQ(loaded.undoDescription(), moved);
  loaded.undo();
  EXPECT_TRUE(loaded.dirty());
  loaded.redo();
  EXPECT_FALSE(loaded.dirty());
}

TEST(EditorCommands, ViewsAreNotifiedOfWhatChanged) {
  Project project(pickPlace());
  std::vector<ChangeSet> seen;
  const auto id = project.subscribe([&](const ChangeSet& c) { seen.push_back(c); });
  project.execute(setBasePose("table", SE3()));
  project.execute(addHandle("box", someHandle("extra", 0)));
  project.execute(setJointValues(JointRole::Initial, "arm/elbow_joint", {0.5}));
  project.execute(setSolveSettings(SolveSettings()));
  project.undo();
  project.notifyRunStored();
  ASSERT_EQ(seen.size(), 6u);
  EXPECT_EQ(seen[0].changes, (std::vector<Change>{{ChangeKind::Model, "table"}}));
  EXPECT_EQ(seen[1].changes, (std::vector<Change>{{ChangeKind::Annotation, "box"}}));
  EXPECT_TRUE(seen[2].contains(ChangeKind::Task));
  EXPECT_TRUE(seen[3].contains(ChangeKind::Settings));
  EXPECT_TRUE(seen[4].contains(ChangeKind::Settings));  // the undo of it
  EXPECT_TRUE(seen[5].contains(ChangeKind::Run));
  for (std::size_t k = 0; k < seen.size(); ++k) EXPECT_EQ(seen[k].revision, k + 1);
  project.unsubscribe(id);
  project.execute(setCellInfo("x", ""));
  EXPECT_EQ(seen.size(), 6u);
}

TEST(EditorCommands, RenameRewritesTheTaskThatNamedThePart) {
  ProjectState state = pickPlace();
  state.cell.graphRules = {{"arm/gripper", "box/top|box/side_.*", true},
                           {".*", "sandbox/.*", false}};
  Project project(state);
  project.execute(setGraphWeight("arm/gripper > box/top | f #01", 2.0));
  project.execute(setJointLimits({"box/root_joint", {}, {}, {0.5}, {}}));
  project.execute(renamePart("box", "crate"));
  const CellDescription& cell = project.cell();
  EXPECT_EQ(cell.parts[2].prefix, "crate");
  EXPECT_TRUE(cell.initialJointValues.count("crate/root_joint"));
  EXPECT_TRUE(cell.goalJointValues.count("crate/root_joint"));
  EXPECT_EQ(cell.graphRules[0].handles, "crate/top|crate/side_.*");
  EXPECT_EQ(cell.graphRules[1].handles, "sandbox/.*");  // not a name of part 'box'
  EXPECT_TRUE(cell.graphWeights.count("arm/gripper > crate/top | f #01"));
  ASSERT_EQ(cell.task.jointLimits.size(), 1u);
  EXPECT_EQ(cell.task.jointLimits[0].joint, "crate/root_joint");
  EXPECT_NO_THROW(buildProblem(cell, ImportOptions(), [] {
    ProblemOptions o;
    o.computeAcm = false;
    return o;
  }()));
  project.execute(removePart("crate"));
  EXPECT_FALSE(project.cell().initialJointValues.count("crate/root_joint"));
  EXPECT_TRUE(project.cell().graphWeights.empty());
  EXPECT_TRUE(project.cell().task.jointLimits.empty());
}

// The removal commands undo what their setting commands did, and a statement set twice for
// the same bodies (or object and contact) replaces the first.
TEST(EditorCommands, CollisionStatementsAreReplacedAndRemoved) {
  Project project(pickPlace());
  const ProjectState before = project.state();
  project.execute(setMarginOverride({"arm/left_finger_link", "box", 0.01}));
  project.execute(setMarginOverride({"box", "arm/left_finger_link", 0.03}));  // same bodies
  ASSERT_EQ(project.cell().task.marginOverrides.size(), 1u);
  EXPECT_EQ(project.cell().task.marginOverrides[0].margin, 0.03);
  project.execute(removeMarginOverride("box", "arm/left_finger_link"));
  project.execute(disableCollisionPair({"arm/right_finger_link", "box/base_link"}));
  EXPECT_THROW(project.execute(disableCollisionPair({"box/base_link", "arm/right_finger_link"})),
               std::invalid_argument);  // already disabled, either order
  project.execute(enableCollisionPair({"box/base_link", "arm/right_finger_link"}));
  project.execute(setPreplacementDistance({"box", "", 0.1}));
  project.execute(setPreplacementDistance({"box", "", 0.2}));
  ASSERT_EQ(project.cell().task.preplacementDistances.size(), 1u);
  EXPECT_EQ(project.cell().task.preplacementDistances[0].distance, 0.2);
  project.execute(removePreplacementDistance("box", ""));
  EXPECT_SAME_STATE(project.state(), before);
  // Renaming and removing the part carry the statements along.
  project.execute(setMarginOverride({"box", "", 0.01}));
  project.execute(disableCollisionPair({"arm/right_finger_link", "box/base_link"}));
  project.execute(setPreplacementDistance({"box", "box/bottom", 0.02}));
  project.execute(renamePart("box", "crate"));
  const TaskModel& task = project.cell().task;
  EXPECT_EQ(task.marginOverrides, (std::vector<MarginOverride>{{"crate", "", 0.01}}));
  EXPECT_EQ(task.disabledPairs,
            (std::vector<DisabledPair>{{"arm/right_finger_link", "crate/base_link"}}));
  EXPECT_EQ(task.preplacementDistances,
            (std::vector<PreplacementDistance>{{"crate", "crate/bottom", 0.02}}));
  EXPECT_NO_THROW(buildProblem(project.cell(), ImportOptions(), [] {
    ProblemOptions o;
    o.computeAcm = false;
    return o;
  }()));
  project.execute(removePart("crate"));
  EXPECT_TRUE(project.cell().task.marginOverrides.empty());
  EXPECT_TRUE(project.cell().task.disabledPairs.empty());
  EXPECT_TRUE(project.cell().task.preplacementDistances.empty());
}

TEST(EditorCommands, ABareMeshBecomesAFreeFlyingObjectWithItsBytesEmbedded) {
  test::TempFolder dir;
  test::writeBoxStl(dir / "part.stl", Vector3(0.04, 0.06, 0.08));
  Project project(pickPlace());
  project.execute(
      importPart(meshObjectPart("part", dir / "part.stl", Vector3(0, -1, 0), Vector3(1, 1, 1))));
  std::filesystem::remove(dir / "part.stl");  // the project needs the file no more
  const CellPart& part = project.cell().parts.back();
  EXPECT_EQ(part.rootJoint, JointType::Floating);
  ASSERT_EQ(part.source.meshes.count("part.stl"), 1u);
  const Cell cell = buildCell(project.cell(), ImportOptions());
  EXPECT_TRUE(cell.model->findJoint("part/root_joint").has_value());
  EXPECT_TRUE(cell.model->findFrame("part/base_link").has_value());
}

TEST(EditorCommands, ReplayingTheLogRebuildsTheSameProject) {
  // By hand, from an empty project: import the three models, edit, drag, undo, redo.
  const CellDescription example = exampleCell("pick-place");
  Project byHand;
  for (const CellPart& p : example.parts) {
    CellPart bare = p;
    bare.basePose = SE3();
    byHand.execute(importPart(bare));
  }
  for (double x : {0.5, 0.52, 0.55})
    byHand.execute(setBasePose("table", SE3::translation(Vector3(x, 0, 0))));
  for (const auto& [joint, values] : example.initialJointValues)
    if (!joint.starts_with("box/"))
      byHand.execute(setJointValues(JointRole::Initial, joint, values));
  PlaceRequest place;
  place.object = "box";
  place.support = "table/top";
  place.x = 0.45;
  place.y = 0.2;
  byHand.execute(placeObject(place));
  place.x = 0.6;
  place.y = -0.2;
  place.yaw = 1.5707963267948966;
  place.role = JointRole::Goal;
  byHand.execute(placeObject(place));
  byHand.execute(addHandle("box", someHandle("extra", 0.0)));
  byHand.execute(removeHandle("box", "side_x_minus"));
  byHand.undo();
  byHand.undo();
  byHand.redo();
  byHand.execute(setGraphRules({{".*", "box/extra", false}}));

  Project replayed;
  replayed.replay(byHand.doneCommands());
  EXPECT_SAME_STATE(replayed.state(), byHand.state());

  // Through a real project file: saved, loaded, the stored log replayed from an empty project.
  test::TempFolder dir;
  {
    auto db = storage::ProjectDatabase::create(dir / "p.afford");
    byHand.save(db);
    EXPECT_FALSE(byHand.dirty());
  }
  const auto db = storage::ProjectDatabase::open(dir / "p.afford");
  Project loaded = Project::load(db);
  EXPECT_EQ(loaded.commandLog(), byHand.commandLog());
  Project fromLog;
  fromLog.replay(loaded.doneCommands());
  // The stored cell has every part's annotations set (storage keeps them as rows).
  ProjectState stored = loaded.state();
  ProjectState rebuilt = fromLog.state();
  for (CellPart& p : rebuilt.cell.parts) p.annotations = annotationsOf(p);
  EXPECT_SAME_STATE(rebuilt, stored);
  // The undone entry (the redo branch) is stored too and can be redone after loading.
  EXPECT_TRUE(loaded.canRedo() == byHand.canRedo());
}

// A damaged log is bad input: every malformed entry is refused as std::invalid_argument
// naming its index, never a JSON type error (the command-log fuzz target found `[[]]`), and
// the project keeps the commands before it.
TEST(EditorCommands, ReplayRefusesMalformedEntriesNamingThem) {
  Project source(pickPlace());
  source.execute(setGraphRules({{".*", "box/extra", false}}));
  const nlohmann::json good = source.doneCommands()[0];
  for (const char* bad : {R"([[]])", R"([1])", R"(["x"])", R"([{"command": 7}])",
                          R"([{"command": ["set-graph-rules"]}])", R"([{"parameters": {}}])",
                          R"([{"command": "no-such-command"}])"}) {
    SCOPED_TRACE(bad);
    Project project(pickPlace());
    nlohmann::json log = nlohmann::json::array({good});
    for (const auto& e : nlohmann::json::parse(bad)) log.push_back(e);
    try {
      project.replay(log);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("entry 1"), std::string::npos) << e.what();
    }
    EXPECT_EQ(project.doneCommands().size(), 1u);
  }
}

TEST(EditorCommands, UndoOfAStoredLogEntryReplaysTheRestFromTheBase) {
  test::TempFolder dir;
  ProjectState start = pickPlace();
  std::vector<ProjectState> states;
  {
    Project project(start);
    project.execute(setBasePose("table", SE3::translation(Vector3(0.6, 0, 0))));
    project.closeMerge();
    states.push_back(project.state());
    project.execute(renamePart("box", "crate"));
    states.push_back(project.state());
    auto db = storage::ProjectDatabase::create(dir / "p.afford");
    project.save(db);
  }
  auto db = storage::ProjectDatabase::open(dir / "p.afford");
  Project loaded = Project::load(db);
  ASSERT_TRUE(loaded.canUndo());
  loaded.undo();  // not live: rebuilt from the base snapshot and the first entry
  ProjectState expected = states[0];
  for (CellPart& p : expected.cell.parts) p.annotations = annotationsOf(p);
  ProjectState actual = loaded.state();
  for (CellPart& p : actual.cell.parts) p.annotations = annotationsOf(p);
  EXPECT_SAME_STATE(actual, expected);
  loaded.undo();  // now a live command
  actual = loaded.state();
  for (CellPart& p : actual.cell.parts) p.annotations = annotationsOf(p);
  ProjectState base = start;
  for (CellPart& p : base.cell.parts) p.annotations = annotationsOf(p);
  EXPECT_SAME_STATE(actual, base);
  EXPECT_FALSE(loaded.canUndo());
  loaded.redo();
  loaded.redo();
  EXPECT_EQ(loaded.cell().parts[2].prefix, "crate");
  loaded.save(db);
  EXPECT_EQ(storage::ProjectDatabase::open(dir / "p.afford").loadCommandLog().size(), 3u);
}

TEST(EditorSerialization, Base64AndPartsRoundTripExactly) {
  for (const std::string& bytes : {std::string(""), std::string("a"), std::string("ab"),
                                   std::string("abc"), std::string("\0\xff\x10 xyz", 7)})
    EXPECT_EQ(base64Decode(base64Encode(bytes)), bytes);
  EXPECT_EQ(base64Encode("Man"), "TWFu");
  EXPECT_THROW(base64Decode("a*b"), std::invalid_argument);
  const ProjectState state = pickPlace();
  EXPECT_SAME_STATE(stateFromJson(nlohmann::json::parse(toJson(state).dump())), state);
  // A task stating limits, speed scaling, margins, disabled pairs and preplacement distances
  // survives the snapshot too (an undo of a stored entry rebuilds from it).
  ProjectState stated = pickPlace();
  TaskModel& task = stated.cell.task;
  task.jointLimits = {{"arm/elbow_joint", {-1.5}, {1.5}, {1.0}, {4.0}}};
  task.velocityScaling = 0.5;
  task.accelerationScaling = 0.25;
  task.pairTypeMargins.robotEnvironment = 0.02;
  task.marginOverrides = {{"arm", "", 0.01}, {"arm/left_finger_link", "box", 0.0}};
  task.disabledPairs = {{"arm/right_finger_link", "box/base_link"}};
  task.preplacementDistances = {{"box", "", 0.1}, {"box", "box/bottom", 0.03}};
  EXPECT_SAME_STATE(stateFromJson(nlohmann::json::parse(toJson(stated).dump())), stated);
  EXPECT_THROW(commandFromJson({{"command", "teleport"}}), std::invalid_argument);
  EXPECT_THROW(commandFromJson({{"command", "remove"}, {"parameters", nlohmann::json::object()}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace afford::editor
