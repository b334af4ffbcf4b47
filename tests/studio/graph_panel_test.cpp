// The Graph panel at the size it has in the window: zoom, pan and fit; state names at a
// readable size whatever the zoom; a run's transitions coloured by their statistics; a click on
// an edge shows its numbers and selects it in the Weights and Rules tabs.
#include <QGraphicsPathItem>
#include <QGraphicsSimpleTextItem>
#include <QGraphicsView>
#include <QScrollBar>

#include "panels.hpp"
#include "studio_fixture.hpp"

namespace {

using afford::gui::GraphPanel;

class GraphPanelTest : public StudioTest {
 protected:
  GraphPanel* panelOf(MainWindow& w) {
    EXPECT_TRUE(w.raisePanel("graph"));
    settle();
    auto* panel = w.findChild<GraphPanel*>("graphPanel");
    if (panel) panel->ensureLayout();
    settle();
    return panel;
  }
  static QGraphicsView* viewOf(GraphPanel* panel) {
    return panel->findChild<QGraphicsView*>("graphView");
  }
};

// The on-screen height of the first state name, in pixels.
double nameHeightOnScreen(QGraphicsView* view) {
  for (QGraphicsItem* item : view->scene()->items())
    if (auto* text = dynamic_cast<QGraphicsSimpleTextItem*>(item); text && text->text() == "free") {
      const QTransform device = text->deviceTransform(view->viewportTransform());
      return device.mapRect(text->boundingRect()).height();
    }
  return 0.0;
}

TEST_F(GraphPanelTest, ZoomPanAndFitKeepStateNamesReadable) {
  const auto window = openWindow({}, QSize(1280, 960));
  ASSERT_TRUE(window);
  GraphPanel* panel = panelOf(*window);
  ASSERT_NE(panel, nullptr);
  QGraphicsView* view = viewOf(panel);
  const double fitted = panel->zoom();
  const double height = nameHeightOnScreen(view);
  EXPECT_GT(height, 8.0) << "the state name is not readable at the fitted zoom";
  keepScreenshot(window->grab().toImage(), "07-graph-panel-1280x960.png");

  panel->findChild<QPushButton*>("graphZoomIn")->click();
  EXPECT_NEAR(panel->zoom(), 1.25 * fitted, 1e-9);
  // The wheel zooms too (about the mouse).
  QWheelEvent wheel(QPointF(view->viewport()->width() / 2.0, view->viewport()->height() / 2.0),
                    view->viewport()->mapToGlobal(QPoint(0, 0)), QPoint(), QPoint(0, 240),
                    Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(view->viewport(), &wheel);
  EXPECT_GT(panel->zoom(), 1.25 * fitted * 1.3);
  // Names keep their size on screen whatever the zoom.
  EXPECT_NEAR(nameHeightOnScreen(view), height, 0.5);
  // Zoomed in, the view pans (its scroll bars move the scene).
  QScrollBar* bar = view->horizontalScrollBar();
  ASSERT_GT(bar->maximum(), bar->minimum());
  const int before = bar->value();
  bar->setValue(bar->minimum() == before ? bar->maximum() : bar->minimum());
  EXPECT_NE(bar->value(), before);
  panel->findChild<QPushButton*>("graphFit")->click();
  EXPECT_NEAR(panel->zoom(), fitted, 1e-6 * fitted);
}

// The on-screen rectangles of the names (their backgrounds), by text: those shown, or with
// `hiddenToo` every name, shown or not.
std::vector<std::pair<QString, QRectF>> shownNames(QGraphicsView* view, bool hiddenToo = false) {
  std::vector<std::pair<QString, QRectF>> out;
  for (QGraphicsItem* item : view->scene()->items())
    if (auto* text = dynamic_cast<QGraphicsSimpleTextItem*>(item);
        text && text->parentItem() &&
        (hiddenToo || (text->isVisible() && text->parentItem()->isVisible()))) {
      QGraphicsItem* background = text->parentItem();
      const QTransform device = background->deviceTransform(view->viewportTransform());
      out.emplace_back(text->text(), device.mapRect(background->boundingRect()));
    }
  return out;
}

void expectNoOverlap(const std::vector<std::pair<QString, QRectF>>& names) {
  for (std::size_t a = 0; a < names.size(); ++a)
    for (std::size_t b = a + 1; b < names.size(); ++b)
      EXPECT_FALSE(names[a].second.intersects(names[b].second))
          << names[a].first.toStdString() << " overlaps " << names[b].first.toStdString();
}

TEST_F(GraphPanelTest, NamesShownAtTheFittedZoomDoNotOverlapAndEveryGraspStateIsNamed) {
  const auto window = openWindow({}, QSize(1280, 960));
  ASSERT_TRUE(window);
  GraphPanel* panel = panelOf(*window);
  ASSERT_NE(panel, nullptr);
  QGraphicsView* view = viewOf(panel);
  const afford::Graph& g = *window->document()->graphProblem()->graph;
  const auto fitted = shownNames(view);
  expectNoOverlap(fitted);
  std::set<QString> names;
  for (const auto& [text, rect] : fitted) names.insert(text);
  int graspStates = 0;
  for (const afford::State& s : g.states())
    if (!s.isWaypoint()) {
      ++graspStates;
      EXPECT_TRUE(names.count(QString::fromStdString(s.name))) << s.name << " is not named";
    }
  EXPECT_GT(graspStates, 1);
  // ... and every name shown is whole inside the view, not cut at its edges.
  const QRectF viewport(QPointF(0, 0), QSizeF(view->viewport()->size()));
  for (const auto& [text, rect] : fitted)
    EXPECT_TRUE(viewport.contains(rect))
        << text.toStdString() << " at " << rect.x() << "," << rect.y() << " " << rect.width() << "x"
        << rect.height() << " leaves the " << viewport.width() << "x" << viewport.height()
        << " view";
  // Zoomed in, the view shows less of the graph but in more detail: every grasp state's name
  // still whole in the view is still shown, names hidden for lack of room appear, and none
  // overlap. (A transition's name may give its place to one that came into the view.)
  for (int k = 0; k < 4; ++k) panel->findChild<QPushButton*>("graphZoomIn")->click();
  settle();
  const auto zoomed = shownNames(view);
  std::set<QString> shownZoomed, fittedNames;
  for (const auto& [text, rect] : zoomed) shownZoomed.insert(text);
  for (const auto& [text, rect] : fitted) fittedNames.insert(text);
  int appeared = 0;
  for (const auto& [text, rect] : shownNames(view, true)) {
    if (!viewport.contains(rect)) continue;
    if (fittedNames.count(text)) {
      const auto state = g.findState(text.toStdString());
      if (state && !g.state(*state).isWaypoint()) {
        EXPECT_TRUE(shownZoomed.count(text)) << text.toStdString() << " was hidden by zooming in";
      }
    } else {
      appeared += static_cast<int>(shownZoomed.count(text));
    }
  }
  EXPECT_GT(appeared, 0) << "zooming in showed no name that the fitted zoom had no room for";
  expectNoOverlap(zoomed);
}

TEST_F(GraphPanelTest, AClickOnATransitionShowsItsStatisticsAndSelectsItsWeightAndRule) {
  const auto window = openWindow({}, QSize(1280, 960));
  ASSERT_TRUE(window);
  MainWindow& w = *window;
  // A rule that decides the grasps of box/top, to be found again from the edge.
  w.document()->execute(afford::editor::setGraphRules(
      {{"arm/gripper", "box/side.*", true}, {"arm/.*", "box/top", true}}));
  ASSERT_TRUE(solveIn(w));
  GraphPanel* panel = panelOf(w);
  ASSERT_NE(panel, nullptr);
  QGraphicsView* view = viewOf(panel);
  const afford::Graph& g = *w.document()->graphProblem()->graph;

  // The first edge of the grasp chain of box/top, clicked at its middle.
  const auto chain = g.findChain("arm/gripper > box/top | f");
  ASSERT_TRUE(chain);
  const std::string edge = g.transition(g.chain(*chain).edges.front()).name;
  QGraphicsPathItem* item = nullptr;
  for (QGraphicsItem* i : view->scene()->items())
    if (auto* p = dynamic_cast<QGraphicsPathItem*>(i); p && p->toolTip().toStdString() == edge)
      item = p;
  ASSERT_NE(item, nullptr) << edge;
  // Tried by the run: coloured by its statistics, not grey.
  EXPECT_NE(item->pen().color(), QColor(150, 150, 158));
  view->centerOn(item->path().pointAtPercent(0.5));
  const QPoint at = view->mapFromScene(item->path().pointAtPercent(0.5));
  for (const QEvent::Type type : {QEvent::MouseButtonPress, QEvent::MouseButtonRelease}) {
    QMouseEvent click(type, QPointF(at), view->viewport()->mapToGlobal(QPointF(at)), Qt::LeftButton,
                      type == QEvent::MouseButtonPress ? Qt::LeftButton : Qt::NoButton,
                      Qt::NoModifier);
    QApplication::sendEvent(view->viewport(), &click);
  }
  settle();
  EXPECT_EQ(panel->selectedTransition(), edge);
  const QString details = panel->findChild<QLabel*>("transitionDetails")->text();
  EXPECT_TRUE(details.contains("tries")) << details.toStdString();
  EXPECT_TRUE(details.contains("successes")) << details.toStdString();

  auto* weights = panel->findChild<QTableWidget*>("graphWeights");
  const auto rows = weights->selectionModel()->selectedRows();
  ASSERT_EQ(rows.size(), 1);
  EXPECT_EQ(weights->item(rows.front().row(), 0)->text().toStdString(), g.chain(*chain).name);
  auto* rules = panel->findChild<QTableWidget*>("graphRules");
  const auto ruleRows = rules->selectionModel()->selectedRows();
  ASSERT_EQ(ruleRows.size(), 1);
  EXPECT_EQ(ruleRows.front().row(), 1);
}

}  // namespace
