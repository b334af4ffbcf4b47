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
