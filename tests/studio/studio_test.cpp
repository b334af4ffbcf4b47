// Offscreen smoke tests of afford-studio: the real main window on Qt's offscreen platform with
// the software (OSMesa) viewport, on real project files, with the real planner plugins.
#include "studio_fixture.hpp"

namespace {

TEST_F(StudioTest, OpensPickPlaceAndDrawsTheCell) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  settle();
  EXPECT_EQ(w.viewport()->backend(), afford::gui::ViewportBackend::Software);
  const QImage view = w.viewport()->grabFrame();
  ASSERT_FALSE(view.isNull());
  // The arm, the table and the box fill much of the middle of the picture.
  EXPECT_GT(centralCoverage(view), 0.2);
  const QString png = QString::fromStdString((dir_ / "view.png").string());
  ASSERT_TRUE(w.saveViewportImage(png));
  EXPECT_GT(centralCoverage(QImage(png)), 0.2);
  keepScreenshot(w.grab().toImage(), "01-opened.png");
}

TEST_F(StudioTest, SelectingAHandleShowsItsValuesInTheInspector) {
  const auto window = openWindow({}, QSize(1280, 800));
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  QTreeWidgetItem* item = treeItem(w, "top", "Handles");
  ASSERT_NE(item, nullptr);
  w.findChild<QTreeWidget*>("sceneTree")->setCurrentItem(item);
  settle();
  afford::HandleAnnotation top;
  for (const auto& part : w.document()->cell().parts)
    for (const auto& h : afford::annotationsOf(part).handles)
      if (part.prefix == "box" && h.name == "top") top = h;
  auto* clearance = w.findChild<QDoubleSpinBox*>("handle.clearance");
  ASSERT_NE(clearance, nullptr);
  EXPECT_NEAR(clearance->value(), top.clearance, 1e-4);
  auto* z = w.findChild<QDoubleSpinBox*>("handle.z");
  ASSERT_NE(z, nullptr);
  EXPECT_NEAR(z->value(), top.position.t.z(), 1e-4);
  keepScreenshot(w.grab().toImage(), "02-handle-selected.png");
}

TEST_F(StudioTest, SolveStoresARunAndEnablesTheTimelineThenScrubbingMovesTheArm) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  auto* solve = w.findChild<QPushButton*>("solveButton");
  auto* timeline = w.findChild<QWidget*>("timelinePanel");
  ASSERT_NE(solve, nullptr);
  ASSERT_FALSE(timeline->isEnabled());
  solve->click();
  EXPECT_FALSE(solve->isEnabled());  // while the worker runs
  ASSERT_TRUE(waitFor([&] { return solve->isEnabled(); }, 300)) << "the solve did not end";
  settle();

  afford::storage::OpenOptions ro;
  ro.readOnly = true;
  const auto db = afford::storage::ProjectDatabase::open(project_, ro);
  const auto runs = db.listRuns();
  ASSERT_EQ(runs.size(), 1u);
  ASSERT_EQ(runs.front().status, afford::storage::RunStatus::Solved);
  EXPECT_TRUE(timeline->isEnabled());
  keepScreenshot(w.grab().toImage(), "03-solved.png");

  auto* slider = w.findChild<QSlider*>("timelineSlider");
  slider->setValue(slider->minimum());
  settle();
  const QImage start = w.viewport()->grabFrame();
  slider->setValue((slider->minimum() + slider->maximum()) / 2);
  settle();
  const QImage middle = w.viewport()->grabFrame();
  EXPECT_NE(start, middle);
  keepScreenshot(w.grab().toImage(), "04-replay-middle.png");
  // The graph with the run's states highlighted and its per-transition statistics.
  auto* graphDock = w.findChild<QDockWidget*>("GraphDock");
  ASSERT_NE(graphDock, nullptr);
  graphDock->raise();
  settle();
  keepScreenshot(w.grab().toImage(), "05-graph.png");
  // While the timeline shows the run, a drag would not edit what is shown: no gizmo; back at
  // the initial configuration, the gizmo is there.
  ASSERT_TRUE(select(w, kPart, "box", "box"));
  EXPECT_EQ(w.viewport()->gizmo(), nullptr);
  QAction* initial = nullptr;
  for (QAction* a : w.findChildren<QAction*>())
    if (a->text() == "Show the &initial configuration") initial = a;
  ASSERT_NE(initial, nullptr);
  initial->trigger();
  settle();
  EXPECT_NE(w.viewport()->gizmo(), nullptr);
}

TEST_F(StudioTest, ADamagedFileShowsAnErrorDialogAndKeepsTheWindow) {
  const std::string damaged = (dir_ / "damaged.afford").string();
  {
    std::ofstream out(damaged, std::ios::binary);
    out << "SQLite format 3" << std::string(4000, '\x7f');
  }
  MainWindow w;
  w.show();
  QString shown;
  // The dialog is modal: read and close it from the event loop it runs.
  QTimer::singleShot(0, [&] {
    waitFor([] { return qobject_cast<QMessageBox*>(QApplication::activeModalWidget()); }, 30);
    if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
      shown = box->text();
      box->accept();
    }
  });
  EXPECT_FALSE(w.openFile(QString::fromStdString(damaged)));
  EXPECT_TRUE(shown.contains("damaged.afford")) << shown.toStdString();
  EXPECT_EQ(w.document(), nullptr);
  // The window still works: a good file opens afterwards.
  EXPECT_TRUE(w.openFile(QString::fromStdString(project_)));
}

TEST_F(StudioTest, UndoAndRedoAJointSliderThroughTheEditMenu) {
  const auto window = openWindow({}, QSize(1280, 800));
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  w.findChild<QTreeWidget*>("sceneTree")->setCurrentItem(treeItem(w, "arm", "Robots"));
  settle();
  const std::string joint = "arm/shoulder_pan_joint";
  auto* slider = w.findChild<QSlider*>(QString::fromStdString("joint:" + joint));
  ASSERT_NE(slider, nullptr);
  auto value = [&] {
    const auto& v = w.document()->cell().initialJointValues;
    return v.count(joint) ? v.at(joint).front() : 0.0;
  };
  const double before = value();
  const QImage viewBefore = w.viewport()->grabFrame();
  slider->setValue(slider->value() + 200);
  settle();
  const double after = value();
  EXPECT_NE(after, before);
  EXPECT_TRUE(w.document()->isModified());
  EXPECT_NE(w.viewport()->grabFrame(), viewBefore);  // the arm turned in the view

  auto* undo = w.findChild<QAction*>("actionUndo");
  auto* redo = w.findChild<QAction*>("actionRedo");
  ASSERT_TRUE(undo->isEnabled());
  undo->trigger();
  EXPECT_DOUBLE_EQ(value(), before);
  EXPECT_FALSE(w.document()->isModified());
  ASSERT_TRUE(redo->isEnabled());
  redo->trigger();
  EXPECT_DOUBLE_EQ(value(), after);
  EXPECT_TRUE(undo->text().contains("elbow") || undo->text().contains("shoulder_pan"))
      << undo->text().toStdString();
  // Saved, the edit is in the file, and so is the command log that made it: the base
  // snapshot of the example, then the one set-joint of the drag, not undone.
  ASSERT_TRUE(w.save());
  EXPECT_FALSE(w.document()->isModified());
  afford::storage::OpenOptions ro;
  ro.readOnly = true;
  const auto db = afford::storage::ProjectDatabase::open(project_, ro);
  EXPECT_DOUBLE_EQ(db.loadCell().initialJointValues.at(joint).front(), after);
  const auto log = db.loadCommandLog();
  ASSERT_EQ(log.size(), 2u);
  const auto entry = nlohmann::json::parse(log.back().command);
  EXPECT_EQ(entry.at("command"), "set-joint");
  EXPECT_EQ(entry.at("parameters").at("joint"), joint);
  EXPECT_FALSE(log.back().undone);
}

TEST_F(StudioTest, EditingAHandleInTheInspectorIsAnUndoableEditorCommand) {
  const auto window = openWindow({}, QSize(1280, 800));
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(select(w, kHandle, "box", "top"));
  afford::PartAnnotations a;
  const double clearance = handleNamed(w.document()->cell(), "box", "top", a)->clearance;
  field<QDoubleSpinBox>(w, "handle.clearance")->setValue(0.05);
  EXPECT_DOUBLE_EQ(handleNamed(w.document()->cell(), "box", "top", a)->clearance, 0.05);
  field<QDoubleSpinBox>(w, "handle.z")->setValue(0.07);
  EXPECT_NEAR(handleNamed(w.document()->cell(), "box", "top", a)->position.t.z(), 0.07, 1e-12);
  auto* rz = field<QCheckBox>(w, "handle.mask.rz");
  const bool rzBefore = rz->isChecked();
  rz->setChecked(!rzBefore);
  EXPECT_EQ(handleNamed(w.document()->cell(), "box", "top", a)->mask[5], !rzBefore);
  // Renamed: the tree and the inspector follow the new name.
  auto* name = field<QLineEdit>(w, "handle.name");
  name->setText("lid");
  emit name->editingFinished();
  settle();
  EXPECT_EQ(handleNamed(w.document()->cell(), "box", "top", a), nullptr);
  ASSERT_NE(handleNamed(w.document()->cell(), "box", "lid", a), nullptr);
  EXPECT_NE(itemFor(w, kHandle, "box", "lid"), nullptr);
  EXPECT_TRUE(field<QLabel>(w, "inspectorTitle")->text().contains("box/lid"));
  // Four undo steps (clearance, z, mask, rename) give back the original handle.
  auto* undo = field<QAction>(w, "actionUndo");
  EXPECT_TRUE(undo->text().contains("lid") || undo->text().contains("top"))
      << undo->text().toStdString();
  for (int k = 0; k < 4; ++k) undo->trigger();
  settle();
  const auto* top = handleNamed(w.document()->cell(), "box", "top", a);
  ASSERT_NE(top, nullptr);
  EXPECT_DOUBLE_EQ(top->clearance, clearance);
  EXPECT_EQ(top->mask[5], rzBefore);
  EXPECT_FALSE(w.document()->isModified());
  // Removed with the inspector's button; undo brings it back.
  ASSERT_TRUE(select(w, kHandle, "box", "top"));
  field<QPushButton>(w, "removeAnnotationButton")->click();
  settle();
  EXPECT_EQ(handleNamed(w.document()->cell(), "box", "top", a), nullptr);
  EXPECT_EQ(itemFor(w, kHandle, "box", "top"), nullptr);
  undo->trigger();
  settle();
  EXPECT_NE(handleNamed(w.document()->cell(), "box", "top", a), nullptr);
  EXPECT_NE(itemFor(w, kHandle, "box", "top"), nullptr);
}

TEST_F(StudioTest, ARefusedEditShowsTheErrorAndChangesNothing) {
  const auto window = openWindow({}, QSize(1280, 800));
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(select(w, kHandle, "box", "top"));
  const std::uint64_t revision = w.document()->project().revision();
  auto* name = field<QLineEdit>(w, "handle.name");
  name->setText("top_crossed");  // taken by another handle of the box
  const QString shown = messageBoxTextOf([&] { emit name->editingFinished(); });
  EXPECT_TRUE(shown.contains("top_crossed")) << shown.toStdString();
  EXPECT_EQ(w.document()->project().revision(), revision);
  EXPECT_FALSE(w.document()->isModified());
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("top_crossed"));
}

TEST_F(StudioTest, AddingGrippersAndHandlesAndAcceptingASuggestion) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(select(w, kLink, "box", "box/base_link"));
  field<QPushButton>(w, "suggestHandlesButton")->click();
  auto* list = field<QListWidget>(w, "handleSuggestions");
  ASSERT_NE(list, nullptr);
  // The 10 cm box: from each face, across each other axis (every width fits the gripper).
  ASSERT_GE(list->count(), 6);
  keepScreenshot(w.grab().toImage(), "handle-suggestions.png");
  list->setCurrentRow(1);
  const std::string proposed = list->item(1)->text().section(':', 0, 0).toStdString();
  field<QPushButton>(w, "acceptSuggestionButton")->click();
  settle();
  afford::PartAnnotations a;
  EXPECT_NE(handleNamed(w.document()->cell(), "box", proposed, a), nullptr) << proposed;
  // The new handle is selected.
  EXPECT_TRUE(
      field<QLabel>(w, "inspectorTitle")->text().contains(QString::fromStdString(proposed)));
  // A gripper on the table's link, a bare handle on the box.
  ASSERT_TRUE(select(w, kLink, "table", "table/table_link"));
  field<QPushButton>(w, "addGripperButton")->click();
  settle();
  EXPECT_NE(itemFor(w, kGripper, "table", "table_link_gripper"), nullptr);
  ASSERT_TRUE(select(w, kLink, "box", "box/base_link"));
  field<QPushButton>(w, "addHandleButton")->click();
  settle();
  EXPECT_NE(handleNamed(w.document()->cell(), "box", "base_link_handle", a), nullptr);
  // Three edits, three undo steps.
  for (int k = 0; k < 3; ++k) w.document()->undo();
  EXPECT_FALSE(w.document()->isModified());
}

TEST_F(StudioTest, PosesPlaceAndGraspFromTheInspector) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  // The table's base pose.
  ASSERT_TRUE(select(w, kPart, "table", "table"));
  field<QDoubleSpinBox>(w, "base.x")->setValue(0.6);
  EXPECT_DOUBLE_EQ(w.document()->cell().parts[1].basePose.t.x(), 0.6);
  w.document()->undo();
  EXPECT_DOUBLE_EQ(w.document()->cell().parts[1].basePose.t.x(), 0.55);
  // The box's initial pose field, then "Place on" the table top at (0.5, -0.15).
  ASSERT_TRUE(select(w, kPart, "box", "box"));
  const auto& values = w.document()->cell().initialJointValues;
  field<QDoubleSpinBox>(w, "box/root_joint.initial.x")->setValue(0.4);
  EXPECT_NEAR(values.at("box/root_joint")[0], 0.4, 1e-12);
  auto* support = field<QComboBox>(w, "placeSupport");
  ASSERT_NE(support, nullptr);
  support->setCurrentText("table/top");
  field<QDoubleSpinBox>(w, "placeX")->setValue(0.5);
  field<QDoubleSpinBox>(w, "placeY")->setValue(-0.15);
  field<QPushButton>(w, "placeButton")->click();
  settle();
  const std::vector<double> placed = values.at("box/root_joint");
  // The 10 cm box stands on the table top (z 0.4): its centre 5 cm above, at (x, y).
  EXPECT_NEAR(placed[0], 0.5, 1e-6);
  EXPECT_NEAR(placed[1], -0.15, 1e-6);
  EXPECT_NEAR(placed[2], 0.45, 1e-6);
  // Grasp the top handle with the arm's gripper: the arm's initial values change, the box
  // stays.
  ASSERT_TRUE(select(w, kHandle, "box", "top"));
  auto* gripper = field<QComboBox>(w, "graspGripper");
  ASSERT_NE(gripper, nullptr);
  EXPECT_EQ(gripper->currentText(), "arm/gripper");
  const auto armBefore =
      values.count("arm/elbow_joint") ? values.at("arm/elbow_joint") : std::vector<double>{};
  field<QPushButton>(w, "graspButton")->click();
  settle();
  ASSERT_TRUE(values.count("arm/elbow_joint"));
  EXPECT_NE(values.at("arm/elbow_joint"), armBefore);
  EXPECT_EQ(values.at("box/root_joint"), placed);
  settle();
  keepScreenshot(w.grab().toImage(), "place-and-grasp.png");
  EXPECT_TRUE(w.findChild<QAction*>("actionUndo")->text().contains("grasp"))
      << w.findChild<QAction*>("actionUndo")->text().toStdString();
}

// A left click (press and release without a move) at widget pixel `at`.
void click(QWidget* widget, QPointF at) {
  QMouseEvent press(QEvent::MouseButtonPress, at, widget->mapToGlobal(at), Qt::LeftButton,
                    Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(widget, &press);
  QMouseEvent release(QEvent::MouseButtonRelease, at, widget->mapToGlobal(at), Qt::LeftButton,
                      Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(widget, &release);
  settle();
}

TEST_F(StudioTest, AContactSurfaceFromAFacePickOnTheTableTop) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  settle();
  afford::gui::Viewport* view = w.viewport();
  view->fit(afford::render::View::Top);
  // The centre of the table top: the table stands at x 0.55, its top 0.4 m high.
  const auto pixel = view->pixelOf(afford::Vector3(0.55, 0.0, 0.4));
  ASSERT_TRUE(pixel);
  ASSERT_TRUE(view->rect().contains(pixel->toPoint()));
  const auto pick = view->facePickAt(pixel->toPoint());
  ASSERT_TRUE(pick);
  EXPECT_EQ(pick->part, "table");
  EXPECT_EQ(pick->geometry, 0);  // the top board, the first collision box
  EXPECT_EQ(pick->face, 4);      // its +z face
  EXPECT_NEAR(pick->point.z(), 0.4, 1e-6);
  EXPECT_NEAR(pick->point.x(), 0.55, 2e-3);

  auto* tool = w.findChild<QAction*>("actionContactFromFace");
  ASSERT_NE(tool, nullptr);
  tool->setChecked(true);
  const std::size_t before = afford::annotationsOf(w.document()->cell().parts[1]).contacts.size();
  click(view, *pixel);
  const auto contacts = afford::annotationsOf(w.document()->cell().parts[1]).contacts;
  ASSERT_EQ(contacts.size(), before + 1);
  const afford::ContactAnnotation& made = contacts.back();
  EXPECT_EQ(made.link, "table_link");
  afford::Vector3 normal;
  EXPECT_NEAR(afford::editor::polygonArea(made, &normal), 0.6 * 0.8, 1e-9);
  EXPECT_NEAR(normal.z(), 1.0, 1e-12);  // the table link is not turned: +z in the world
  // The new contact is selected, with its normal in the inspector.
  EXPECT_TRUE(
      field<QLabel>(w, "inspectorTitle")->text().contains(QString::fromStdString(made.name)));
  keepScreenshot(w.grab().toImage(), "contact-from-face.png");

  // Undone, it is gone; redone and saved, it is in the file.
  w.findChild<QAction*>("actionUndo")->trigger();
  EXPECT_EQ(afford::annotationsOf(w.document()->cell().parts[1]).contacts.size(), before);
  w.findChild<QAction*>("actionRedo")->trigger();
  ASSERT_TRUE(w.save());
  afford::storage::OpenOptions ro;
  ro.readOnly = true;
  const auto stored = afford::annotationsOf(
      afford::storage::ProjectDatabase::open(project_, ro).loadCell().parts[1]);
  ASSERT_EQ(stored.contacts.size(), before + 1);
  EXPECT_EQ(stored.contacts.back().name, made.name);
  EXPECT_EQ(stored.contacts.back().points.size(), made.points.size());
  // Out of the tool, a click selects the body again.
  tool->setChecked(false);
  click(view, *pixel);
  EXPECT_TRUE(w.statusBar()->currentMessage().contains("table/table_link"))
      << w.statusBar()->currentMessage().toStdString();
}

// Waits until the Task panel's diagnostics describe the document's current revision.
bool diagnosticsCurrent(MainWindow& w) {
  auto* list = w.findChild<QTreeWidget*>("diagnosticsList");
  return waitFor(
      [&] {
        const QVariant shown = list->property("diagnosedRevision");
        return shown.isValid() && shown.toULongLong() == w.document()->project().revision();
      },
      120);
}

QTreeWidgetItem* diagnosticItem(MainWindow& w, const QString& code) {
  auto* list = w.findChild<QTreeWidget*>("diagnosticsList");
  for (int k = 0; k < list->topLevelItemCount(); ++k)
    if (list->topLevelItem(k)->text(0) == code) return list->topLevelItem(k);
  return nullptr;
}

TEST_F(StudioTest, DiagnosticsListTheTaskProblemsAndAClickShowsTheObjectConcerned) {
  // A crafted cell: the elbow far outside its limits, the box sunk 3 cm into the table top.
  afford::CellDescription cell = afford::exampleCell("pick-place");
  cell.initialJointValues["arm/elbow_joint"] = {100.0};
  cell.initialJointValues["box/root_joint"][2] = 0.42;
  const std::string file = (dir_ / "broken.afford").string();
  afford::storage::writeProject(cell, afford::SolveSettings(), file, false);
  MainWindow w;
  w.resize(1280, 860);
  w.show();
  ASSERT_TRUE(w.openFile(QString::fromStdString(file)));
  ASSERT_TRUE(diagnosticsCurrent(w));
  QTreeWidgetItem* limits = diagnosticItem(w, "initial-out-of-limits");
  QTreeWidgetItem* collision = diagnosticItem(w, "initial-collision");
  ASSERT_NE(limits, nullptr);
  ASSERT_NE(collision, nullptr);
  EXPECT_TRUE(limits->text(1).contains("arm/elbow_joint")) << limits->text(1).toStdString();
  EXPECT_EQ(limits->data(0, Qt::UserRole + 1).toString(), "error");
  EXPECT_FALSE(limits->icon(0).isNull());
  auto* taskDock = w.findChild<QDockWidget*>("TaskDock");
  taskDock->raise();
  settle();

  // A click on the collision selects the box's link in the tree and frames it.
  auto* list = w.findChild<QTreeWidget*>("diagnosticsList");
  auto* tree = w.findChild<QTreeWidget*>("sceneTree");
  const afford::render::Camera before = w.viewport()->camera();
  list->setCurrentItem(collision);
  emit list->itemClicked(collision, 0);
  settle();
  ASSERT_NE(tree->currentItem(), nullptr);
  const QStringList subjects = collision->data(0, Qt::UserRole).toStringList();
  ASSERT_FALSE(subjects.isEmpty());
  EXPECT_EQ(tree->currentItem()->data(0, Qt::UserRole + 2).toString(), subjects.front());
  const afford::render::Camera framed = w.viewport()->camera();
  EXPECT_NE(framed.target, before.target);
  // The view looks at the two bodies in contact, the box (0.45, 0.2) and the table.
  EXPECT_LT((framed.eye - framed.target).norm(), (before.eye - before.target).norm());
  // Its message and fix in full below the list.
  EXPECT_TRUE(w.findChild<QLabel*>("diagnosticDetail")->text().contains("Fix:"));
  keepScreenshot(w.grab().toImage(), "diagnostics.png");
  // A click on the joint selects its robot, whose inspector has the joint's slider.
  emit list->itemClicked(limits, 0);
  settle();
  EXPECT_EQ(tree->currentItem()->data(0, Qt::UserRole).toInt(), kPart);
  EXPECT_EQ(tree->currentItem()->text(0), "arm");
  auto* elbow = w.findChild<QDoubleSpinBox*>("jointValue:arm/elbow_joint");
  ASSERT_NE(elbow, nullptr);
  // Fixed through the inspector, the finding goes away once the list is recomputed.
  elbow->setValue(0.5);
  ASSERT_TRUE(diagnosticsCurrent(w));
  EXPECT_DOUBLE_EQ(w.document()->cell().initialJointValues.at("arm/elbow_joint").front(), 0.5);
  if (QTreeWidgetItem* left = diagnosticItem(w, "initial-out-of-limits"))
    ADD_FAILURE() << left->text(1).toStdString();
  EXPECT_NE(diagnosticItem(w, "initial-collision"), nullptr);
}

TEST_F(StudioTest, GraphWeightsAndRulesAreEditedInTheGraphPanel) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  w.findChild<QDockWidget*>("GraphDock")->raise();
  settle();
  auto* weights = w.findChild<QTableWidget*>("graphWeights");
  ASSERT_NE(weights, nullptr);
  ASSERT_TRUE(waitFor([&] { return weights->rowCount() > 0; }, 60));
  // The first transition a planner selects, at its default weight.
  const std::string name = weights->item(0, 0)->text().toStdString();
  EXPECT_EQ(weights->item(0, 2)->text(), "1");
  EXPECT_FALSE(w.document()->cell().graphWeights.count(name));
  weights->item(0, 2)->setText("2.5");
  ASSERT_TRUE(w.document()->cell().graphWeights.count(name)) << name;
  EXPECT_DOUBLE_EQ(w.document()->cell().graphWeights.at(name), 2.5);
  // The graph the planners get carries it.
  const afford::Graph& graph = *w.document()->graphProblem()->graph;
  double weight = 0.0;
  for (const auto& c : graph.chains())
    if (c.name == name) weight = c.weight;
  for (const auto& t : graph.transitions())
    if (t.name == name && t.chain < 0) weight = t.weight;
  EXPECT_DOUBLE_EQ(weight, 2.5);
  w.findChild<QAction*>("actionUndo")->trigger();
  EXPECT_FALSE(w.document()->cell().graphWeights.count(name));
  // A negative weight is refused, with the message, and the table shows the value again.
  ASSERT_TRUE(waitFor([&] { return weights->rowCount() > 0; }, 60));
  const QString shown = messageBoxTextOf([&] { weights->item(0, 2)->setText("-1"); });
  EXPECT_TRUE(shown.contains("-1")) << shown.toStdString();
  EXPECT_FALSE(w.document()->cell().graphWeights.count(name));

  // A rule forbidding the crossed top handle, applied as one command.
  auto* rules = w.findChild<QTableWidget*>("graphRules");
  w.findChild<QPushButton*>("addRuleButton")->click();
  ASSERT_EQ(rules->rowCount(), 1);
  rules->item(0, 1)->setText("box/top_crossed");
  rules->item(0, 2)->setCheckState(Qt::Unchecked);
  w.findChild<QPushButton*>("applyRulesButton")->click();
  const auto& stored = w.document()->cell().graphRules;
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].grippers, ".*");
  EXPECT_EQ(stored[0].handles, "box/top_crossed");
  EXPECT_FALSE(stored[0].allow);
  w.findChild<QAction*>("actionUndo")->trigger();
  EXPECT_TRUE(w.document()->cell().graphRules.empty());
  EXPECT_FALSE(w.document()->isModified());
}

TEST_F(StudioTest, TwoRunsAreComparedSideBySide) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  auto* solve = w.findChild<QPushButton*>("solveButton");
  auto* seed = w.findChild<QSpinBox*>("seed");
  ASSERT_NE(seed, nullptr);
  // Two solves with seeds 1 and 2 (the seed change is saved before the second solve).
  for (int s : {1, 2}) {
    seed->setValue(s);
    emit seed->editingFinished();  // a set-planner command when the seed changed
    if (w.document()->isModified())
      // "Save before solving": its default button saves.
      QTimer::singleShot(0, [] {
        waitFor([] { return qobject_cast<QMessageBox*>(QApplication::activeModalWidget()); }, 30);
        if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget()))
          box->defaultButton()->click();
      });
    solve->click();
    ASSERT_TRUE(waitFor([&] { return solve->isEnabled(); }, 300)) << "the solve did not end";
    settle();
  }
  ASSERT_EQ(w.document()->runs().size(), 2u);
  auto* runs = w.findChild<QTableWidget*>("runsTable");
  auto* compare = w.findChild<QPushButton*>("compareRunsButton");
  ASSERT_EQ(runs->rowCount(), 2);
  runs->clearSelection();
  runs->selectRow(0);
  EXPECT_FALSE(compare->isEnabled());  // one run: it plays, nothing to compare
  runs->selectionModel()->select(runs->model()->index(1, 0),
                                 QItemSelectionModel::Select | QItemSelectionModel::Rows);
  ASSERT_TRUE(compare->isEnabled());
  compare->click();
  auto* table = w.findChild<QTableWidget*>("runComparison");
  ASSERT_TRUE(table->isVisible());
  std::map<QString, std::pair<QString, QString>> rows;
  for (int r = 0; r < table->rowCount(); ++r)
    rows[table->item(r, 0)->text()] = {table->item(r, 1)->text(), table->item(r, 2)->text()};
  const auto first = w.document()->loadRun(w.document()->runs()[0].id);
  const auto second = w.document()->loadRun(w.document()->runs()[1].id);
  EXPECT_EQ(rows["seed"], std::make_pair(QString("1"), QString("2")));
  EXPECT_EQ(rows["iterations"].first, QString::number(first.statistics.iterations));
  EXPECT_EQ(rows["iterations"].second, QString::number(second.statistics.iterations));
  EXPECT_EQ(rows["nodes"].second, QString::number(second.statistics.nodes));
  EXPECT_EQ(rows["leaves"].first, QString::number(first.statistics.leaves));
  EXPECT_EQ(rows["status"], std::make_pair(QString("solved"), QString("solved")));
  for (const char* quantity :
       {"time (s)", "connected components", "path length", "optimized length", "duration (s)"})
    EXPECT_TRUE(rows.count(quantity)) << quantity;
  // The seed differs, so it is bold; the equal planner is not.
  for (int r = 0; r < table->rowCount(); ++r) {
    if (table->item(r, 0)->text() == "seed") {
      EXPECT_TRUE(table->item(r, 1)->font().bold());
    }
    if (table->item(r, 0)->text() == "planner") {
      EXPECT_FALSE(table->item(r, 1)->font().bold());
    }
  }
  // The Runs dock floated (as a user would to read it) for the picture.
  auto* runsDock = w.findChild<QDockWidget*>("RunsDock");
  runsDock->setFloating(true);
  runsDock->resize(720, 560);
  settle();
  keepScreenshot(runsDock->grab().toImage(), "runs-compared.png");
}

// Runs File > Import > `action`, fills the form's fields (line edits by object name) and
// accepts it.
void importThroughMenu(MainWindow& w, const QString& action,
                       const std::map<QString, QString>& fields,
                       const std::map<QString, double>& numbers = {},
                       const std::string& screenshot = "") {
  QTimer::singleShot(0, [&] {
    waitFor([] { return QApplication::activeModalWidget() != nullptr; }, 30);
    auto* dialog = qobject_cast<QDialog*>(QApplication::activeModalWidget());
    if (!dialog || dialog->objectName() != "importDialog") {
      if (dialog) dialog->reject();
      return;
    }
    for (const auto& [name, text] : fields)
      if (auto* edit = dialog->findChild<QLineEdit*>(name)) edit->setText(text);
    for (const auto& [name, value] : numbers)
      if (auto* box = dialog->findChild<QDoubleSpinBox*>(name)) box->setValue(value);
    if (!screenshot.empty()) keepScreenshot(dialog->grab().toImage(), screenshot);
    dialog->accept();
  });
  w.findChild<QAction*>(action)->trigger();
  settle();
}

TEST_F(StudioTest, ImportingARobotAnEnvironmentAnObjectAndAMeshIntoAnEmptyProject) {
  const std::string file = (dir_ / "empty.afford").string();
  afford::CellDescription empty;
  empty.name = "from files";
  afford::storage::writeProject(empty, afford::SolveSettings(), file, false);
  MainWindow w;
  w.resize(1280, 860);
  w.show();
  ASSERT_TRUE(w.openFile(QString::fromStdString(file)));
  const fs::path common = fs::path(AFFORD_SOURCE_DIR) / "core/examples/common";
  auto path = [&](const char* name) { return QString::fromStdString((common / name).string()); };
  importThroughMenu(
      w, "actionImportRobot",
      {{"importPrefix", "arm"}, {"importFile", path("arm.urdf")}, {"importSrdf", path("arm.srdf")}},
      {}, "import-dialog.png");
  importThroughMenu(w, "actionImportEnvironment",
                    {{"importPrefix", "table"},
                     {"importFile", path("table.urdf")},
                     {"importSrdf", path("table.srdf")}},
                    {{"importX", 0.55}});
  importThroughMenu(w, "actionImportObject",
                    {{"importFile", path("box.urdf")}, {"importSrdf", path("box.srdf")}});
  const fs::path stl = dir_ / "crate.stl";
  afford::test::writeBoxStl(stl, afford::Vector3(0.2, 0.1, 0.1));
  importThroughMenu(w, "actionImportObject",
                    {{"importFile", QString::fromStdString(stl.string())}});
  const auto& parts = w.document()->cell().parts;
  ASSERT_EQ(parts.size(), 4u);
  EXPECT_EQ(parts[0].prefix, "arm");
  EXPECT_EQ(parts[0].kind, afford::PartKind::Robot);
  EXPECT_EQ(parts[1].kind, afford::PartKind::Environment);
  EXPECT_DOUBLE_EQ(parts[1].basePose.t.x(), 0.55);
  EXPECT_EQ(parts[2].prefix, "box");  // the file's name
  EXPECT_EQ(parts[2].rootJoint, afford::JointType::Floating);
  EXPECT_EQ(parts[3].prefix, "crate");
  EXPECT_EQ(parts[3].source.meshes.size(), 1u);  // the mesh bytes are in the project
  EXPECT_EQ(afford::annotationsOf(parts[2]).handles.size(), 6u);
  // The model has them all; the last import is selected.
  EXPECT_EQ(w.document()->model()->parts.size(), 4u);
  EXPECT_TRUE(w.findChild<QTreeWidget*>("sceneTree")->currentItem()->text(0) == "crate");
  EXPECT_TRUE(w.findChild<QAction*>("actionUndo")->text().contains("crate"));

  // The crate above the table, then a contact from its top face: a mesh face pick.
  w.document()->execute(
      afford::editor::setObjectPose(afford::editor::JointRole::Initial, "crate",
                                    afford::SE3::translation(afford::Vector3(0.55, -0.25, 0.45))));
  w.viewport()->fit(afford::render::View::Top);
  const auto pixel = w.viewport()->pixelOf(afford::Vector3(0.6, -0.25, 0.5));
  ASSERT_TRUE(pixel);
  const auto pick = w.viewport()->facePickAt(pixel->toPoint());
  ASSERT_TRUE(pick);
  EXPECT_EQ(pick->part, "crate");
  EXPECT_NEAR(pick->normal.z(), 1.0, 1e-9);
  w.findChild<QAction*>("actionContactFromFace")->setChecked(true);
  click(w.viewport(), *pixel);
  const auto contacts = afford::annotationsOf(w.document()->cell().parts[3]).contacts;
  ASSERT_EQ(contacts.size(), 1u);
  // The two triangles of the top face joined: the 0.2 x 0.1 rectangle.
  EXPECT_NEAR(afford::editor::polygonArea(contacts[0]), 0.02, 1e-6);
  w.viewport()->fit(afford::render::View::Iso);
  settle();
  keepScreenshot(w.grab().toImage(), "imported-parts.png");

  // Saved and reopened, the project needs none of the files.
  ASSERT_TRUE(w.save());
  fs::remove(stl);
  MainWindow again;
  ASSERT_TRUE(again.openFile(QString::fromStdString(file)));
  EXPECT_EQ(again.document()->model()->parts.size(), 4u);
}

TEST_F(StudioTest, ImportingTheUr5FromSharedData) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const auto robots = data / "example-robot-data/robots/ur_description";
  const fs::path urdf = robots / "urdf/ur5_gripper.urdf", srdf = robots / "srdf/ur5_gripper.srdf";
  if (!fs::exists(urdf) || !fs::exists(srdf))
    GTEST_SKIP() << "the UR5 is not in " << robots << ": the import of a third-party robot is "
                 << "not exercised";
  // Its meshes are package:// URIs, resolved through ROS_PACKAGE_PATH (as by afford edit).
  const QByteArray previous = qgetenv("ROS_PACKAGE_PATH");
  qputenv("ROS_PACKAGE_PATH", QByteArray::fromStdString(data.string()));
  const auto window = openWindow({}, QSize(1280, 800));
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  importThroughMenu(w, "actionImportRobot",
                    {{"importPrefix", "ur5"},
                     {"importFile", QString::fromStdString(urdf.string())},
                     {"importSrdf", QString::fromStdString(srdf.string())}},
                    {{"importY", 1.0}});
  qputenv("ROS_PACKAGE_PATH", previous);
  ASSERT_EQ(w.document()->cell().parts.size(), 4u);
  const afford::CellPart& ur5 = w.document()->cell().parts.back();
  EXPECT_EQ(ur5.prefix, "ur5");
  EXPECT_FALSE(ur5.source.meshes.empty());
  EXPECT_EQ(afford::annotationsOf(ur5).grippers.size(), 1u);
  EXPECT_TRUE(w.document()->model()->findJoint("ur5/shoulder_pan_joint").has_value());
}

TEST_F(StudioTest, AnImportOfAMissingFileIsRefusedWithItsName) {
  const auto window = openWindow({}, QSize(1280, 800));
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  const std::uint64_t revision = w.document()->project().revision();
  const QString missing = QString::fromStdString((dir_ / "nothing.urdf").string());
  QString shown;
  QTimer::singleShot(0, [&] {
    waitFor([] { return QApplication::activeModalWidget() != nullptr; }, 30);
    if (auto* dialog = qobject_cast<QDialog*>(QApplication::activeModalWidget())) {
      dialog->findChild<QLineEdit*>("importFile")->setText(missing);
      // The error box opens once the dialog closed: read and close it then.
      QTimer::singleShot(0, [&] {
        waitFor([] { return qobject_cast<QMessageBox*>(QApplication::activeModalWidget()); }, 30);
        if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
          shown = box->text();
          box->accept();
        }
      });
      dialog->accept();
    }
  });
  w.findChild<QAction*>("actionImportRobot")->trigger();
  settle();
  EXPECT_TRUE(shown.contains("nothing.urdf")) << shown.toStdString();
  EXPECT_EQ(w.document()->project().revision(), revision);
  EXPECT_EQ(w.document()->cell().parts.size(), 3u);
}

// The executable chooses its back-end at start: on the offscreen platform afford-studio hands
// over to afford-studio-software; under Xvfb it keeps OpenGL.
QProcess::ProcessError runStudio(const QStringList& args, const QProcessEnvironment& env,
                                 QString& output, int& status) {
  QProcess p;
  p.setProcessEnvironment(env);
  p.setProcessChannelMode(QProcess::MergedChannels);
  p.start(args.front(), args.mid(1));
  p.waitForFinished(120000);
  output = QString::fromLocal8Bit(p.readAll());
  status = p.exitCode();
  return p.error();
}

TEST_F(StudioTest, TheStudioExecutableHandsOverToSoftwareWithoutOpenGl) {
  const QString png = QString::fromStdString((dir_ / "window.png").string());
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("QT_QPA_PLATFORM", "offscreen");
  QString output;
  int status = -1;
  runStudio({AFFORD_STUDIO, QString::fromStdString(project_), "--screenshot", png}, env, output,
            status);
  EXPECT_EQ(status, 0) << output.toStdString();
  EXPECT_TRUE(output.contains("software (OSMesa)")) << output.toStdString();
  const QImage image(png);
  ASSERT_FALSE(image.isNull());
  EXPECT_GT(centralCoverage(image), 0.1);
}

TEST_F(StudioTest, OpenGlBackEndUnderXvfb) {
  XServer x;
  if (const std::string why = x.start(); !why.empty())
    GTEST_SKIP() << "no X server for the OpenGL back-end: " << why;
  const QString png = QString::fromStdString((dir_ / "window-gl.png").string());
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert("QT_QPA_PLATFORM", "xcb");
  env.insert("DISPLAY", QString::fromStdString(x.display()));
  QString output;
  int status = -1;
  runStudio({AFFORD_STUDIO, QString::fromStdString(project_), "--screenshot", png}, env, output,
            status);
  EXPECT_EQ(status, 0) << output.toStdString();
  EXPECT_TRUE(output.contains("viewport: OpenGL")) << output.toStdString();
  const QImage image(png);
  ASSERT_FALSE(image.isNull());
  EXPECT_GT(centralCoverage(image), 0.1);
}

}  // namespace

int main(int argc, char** argv) {
  // The offscreen platform and the software viewport: no display needed.
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QStandardPaths::setTestModeEnabled(true);  // recent files go to a test settings folder
  QApplication app(argc, argv);
  QApplication::setOrganizationName("Afford");
  QApplication::setApplicationName("afford-studio-tests");
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// --- collision overlay, view toggles, gizmos --------------------------------------------------

// The body frames of the part `prefix`.
std::vector<afford::FrameIndex> bodiesOf(const afford::Model& model, const std::string& prefix) {
  for (const auto& p : model.parts)
    if (p.prefix == prefix) return p.bodies;
  return {};
}

// The part (prefix) of a body frame.
std::string partOf(const afford::Model& model, afford::FrameIndex body) {
  const int part = model.frames[std::size_t(body)].part;
  return part >= 0 ? model.parts[std::size_t(part)].prefix : std::string();
}

TEST_F(StudioTest, CollidingPairsAreRedTheSunkBoxAndTheTableButNothingInPickPlace) {
  {
    MainWindow w;
    w.resize(1280, 860);
    w.show();
    ASSERT_TRUE(w.openFile(QString::fromStdString(project_)));
    settle();
    ASSERT_NE(w.scene(), nullptr);
    // The box stands on the table top: touching, not colliding.
    EXPECT_TRUE(w.scene()->highlightedBodies().empty())
        << w.scene()->model().frames[std::size_t(w.scene()->highlightedBodies().front())].name;
  }
  // The box sunk 3 cm into the table top.
  afford::CellDescription cell = afford::exampleCell("pick-place");
  cell.initialJointValues["box/root_joint"][2] = 0.42;
  const std::string file = (dir_ / "sunk.afford").string();
  afford::storage::writeProject(cell, afford::SolveSettings(), file, false);
  MainWindow w;
  w.resize(1280, 860);
  w.show();
  ASSERT_TRUE(w.openFile(QString::fromStdString(file)));
  settle();
  const afford::Model& model = w.scene()->model();
  const auto highlighted = w.scene()->highlightedBodies();
  std::set<std::string> parts;
  for (afford::FrameIndex f : highlighted) parts.insert(partOf(model, f));
  EXPECT_EQ(parts, (std::set<std::string>{"box", "table"}));
  for (const std::string prefix : {"box", "table"}) {
    bool any = false;
    for (afford::FrameIndex f : bodiesOf(model, prefix))
      any = any || std::count(highlighted.begin(), highlighted.end(), f);
    EXPECT_TRUE(any) << prefix;
  }
  keepScreenshot(w.grab().toImage(), "colliding-pairs.png");
  // Lifted back onto the table through an edit of the initial configuration, nothing is red.
  std::vector<double> lifted = cell.initialJointValues["box/root_joint"];
  lifted[2] = 0.45;
  w.document()->execute(
      afford::editor::setJointValues(afford::editor::JointRole::Initial, "box/root_joint", lifted));
  settle();
  EXPECT_TRUE(w.scene()->highlightedBodies().empty());
  w.document()->undo();
  settle();
  EXPECT_FALSE(w.scene()->highlightedBodies().empty());
}

TEST_F(StudioTest, ViewTogglesShowCollisionGeometryAndTheSelectionGlows) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  settle();
  auto* collision = w.findChild<QAction*>("actionShowCollision");
  ASSERT_NE(collision, nullptr);
  EXPECT_FALSE(w.scene()->collisionVisible());
  const QImage plain = w.viewport()->grabFrame();
  collision->trigger();
  settle();
  EXPECT_TRUE(collision->isChecked());
  EXPECT_TRUE(w.scene()->collisionVisible());
  const QImage withCollision = w.viewport()->grabFrame();
  EXPECT_NE(plain, withCollision);
  // Kept through a rebuild of the scene (another toggle of the View menu).
  auto* approach = w.findChild<QAction*>("actionShowApproach");
  ASSERT_NE(approach, nullptr);
  approach->trigger();  // off
  settle();
  EXPECT_FALSE(approach->isChecked());
  EXPECT_TRUE(w.scene()->collisionVisible());
  const QImage withoutApproach = w.viewport()->grabFrame();
  EXPECT_NE(withCollision, withoutApproach);
  approach->trigger();
  collision->trigger();
  settle();
  EXPECT_FALSE(w.scene()->collisionVisible());
  EXPECT_EQ(w.viewport()->grabFrame(), plain);

  const afford::Model& model = w.scene()->model();
  EXPECT_TRUE(w.scene()->selectedBodies().empty());
  // A part: all its bodies.
  ASSERT_TRUE(select(w, kPart, "box", "box"));
  auto boxBodies = bodiesOf(model, "box");
  std::sort(boxBodies.begin(), boxBodies.end());
  EXPECT_EQ(w.scene()->selectedBodies(), boxBodies);
  EXPECT_NE(w.viewport()->grabFrame(), plain);
  // An annotation: its link.
  ASSERT_TRUE(select(w, kGripper, "arm", "gripper"));
  afford::PartAnnotations arm = afford::annotationsOf(w.document()->cell().parts[0]);
  ASSERT_FALSE(arm.grippers.empty());
  const auto link = model.findFrame("arm/" + arm.grippers.front().link);
  ASSERT_TRUE(link);
  EXPECT_EQ(w.scene()->selectedBodies(), std::vector<afford::FrameIndex>{*link});
  // A link.
  ASSERT_TRUE(select(w, kLink, "table", "table/table_link"));
  EXPECT_EQ(w.scene()->selectedBodies(),
            std::vector<afford::FrameIndex>{*model.findFrame("table/table_link")});
}

void mouse(QWidget* widget, QEvent::Type type, QPointF at, Qt::MouseButtons buttons) {
  QMouseEvent event(type, at, widget->mapToGlobal(at),
                    type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton, buttons,
                    Qt::NoModifier);
  QApplication::sendEvent(widget, &event);
}

// Presses at `from`, moves in `steps` steps to `to` with the left button down, releases.
void drag(QWidget* widget, QPointF from, QPointF to, int steps = 6) {
  mouse(widget, QEvent::MouseButtonPress, from, Qt::LeftButton);
  for (int k = 1; k <= steps; ++k)
    mouse(widget, QEvent::MouseMove, from + (to - from) * (double(k) / steps), Qt::LeftButton);
  mouse(widget, QEvent::MouseButtonRelease, to, Qt::NoButton);
  settle();
}

// An orthographic camera looking at `target` from the front and above (direction (0, -1,
// 0.8)): world x is the image's x axis, so a drag of the x arrow by n pixels is n pixels of
// world length, worldPerPixel each.
void lookFromFrontAbove(afford::gui::Viewport* view, const afford::Vector3& target) {
  afford::render::Camera c;
  c.target = target;
  c.eye = target + 2.0 * afford::Vector3(0.0, -1.0, 0.8).normalized();
  c.up = afford::Vector3::UnitZ();
  c.projection = afford::render::Projection::Orthographic;
  c.orthoHalfHeight = 0.5;
  view->setCamera(c);
  settle();
}

afford::SE3 initialPoseOf(MainWindow& w, const std::string& object) {
  const std::vector<double>& v = w.document()->cell().initialJointValues.at(object + "/root_joint");
  return afford::SE3(Eigen::Quaterniond(v[6], v[3], v[4], v[5]), afford::Vector3(v[0], v[1], v[2]));
}

TEST_F(StudioTest, DraggingTheGizmoArrowMovesTheBoxAndOneUndoRestoresIt) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  settle();
  afford::gui::Viewport* view = w.viewport();
  EXPECT_EQ(view->gizmo(), nullptr);
  ASSERT_TRUE(select(w, kPart, "box", "box"));
  ASSERT_NE(view->gizmo(), nullptr);
  const afford::SE3 before = initialPoseOf(w, "box");
  EXPECT_TRUE(view->gizmo()->geometry().pose.isApprox(before, 1e-12));
  lookFromFrontAbove(view, before.t);
  const double metresPerPixel = view->worldPerPixel(before.t);
  const double length = view->gizmo()->geometry().length;
  EXPECT_NEAR(length, 90.0 * metresPerPixel, 1e-9);  // 90 pixels whatever the zoom
  // and whatever the size of the view.
  // The window made lower (the main window lays the view out: its height is what it gives).
  const QSize size = view->size(), windowSize = w.size();
  w.resize(windowSize.width(), windowSize.height() - size.height() / 2);
  settle();
  ASSERT_LT(view->height(), size.height());
  EXPECT_NEAR(view->gizmo()->geometry().length, 90.0 * view->worldPerPixel(before.t), 1e-9);
  EXPECT_NEAR(view->gizmo()->geometry().length, length * size.height() / view->height(),
              0.02 * length);
  w.resize(windowSize);
  settle();
  ASSERT_EQ(view->size(), size);
  ASSERT_NEAR(view->gizmo()->geometry().length, length, 1e-9);
  keepScreenshot(w.grab().toImage(), "gizmo.png");

  // Press on the x arrow's shaft, drag 40 pixels to the right.
  const auto origin = view->pixelOf(before.t);
  const auto onArrow = view->pixelOf(before.t + afford::Vector3(0.6 * length, 0.0, 0.0));
  ASSERT_TRUE(origin && onArrow);
  EXPECT_NEAR(onArrow->y(), origin->y(), 1e-6);  // world x is the image's x
  const QPointF from(std::round(onArrow->x()), std::round(onArrow->y()));
  // Hovering over the arrow marks it; off the gizmo, nothing is marked.
  mouse(view, QEvent::MouseMove, from, Qt::NoButton);
  EXPECT_EQ(view->gizmo()->active(),
            (afford::render::GizmoHandle{afford::render::GizmoKind::Translate, 0}));
  mouse(view, QEvent::MouseMove, QPointF(5, 5), Qt::NoButton);
  EXPECT_FALSE(view->gizmo()->active());
  const int undoBefore = int(w.document()->project().revision());
  drag(view, from, from + QPointF(40, 0));
  EXPECT_FALSE(view->draggingGizmo());
  const afford::SE3 moved = initialPoseOf(w, "box");
  // 40 pixels of worldPerPixel each; the drag plane is exact in an orthographic view, so the
  // tolerance is a small fraction of a pixel.
  EXPECT_NEAR(moved.t.x() - before.t.x(), 40.0 * metresPerPixel, 0.05 * metresPerPixel);
  EXPECT_NEAR(moved.t.y(), before.t.y(), 1e-9);
  EXPECT_NEAR(moved.t.z(), before.t.z(), 1e-9);
  EXPECT_TRUE(moved.R.isApprox(before.R, 1e-9));
  EXPECT_GT(int(w.document()->project().revision()), undoBefore);
  // The gizmo followed the box.
  EXPECT_TRUE(view->gizmo()->geometry().pose.t.isApprox(moved.t, 1e-9));
  EXPECT_TRUE(w.findChild<QAction*>("actionUndo")->text().contains("box"))
      << w.findChild<QAction*>("actionUndo")->text().toStdString();
  // One undo step restores the pose the drag started from; redo gives the end of the drag.
  w.findChild<QAction*>("actionUndo")->trigger();
  EXPECT_TRUE(initialPoseOf(w, "box").isApprox(before, 1e-12));
  w.findChild<QAction*>("actionRedo")->trigger();
  EXPECT_TRUE(initialPoseOf(w, "box").t.isApprox(moved.t, 1e-12));
  w.findChild<QAction*>("actionUndo")->trigger();

  // With a 1 cm step the displacement is a whole number of centimetres.
  auto* step = w.findChild<QComboBox*>("snapTranslation");
  ASSERT_NE(step, nullptr);
  step->setCurrentIndex(step->findText("1 cm"));
  EXPECT_DOUBLE_EQ(view->translationStep(), 0.01);
  drag(view, from, from + QPointF(57, 0));
  const double dx = initialPoseOf(w, "box").t.x() - before.t.x();
  EXPECT_NEAR(dx / 0.01, std::round(dx / 0.01), 1e-6) << dx;
  EXPECT_NEAR(dx, 57.0 * metresPerPixel, 0.5 * 0.01 + 0.05 * metresPerPixel);
  // A press off the gizmo orbits the camera instead and moves nothing.
  const afford::SE3 snapped = initialPoseOf(w, "box");
  const afford::render::Camera camera = view->camera();
  drag(view, QPointF(20, 20), QPointF(80, 40));
  EXPECT_TRUE(initialPoseOf(w, "box").isApprox(snapped, 1e-12));
  EXPECT_NE(view->camera().eye, camera.eye);
}

TEST_F(StudioTest, ARotateDragWithA15DegreeStepTurnsTheBoxByAMultipleOf15Degrees) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(select(w, kPart, "box", "box"));
  afford::gui::Viewport* view = w.viewport();
  const afford::SE3 before = initialPoseOf(w, "box");
  lookFromFrontAbove(view, before.t);
  auto* step = w.findChild<QComboBox*>("snapRotation");
  ASSERT_NE(step, nullptr);
  step->setCurrentIndex(step->findText("15°"));
  EXPECT_NEAR(view->angleStep(), M_PI / 12, 1e-15);
  // The ring of the z axis (in the xy plane, radius 1.25 L): from -60° to -20° about z.
  const double r = afford::render::kGizmoRingRadius * view->gizmo()->geometry().length;
  auto ringPixel = [&](double degrees) {
    const double a = degrees * M_PI / 180.0;
    const auto p = view->pixelOf(before.t + r * afford::Vector3(std::cos(a), std::sin(a), 0.0));
    return QPointF(std::round(p->x()), std::round(p->y()));
  };
  const int revision = int(w.document()->project().revision());
  drag(view, ringPixel(-60.0), ringPixel(-20.0), 8);
  ASSERT_GT(int(w.document()->project().revision()), revision) << "the ring was not hit";
  const afford::SE3 turned = initialPoseOf(w, "box");
  // The turn is about the vertical through the box's origin, a multiple of 15 degrees (40
  // rounds to 45).
  const Eigen::AngleAxisd turn(turned.R * before.R.transpose());
  const double degrees = turn.angle() * 180.0 / M_PI * (turn.axis().z() < 0 ? -1.0 : 1.0);
  EXPECT_NEAR(std::abs(turn.axis().z()), 1.0, 1e-9);
  EXPECT_NEAR(degrees / 15.0, std::round(degrees / 15.0), 1e-6) << degrees;
  EXPECT_NEAR(degrees, 45.0, 1e-6);
  EXPECT_TRUE(turned.t.isApprox(before.t, 1e-12));
  w.findChild<QAction*>("actionUndo")->trigger();
  EXPECT_TRUE(initialPoseOf(w, "box").isApprox(before, 1e-12));
}

TEST_F(StudioTest, DraggingAHandleGizmoEditsTheHandlePose) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(select(w, kHandle, "box", "top"));
  afford::gui::Viewport* view = w.viewport();
  ASSERT_NE(view->gizmo(), nullptr);
  afford::PartAnnotations storage;
  const afford::HandleAnnotation top = *handleNamed(w.document()->cell(), "box", "top", storage);
  // The gizmo stands at the handle's frame in the world: the box's pose times the position.
  const afford::SE3 box = initialPoseOf(w, "box");
  const afford::SE3 world = view->gizmo()->geometry().pose;
  EXPECT_TRUE(world.isApprox(box * top.position, 1e-9));
  lookFromFrontAbove(view, world.t);
  const double metresPerPixel = view->worldPerPixel(world.t);
  const double length = view->gizmo()->geometry().length;
  const auto onArrow = view->pixelOf(world.t + afford::Vector3(0.6 * length, 0.0, 0.0));
  ASSERT_TRUE(onArrow);
  const QPointF from(std::round(onArrow->x()), std::round(onArrow->y()));
  drag(view, from, from + QPointF(-30, 0));
  const afford::HandleAnnotation moved = *handleNamed(w.document()->cell(), "box", "top", storage);
  // 30 pixels towards -x in the world, i.e. box.R^T times that in the box's link.
  const afford::Vector3 expected =
      top.position.t + box.R.transpose() * afford::Vector3(-30.0 * metresPerPixel, 0.0, 0.0);
  EXPECT_LT((moved.position.t - expected).norm(), 0.05 * metresPerPixel)
      << moved.position.t.transpose();
  EXPECT_TRUE(moved.position.R.isApprox(top.position.R, 1e-9));
  EXPECT_EQ(moved.clearance, top.clearance);
  // The inspector shows it; one undo restores it.
  EXPECT_NEAR(field<QDoubleSpinBox>(w, "handle.x")->value(), moved.position.t.x(), 1e-4);
  w.findChild<QAction*>("actionUndo")->trigger();
  EXPECT_TRUE(handleNamed(w.document()->cell(), "box", "top", storage)
                  ->position.isApprox(top.position, 1e-12));

  // In local axes the arrows are the handle frame's: a drag of its x arrow (the approach)
  // moves the handle along its own x.
  auto* local = w.findChild<QAction*>("actionGizmoLocalAxes");
  ASSERT_NE(local, nullptr);
  local->setChecked(true);
  settle();
  ASSERT_TRUE(view->gizmo()->geometry().localAxes);
  const afford::Vector3 approach = view->gizmo()->geometry().axis(0);
  EXPECT_TRUE(approach.isApprox(world.R.col(0), 1e-9));
  const auto a = view->pixelOf(world.t + 0.6 * length * approach);
  const auto b = view->pixelOf(world.t + 0.9 * length * approach);
  ASSERT_TRUE(a && b);
  const QPointF along = (*b - *a) / std::hypot((*b - *a).x(), (*b - *a).y());
  // Press where the gizmo's own hit test finds the x arrow: seen from the front and above,
  // the approach arrow is foreshortened and a ring may be nearer at some points along it
  // (which one depends on the viewport's size, i.e. on the window layout).
  std::optional<QPointF> pressAt;
  for (double f = 0.95; f > 0.3 && !pressAt; f -= 0.05) {
    const auto p = view->pixelOf(world.t + f * length * approach);
    if (!p) continue;
    const QPointF pixel(std::round(p->x()), std::round(p->y()));
    const auto hit = view->gizmo()->handleAt(
        afford::render::rayThroughPixel(view->camera(), view->width(), view->height(),
                                        pixel.x() + 0.5, pixel.y() + 0.5),
        6.0 * metresPerPixel);
    if (hit && *hit == afford::render::GizmoHandle{afford::render::GizmoKind::Translate, 0})
      pressAt = pixel;
  }
  ASSERT_TRUE(pressAt) << "no pixel along the approach arrow hits it";
  const QPointF start = *pressAt;
  drag(view, start, start + 25.0 * along);
  const afford::HandleAnnotation slid = *handleNamed(w.document()->cell(), "box", "top", storage);
  const afford::Vector3 shift = slid.position.t - top.position.t;
  EXPECT_GT(shift.norm(), 10.0 * metresPerPixel);
  EXPECT_LT(shift.cross(top.position.R.col(0)).norm(), 1e-9 + 1e-6 * shift.norm())
      << shift.transpose();
  EXPECT_TRUE(slid.position.R.isApprox(top.position.R, 1e-9));
}

TEST_F(StudioTest, SnapOntoSupportFromTheViewportContextMenuPlacesTheSelectedObject) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(select(w, kPart, "box", "box"));
  // Lifted 10 cm above the table and moved.
  afford::SE3 lifted = initialPoseOf(w, "box");
  lifted.t += afford::Vector3(0.05, -0.1, 0.1);
  w.document()->execute(
      afford::editor::setObjectPose(afford::editor::JointRole::Initial, "box", lifted));
  w.document()->closeMerge();
  settle();
  bool triggered = false;
  QTimer::singleShot(0, [&] {
    waitFor([] { return qobject_cast<QMenu*>(QApplication::activePopupWidget()); }, 30);
    auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
    if (!menu) return;
    if (auto* place = menu->findChild<QAction*>("placeOn:table/top")) {
      place->trigger();
      triggered = true;
    }
    menu->close();
  });
  QContextMenuEvent event(QContextMenuEvent::Mouse, QPoint(100, 100),
                          w.viewport()->mapToGlobal(QPoint(100, 100)));
  QApplication::sendEvent(w.viewport(), &event);
  settle();
  ASSERT_TRUE(triggered);
  const afford::SE3 placed = initialPoseOf(w, "box");
  // On the table top (z 0.4): the 10 cm box's centre 5 cm above, where it was in x and y.
  EXPECT_NEAR(placed.t.z(), 0.45, 1e-6);
  EXPECT_NEAR(placed.t.x(), lifted.t.x(), 1e-6);
  EXPECT_NEAR(placed.t.y(), lifted.t.y(), 1e-6);
  EXPECT_TRUE(w.scene()->highlightedBodies().empty());
}

TEST_F(StudioTest, DraggingTheGizmoOfTheEnvironmentMovesItsBasePose) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(select(w, kPart, "table", "table"));
  afford::gui::Viewport* view = w.viewport();
  ASSERT_NE(view->gizmo(), nullptr);
  const afford::SE3 base = w.document()->cell().parts[1].basePose;
  EXPECT_TRUE(view->gizmo()->geometry().pose.isApprox(base, 1e-12));
  lookFromFrontAbove(view, base.t);
  const double metresPerPixel = view->worldPerPixel(base.t);
  const double length = view->gizmo()->geometry().length;
  const auto onArrow = view->pixelOf(base.t + afford::Vector3(0.6 * length, 0.0, 0.0));
  ASSERT_TRUE(onArrow);
  const QPointF from(std::round(onArrow->x()), std::round(onArrow->y()));
  const auto table = w.scene()->model().findFrame("table/table_link");
  ASSERT_TRUE(table);
  const double linkX = w.scene()->data().oMf[std::size_t(*table)].t.x();
  drag(view, from, from + QPointF(20, 0));
  const afford::SE3 moved = w.document()->cell().parts[1].basePose;
  EXPECT_NEAR(moved.t.x() - base.t.x(), 20.0 * metresPerPixel, 0.05 * metresPerPixel);
  EXPECT_NEAR(moved.t.y(), base.t.y(), 1e-9);
  EXPECT_NEAR(field<QDoubleSpinBox>(w, "base.x")->value(), moved.t.x(), 1e-4);
  // The scene was rebuilt with the table there, and the gizmo followed.
  EXPECT_NEAR(w.scene()->data().oMf[std::size_t(*table)].t.x() - linkX, moved.t.x() - base.t.x(),
              1e-9);
  EXPECT_TRUE(view->gizmo()->geometry().pose.isApprox(moved, 1e-12));
  w.findChild<QAction*>("actionUndo")->trigger();
  EXPECT_TRUE(w.document()->cell().parts[1].basePose.isApprox(base, 1e-12));
  EXPECT_TRUE(view->gizmo()->geometry().pose.isApprox(base, 1e-12));
}
