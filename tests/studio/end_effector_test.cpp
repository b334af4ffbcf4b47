// The end-effector helper in the inspector (a gripper added on a chosen link takes the finger
// joints of the part's SRDF; the approach axis and the open/closed values are edited, each an
// undoable command) and the Task panel's named configurations (SRDF group_states applied as
// initial, goal or home values).
#include "studio_fixture.hpp"

namespace {

const afford::GripperAnnotation* gripperNamed(const afford::CellDescription& cell,
                                              const std::string& prefix, const std::string& name,
                                              afford::PartAnnotations& keep) {
  for (const afford::CellPart& p : cell.parts)
    if (p.prefix == prefix) {
      keep = afford::annotationsOf(p);
      for (const afford::GripperAnnotation& g : keep.grippers)
        if (g.name == name) return &g;
    }
  return nullptr;
}

TEST_F(StudioTest, TheEndEffectorHelperAddsAGripperWithTheSrdfFingersAndEditsThem) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(select(w, kLink, "arm", "arm/hand_link"));
  field<QPushButton>(w, "addGripperButton")->click();
  settle();
  afford::PartAnnotations keep;
  const afford::GripperAnnotation* g =
      gripperNamed(w.document()->cell(), "arm", "hand_link_gripper", keep);
  ASSERT_NE(g, nullptr);
  // arm.srdf: end_effector "hand", group_states "open" (0.04) and "closed" (0.025).
  EXPECT_EQ(g->fingers, (std::vector<afford::FingerJoint>{{"left_finger_joint", 0.04, 0.025}}));
  // The new gripper is selected: its approach along the link's +z, its closed value 0.02.
  auto* approach = field<QComboBox>(w, "gripper.approach");
  ASSERT_NE(approach, nullptr);
  approach->setCurrentIndex(4);  // link +z
  settle();
  g = gripperNamed(w.document()->cell(), "arm", "hand_link_gripper", keep);
  EXPECT_TRUE(g->position.R.col(0).isApprox(afford::Vector3::UnitZ(), 1e-12));
  auto* closed = field<QDoubleSpinBox>(w, "gripper.finger.left_finger_joint.closed");
  ASSERT_NE(closed, nullptr);
  EXPECT_DOUBLE_EQ(closed->value(), 0.025);
  EXPECT_DOUBLE_EQ(closed->maximum(), 0.05);  // the joint's limits bound the field
  closed->setValue(0.02);
  settle();
  g = gripperNamed(w.document()->cell(), "arm", "hand_link_gripper", keep);
  EXPECT_DOUBLE_EQ(g->fingers.at(0).closed, 0.02);
  keepScreenshot(w.grab().toImage(), "end-effector-helper.png");
  // No fingers, then the SRDF's again.
  field<QPushButton>(w, "clearFingersButton")->click();
  settle();
  EXPECT_TRUE(
      gripperNamed(w.document()->cell(), "arm", "hand_link_gripper", keep)->fingers.empty());
  settle();  // the rows are rebuilt after the click
  EXPECT_EQ(field<QDoubleSpinBox>(w, "gripper.finger.left_finger_joint.closed"), nullptr);
  field<QPushButton>(w, "fingersFromSrdfButton")->click();
  settle();
  EXPECT_EQ(gripperNamed(w.document()->cell(), "arm", "hand_link_gripper", keep)->fingers,
            (std::vector<afford::FingerJoint>{{"left_finger_joint", 0.04, 0.025}}));
  // Every step was one command: undone, the project is as opened.
  for (int k = 0; k < 5; ++k) w.document()->undo();
  EXPECT_EQ(gripperNamed(w.document()->cell(), "arm", "hand_link_gripper", keep), nullptr);
  EXPECT_FALSE(w.document()->isModified());
}

TEST_F(StudioTest, TheTaskPanelAppliesANamedConfigurationAsGoalOrHome) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(w.raisePanel("task"));
  settle();
  auto* choice = field<QComboBox>(w, "namedStateChoice");
  auto* role = field<QComboBox>(w, "namedStateRole");
  ASSERT_NE(choice, nullptr);
  ASSERT_NE(role, nullptr);
  QStringList names;
  for (int k = 0; k < choice->count(); ++k) names << choice->itemText(k);
  EXPECT_EQ(names, (QStringList{"arm/home", "arm/open", "arm/closed"}));
  choice->setCurrentText("arm/home");
  role->setCurrentIndex(1);  // goal
  field<QPushButton>(w, "namedStateButton")->click();
  settle();
  const afford::CellDescription& cell = w.document()->cell();
  ASSERT_TRUE(cell.goalJointValues.count("arm/wrist_2_joint"));
  EXPECT_EQ(cell.goalJointValues.at("arm/wrist_2_joint"), std::vector<double>{2.14});
  EXPECT_FALSE(cell.goalJointValues.count("arm/left_finger_joint"));  // not in "home"
  // The task list shows it as a goal value.
  auto* list = field<QTreeWidget>(w, "taskList");
  bool shown = false;
  for (int r = 0; r < list->topLevelItemCount(); ++r)
    shown = shown || (list->topLevelItem(r)->text(0) == "arm/wrist_2_joint" &&
                      list->topLevelItem(r)->text(2) == "2.14");
  EXPECT_TRUE(shown);
  choice->setCurrentText("arm/closed");
  role->setCurrentIndex(2);  // home: initial and goal
  field<QPushButton>(w, "namedStateButton")->click();
  settle();
  EXPECT_EQ(cell.initialJointValues.at("arm/left_finger_joint"), std::vector<double>{0.025});
  EXPECT_EQ(cell.goalJointValues.at("arm/left_finger_joint"), std::vector<double>{0.025});
  w.document()->undo();
  w.document()->undo();
  EXPECT_FALSE(w.document()->isModified());
}

// The Task panel's speed scaling and joint limits are the task's (one undoable command each),
// and its joint list shows a free root's bounds and the task's limit overrides.
TEST_F(StudioTest, TheTaskPanelSetsTheSpeedScalingAndJointLimitsAndShowsThem) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(w.raisePanel("task"));
  settle();
  auto* velocity = field<QDoubleSpinBox>(w, "velocityScaling");
  auto* acceleration = field<QDoubleSpinBox>(w, "accelerationScaling");
  ASSERT_NE(velocity, nullptr);
  ASSERT_NE(acceleration, nullptr);
  EXPECT_DOUBLE_EQ(velocity->value(), 1.0);
  velocity->setValue(0.5);
  acceleration->setValue(0.25);
  field<QPushButton>(w, "speedScalingButton")->click();
  settle();
  EXPECT_EQ(w.document()->cell().task.velocityScaling, 0.5);
  EXPECT_EQ(w.document()->cell().task.accelerationScaling, 0.25);
  // The elbow's limits through the panel's fields (one set-joint-limits).
  auto* joint = field<QComboBox>(w, "limitJoint");
  ASSERT_NE(joint, nullptr);
  joint->setCurrentText("arm/elbow_joint");
  field<QLineEdit>(w, "limitLower")->setText("-1.5");
  field<QLineEdit>(w, "limitUpper")->setText("1.5");
  field<QLineEdit>(w, "limitVelocity")->setText("1");
  field<QPushButton>(w, "setLimitsButton")->click();
  settle();
  ASSERT_EQ(w.document()->cell().task.jointLimits.size(), 1u);
  EXPECT_EQ(w.document()->cell().task.jointLimits[0],
            (afford::JointLimitOverride{"arm/elbow_joint", {-1.5}, {1.5}, {1.0}, {}}));
  // A free root shows its part's bounds.
  joint->setCurrentText("box/root_joint");
  EXPECT_EQ(field<QLineEdit>(w, "limitUpper")->text(), "1 0.6 1.2");
  auto* list = field<QTreeWidget>(w, "taskList");
  QString elbow, box;
  for (int r = 0; r < list->topLevelItemCount(); ++r) {
    if (list->topLevelItem(r)->text(0) == "arm/elbow_joint") elbow = list->topLevelItem(r)->text(3);
    if (list->topLevelItem(r)->text(0) == "box/root_joint") box = list->topLevelItem(r)->text(3);
  }
  EXPECT_EQ(elbow, "bounds [-1.5] to [1.5], velocity 1");
  EXPECT_EQ(box, "bounds [0 -0.6 0] to [1 0.6 1.2]");
  w.document()->undo();
  w.document()->undo();
  settle();
  EXPECT_DOUBLE_EQ(velocity->value(), 1.0) << "the field follows the undone task";
  EXPECT_FALSE(w.document()->isModified());
}

// The Task panel's collision section: each Set or Remove is one command, the list shows what
// the task states, and a typo is refused with the closest name while nothing changes.
TEST_F(StudioTest, TheTaskPanelSetsMarginsDisabledPairsAndPreplacementDistances) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(w.raisePanel("task"));
  settle();
  auto* kind = field<QComboBox>(w, "collisionKind");
  auto* names = field<QLineEdit>(w, "collisionNames");
  auto* value = field<QDoubleSpinBox>(w, "collisionValue");
  auto* set = field<QPushButton>(w, "collisionSetButton");
  auto* remove = field<QPushButton>(w, "collisionRemoveButton");
  auto* list = field<QTreeWidget>(w, "collisionList");
  ASSERT_TRUE(kind && names && value && set && remove && list);
  EXPECT_EQ(list->topLevelItemCount(), 5);  // the five pair types
  const auto apply = [&](const QString& k, const QString& n, double v) {
    kind->setCurrentIndex(kind->findData(k));
    names->setText(n);
    value->setValue(v);
    set->click();
    settle();
  };
  apply("type:robot-environment", "", 0.02);
  apply("margin", "arm/left_finger_link box", 0.01);
  apply("disable", "arm/right_finger_link box/base_link", 0);
  apply("preplacement", "box box/bottom", 0.03);
  const afford::TaskModel& task = w.document()->cell().task;
  EXPECT_EQ(task.pairTypeMargins.robotEnvironment, 0.02);
  EXPECT_EQ(task.marginOverrides,
            (std::vector<afford::MarginOverride>{{"arm/left_finger_link", "box", 0.01}}));
  EXPECT_EQ(task.disabledPairs,
            (std::vector<afford::DisabledPair>{{"arm/right_finger_link", "box/base_link"}}));
  EXPECT_EQ(task.preplacementDistances,
            (std::vector<afford::PreplacementDistance>{{"box", "box/bottom", 0.03}}));
  ASSERT_EQ(list->topLevelItemCount(), 8);
  EXPECT_EQ(list->topLevelItem(6)->text(0), "arm/right_finger_link / box/base_link");
  // A typo: refused, reported with the closest name, nothing changed.
  w.setInteractive(false);  // the error goes to lastError(), not to a message box
  apply("disable", "arm/hand_link box/base_lnk", 0);
  EXPECT_TRUE(w.lastError().contains("did you mean 'box/base_link'?"))
      << w.lastError().toStdString();
  EXPECT_EQ(task.disabledPairs.size(), 1u);
  // Remove selected: the disabled pair is checked again.
  list->setCurrentItem(list->topLevelItem(6));
  remove->click();
  settle();
  EXPECT_TRUE(w.document()->cell().task.disabledPairs.empty());
  for (int k = 0; k < 5; ++k) w.document()->undo();
  EXPECT_FALSE(w.document()->isModified());
}

}  // namespace
