// A solved run in the studio: replay without false collisions, the camera at open and
// following the gripper, plain-word steps in the timeline, the graph panel following the
// replay, and the project reopening on its latest run. One pick-place project is solved once
// for the suite (the Solve button, the real planner) and copied for each test.
#include <unistd.h>

#include "afford/collision/collision.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/render/camera.hpp"
#include "afford/render/collisions.hpp"
#include "afford/render/scene.hpp"
#include "panels.hpp"
#include "studio_fixture.hpp"

namespace {

class ReplayTest : public StudioTest {
 protected:
  static void SetUpTestSuite() {
    // One file per process: ctest runs each test in a process of its own, two at a time.
    solved_ = fs::path(testing::TempDir()) /
              ("studio-replay-solved-" + std::to_string(::getpid()) + ".afford");
    fs::remove(solved_);
    afford::storage::writeProject(afford::exampleCell("pick-place"), afford::SolveSettings(),
                                  solved_.string(), false);
    MainWindow w;
    w.show();
    if (!w.openFile(QString::fromStdString(solved_.string()))) return;
    auto* solve = w.findChild<QPushButton*>("solveButton");
    solve->click();
    solvedOk_ = waitFor([&] { return solve->isEnabled(); }, 300) && !w.document()->runs().empty() &&
                w.document()->runs().back().status == afford::storage::RunStatus::Solved;
    settle();
  }
  static void TearDownTestSuite() { fs::remove(solved_); }
  void SetUp() override {
    StudioTest::SetUp();
    ASSERT_TRUE(solvedOk_) << "the suite's pick-place solve did not store a solved run";
    fs::copy_file(solved_, project_, fs::copy_options::overwrite_existing);
  }
  afford::storage::RunRecord run() const {
    afford::storage::OpenOptions ro;
    ro.readOnly = true;
    const auto db = afford::storage::ProjectDatabase::open(project_, ro);
    return db.loadRun(db.listRuns().back().id);
  }
  // The sample times at which the box is carried: held by the gripper (the state the motion
  // lies in has a grasp) and lifted more than 1 cm off the table.
  std::vector<double> carryingTimes(MainWindow& w) const {
    const afford::storage::RunRecord r = run();
    const afford::Graph& g = *w.document()->graphProblem()->graph;
    const afford::Model& m = *w.document()->model();
    const int z = m.joints[std::size_t(*m.findJoint("box/root_joint"))].idxQ + 2;
    std::vector<double> out;
    for (std::size_t i = 0; i < r.trajectory->size(); ++i) {
      const int t = r.trajectory->transitions[i];
      if (t < 0) continue;
      const auto index = g.findTransition(r.trajectory->transitionNames[std::size_t(t)]);
      if (index && g.state(g.transition(*index).containingState).numberOfGrasps() > 0 &&
          r.trajectory->configurations[i][z] > 0.46)
        out.push_back(r.trajectory->times[i]);
    }
    return out;
  }
  static fs::path solved_;
  static bool solvedOk_;
};
fs::path ReplayTest::solved_;
bool ReplayTest::solvedOk_ = false;

auto* timelineOf(MainWindow& w) {
  return w.findChild<QSlider*>("timelineSlider");
}

TEST_F(ReplayTest, OpeningAProjectSelectsItsLatestRunInTheTimeline) {
  const auto w = openWindow();
  ASSERT_TRUE(w);
  auto* runs = w->findChild<QTableWidget*>("runsTable");
  ASSERT_NE(runs, nullptr);
  const auto selected = runs->selectionModel()->selectedRows();
  ASSERT_EQ(selected.size(), 1);
  EXPECT_EQ(runs->item(selected.front().row(), 0)->data(Qt::UserRole).toLongLong(), run().id);
  EXPECT_TRUE(w->findChild<QWidget*>("timelinePanel")->isEnabled());
  EXPECT_TRUE(w->showRunAt(0.0));
}

TEST_F(ReplayTest, TheCarriedBoxIsNotRedWhileEveryPairCheckSaysItTouchesTheFingers) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  const std::vector<double> carrying = carryingTimes(w);
  ASSERT_FALSE(carrying.empty()) << "the solution carries the box";
  // The middle of the carry.
  const double t = carrying[carrying.size() / 2];
  ASSERT_TRUE(w.showRunAt(t));
  settle();
  const afford::Model& model = w.scene()->model();
  for (afford::FrameIndex b : w.scene()->highlightedBodies())
    ADD_FAILURE() << model.frames[std::size_t(b)].name << " is drawn colliding at " << t << " s";

  // The same configuration with every active pair checked: the box and the gripper holding it
  // are in contact (what made them red) — the closed fingers touch the box's faces, so contacts
  // of depth 0 count here.
  afford::CollisionModel every(w.document()->model());
  afford::CollisionData cdata(every);
  afford::Data data(*w.document()->model());
  afford::render::CollidingPairsOptions touching;
  touching.touchTolerance = 0.0;
  const auto pairs =
      afford::render::collidingPairs(every, cdata, data, w.scene()->configuration(), touching);
  bool boxAndArm = false;
  for (const auto& p : pairs)
    boxAndArm = boxAndArm || (p.name1.rfind("box/", 0) == 0) != (p.name2.rfind("box/", 0) == 0);
  EXPECT_TRUE(boxAndArm) << "the carried box touches nothing: the test shows nothing";
}

TEST_F(ReplayTest, TheTimelineNamesTheStepsInPlainWords) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  auto* segment = w.findChild<QLabel*>("timelineSegment");
  ASSERT_NE(segment, nullptr);
  std::set<std::string> seen;
  auto* slider = timelineOf(w);
  for (int v = slider->minimum(); v <= slider->maximum(); v += 10) {
    slider->setValue(v);
    seen.insert(segment->text().toStdString());
    EXPECT_TRUE(segment->toolTip().startsWith("graph transition: "))
        << segment->toolTip().toStdString();
  }
  for (const char* step : {"approach box", "lift box", "place box on table top", "release box"})
    EXPECT_TRUE(seen.count(step)) << step;
  for (const std::string& s : seen) EXPECT_EQ(s.find(" | "), std::string::npos) << s;
  keepScreenshot(w.grab().toImage(), "06-timeline-steps.png");
}

TEST_F(ReplayTest, TheGraphPanelOutlinesTheStateOfTheTransitionBeingFollowed) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  ASSERT_TRUE(w.raisePanel("graph"));
  settle();
  auto* graph = w.findChild<afford::gui::GraphPanel*>("graphPanel");
  ASSERT_NE(graph, nullptr);
  graph->ensureLayout();
  const afford::Graph& g = *w.document()->graphProblem()->graph;
  const std::vector<double> carrying = carryingTimes(w);
  ASSERT_FALSE(carrying.empty());
  ASSERT_TRUE(w.showRunAt(carrying[carrying.size() / 2]));
  settle();
  // The state the followed motion lies in, one that holds the box.
  ASSERT_GE(graph->currentState(), 0);
  const auto followed = g.findTransition(
      w.findChild<afford::gui::TimelinePanel*>("timelinePanel")->currentTransition());
  ASSERT_TRUE(followed);
  EXPECT_EQ(graph->currentState(), g.transition(*followed).containingState);
  EXPECT_GT(g.state(graph->currentState()).numberOfGrasps(), 0);
}

TEST_F(ReplayTest, FollowingTheGripperKeepsItAtTheCentreOfTheView) {
  const auto window = openWindow();
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  auto* follow = w.findChild<QAction*>("actionFollowGripper");
  ASSERT_NE(follow, nullptr);
  follow->setChecked(true);
  const afford::Model& model = w.scene()->model();
  const afford::GripperAnnotation& gripper = model.grippers.front();
  const QSize size = w.viewport()->size();
  std::vector<afford::Vector3> targets;
  for (double fraction : {0.2, 0.5, 0.8}) {
    ASSERT_TRUE(w.showRunAt(fraction * run().trajectory->duration));
    settle();
    const afford::Data& data = w.scene()->data();
    const afford::Vector3 at =
        (data.oMf[std::size_t(model.frameIndex(gripper.link))] * gripper.position).t;
    const auto pixel = w.viewport()->pixelOf(at);
    ASSERT_TRUE(pixel);
    EXPECT_NEAR(pixel->x(), size.width() / 2.0, 1.0);
    EXPECT_NEAR(pixel->y(), size.height() / 2.0, 1.0);
    targets.push_back(w.viewport()->camera().target);
  }
  EXPECT_GT((targets[0] - targets[2]).norm(), 0.01) << "the camera did not move with the arm";
}

}  // namespace

namespace {

// The whole cell is in the picture when a project opens at the studio's size: every
// corner of the scene's bounds projects inside the view, and the border columns of the
// picture are background.
TEST_F(StudioTest, TheCameraFitsTheWholeCellWhenAProjectOpens) {
  for (const QSize size : {QSize(1280, 860)}) {
    const auto window = openWindow({}, size);
    ASSERT_TRUE(window);
    MainWindow& w = *window;
    // The bounds in the iso view's axes, as the fit frames them.
    const afford::Matrix3 axes = afford::render::viewAxes(afford::render::View::Iso);
    const afford::render::AxisAlignedBox box = w.scene()->bounds(axes);
    const QSize view = w.viewport()->size();
    for (int k = 0; k < 8; ++k) {
      const afford::Vector3 corner = axes * afford::Vector3(k & 1 ? box.max.x() : box.min.x(),
                                                            k & 2 ? box.max.y() : box.min.y(),
                                                            k & 4 ? box.max.z() : box.min.z());
      const auto p = w.viewport()->pixelOf(corner);
      ASSERT_TRUE(p);
      EXPECT_GE(p->x(), 0.0) << "window " << size.width() << "x" << size.height();
      EXPECT_LE(p->x(), view.width());
      EXPECT_GE(p->y(), 0.0);
      EXPECT_LE(p->y(), view.height());
    }
    const QImage frame = w.viewport()->grabFrame();
    const QRgb background = frame.pixel(0, 0);
    for (int y = 0; y < frame.height(); ++y) {
      ASSERT_EQ(frame.pixel(0, y), background) << "left edge cut at row " << y;
      ASSERT_EQ(frame.pixel(frame.width() - 1, y), background) << "right edge cut at row " << y;
    }
  }
}

}  // namespace
