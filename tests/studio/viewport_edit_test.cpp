// The studio's 3D view on Qt's offscreen platform with the software viewport: the collision
// overlay (colliding pairs red), the view toggles and the selection glow, and the gizmo drags
// (move, rotate with a step, handle frames, snap onto a support, an environment's base pose),
// each one undoable editor command.
#include "studio_fixture.hpp"

namespace {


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

}  // namespace
