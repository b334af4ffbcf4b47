// The Solve panel's order (planner, time limit, seed, threads; the planner's parameters under
// Advanced with their help), poses in metres and degrees, and panels raised by name.
#include "panels.hpp"
#include "studio_fixture.hpp"

#include <QFormLayout>
#include <QToolButton>

namespace {

TEST_F(StudioTest, TheSolvePanelShowsPlannerTimeSeedAndThreadsFirstAndParametersUnderAdvanced) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(w.raisePanel("solve"));
  settle();
  auto* panel = w.findChild<QWidget*>("solvePanel");
  auto* form = panel->findChild<QFormLayout*>();
  ASSERT_NE(form, nullptr);
  // The first form: the four settings every solve sets, in that order.
  const char* first[] = {"plannerChoice", "timeLimit", "seed", "threads"};
  ASSERT_GE(form->rowCount(), 4);
  for (int r = 0; r < 4; ++r)
    EXPECT_EQ(form->itemAt(r, QFormLayout::FieldRole)->widget()->objectName(), first[r]) << r;

  auto* advanced = panel->findChild<QToolButton*>("advancedToggle");
  auto* parameters = panel->findChild<QWidget*>("advancedParameters");
  ASSERT_NE(advanced, nullptr);
  ASSERT_NE(parameters, nullptr);
  EXPECT_FALSE(parameters->isVisible());
  EXPECT_TRUE(advanced->text().startsWith("Advanced")) << advanced->text().toStdString();
  advanced->click();
  settle();
  EXPECT_TRUE(parameters->isVisible());
  int declared = 0;
  for (QWidget* editor : parameters->findChildren<QWidget*>())
    if (editor->objectName().startsWith("param:")) {
      ++declared;
      EXPECT_FALSE(editor->toolTip().isEmpty()) << editor->objectName().toStdString();
    }
  EXPECT_GT(declared, 3);

  // Threads is a solve setting like the others: an undoable edit.
  auto* threads = panel->findChild<QSpinBox*>("threads");
  threads->setValue(3);
  emit threads->editingFinished();
  settle();
  EXPECT_EQ(w.document()->settings().threads, 3);
  w.document()->undo();
  EXPECT_EQ(w.document()->settings().threads, 1);
}

TEST_F(StudioTest, PosesAreInMetresAndDegrees) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(select(w, kPart, "box", "box"));
  // The pick-place goal turns the box a quarter turn about the vertical.
  auto* yaw = field<QDoubleSpinBox>(w, "box/root_joint.goal.yaw");
  ASSERT_NE(yaw, nullptr);
  EXPECT_NEAR(yaw->value(), 90.0, 1e-6);
  EXPECT_EQ(yaw->suffix(), " °");
  EXPECT_EQ(field<QDoubleSpinBox>(w, "box/root_joint.goal.x")->suffix(), " m");
  // 45 degrees entered: the goal's quaternion is a 45-degree turn.
  yaw->setValue(45.0);
  settle();
  const std::vector<double>& goal = w.document()->cell().goalJointValues.at("box/root_joint");
  EXPECT_NEAR(2.0 * std::atan2(goal[5], goal[6]), M_PI / 4.0, 1e-9);
}

TEST_F(StudioTest, PanelsAreRaisedByName) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  for (const char* name : {"graph", "task", "solve", "runs"}) {
    ASSERT_TRUE(w.raisePanel(name)) << name;
    settle();
    const QString object = QString(name) + "Panel";
    EXPECT_TRUE(w.findChild<QWidget*>(object)->isVisible()) << name;
  }
  EXPECT_FALSE(w.raisePanel("timeline-of-nothing"));
}

}  // namespace
