// The Graph panel: the constraint graph's DOT (graph/export.hpp) laid out by Graphviz's layout
// library (gvLayout with "dot"), positions read back and drawn in a QGraphicsView.
#include <graphviz/cgraph.h>
#include <graphviz/gvc.h>

#include <QGraphicsEllipseItem>
#include <QGraphicsPathItem>
#include <QGraphicsRectItem>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMouseEvent>
#include <QPainterPathStroker>
#include <QPushButton>
#include <QScrollBar>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "afford/editor/commands.hpp"
#include "afford/graph/export.hpp"
#include "afford/graph/factory.hpp"
#include "afford/graph/graph.hpp"
#include "panels.hpp"

namespace afford::gui {
namespace {

const QColor kState(250, 250, 252), kStateOn(255, 214, 120), kEdge(150, 150, 158),
    kCurrent(20, 90, 230);
// Point sizes of the names, whatever the zoom.
constexpr double kStateFont = 8.0, kTransitionFont = 7.0;
// Pixels kept free between two names on screen.
constexpr double kLabelGap = 2.0;

// Red when every try failed, through orange to green when every try added a node.
QColor successColour(const TransitionStatistics& t) {
  const double ratio = t.tries > 0 ? double(t.successes) / double(t.tries) : 0.0;
  const double hue = 120.0 * std::sqrt(std::clamp(ratio, 0.0, 1.0));  // 0 red .. 120 green
  return QColor::fromHsvF(float(hue / 360.0), 0.85f, 0.8f);
}

QString statisticsText(const TransitionStatistics& t) {
  if (t.tries == 0) return QObject::tr("not tried in the run shown");
  return QObject::tr("%1 tries: %2 projection, %3 continuity, %4 collision failures; %5 successes")
      .arg(t.tries)
      .arg(t.projectionFailures)
      .arg(t.continuityFailures)
      .arg(t.collisionFailures)
      .arg(t.successes);
}

// A name at a fixed size on screen, centred on its anchor, on a light background.
QGraphicsItem* fixedSizeLabel(QGraphicsScene& scene, const QString& text, double points,
                              const QPointF& at, const QColor& colour) {
  auto* background = new QGraphicsRectItem;
  background->setFlag(QGraphicsItem::ItemIgnoresTransformations);
  background->setPen(Qt::NoPen);
  background->setBrush(QColor(255, 255, 255, 190));
  auto* label = new QGraphicsSimpleTextItem(text, background);
  QFont f = label->font();
  f.setPointSizeF(points);
  label->setFont(f);
  label->setBrush(colour);
  const QRectF r = label->boundingRect();
  label->setPos(-r.width() / 2, -r.height() / 2);
  background->setRect(-r.width() / 2 - 2, -r.height() / 2, r.width() + 4, r.height());
  background->setPos(at);
  scene.addItem(background);
  return background;
}

// The view: wheel zoom about the mouse, drag to pan, a click (press and release without
// moving) reported with its position.
class GraphView : public QGraphicsView {
 public:
  explicit GraphView(QGraphicsScene* scene) : QGraphicsView(scene) {
    setTransformationAnchor(QGraphicsView::AnchorUnderMouse);
    setResizeAnchor(QGraphicsView::AnchorViewCenter);
  }
  std::function<void(double)> onWheel;
  std::function<void(QPoint)> onClick;

 protected:
  void wheelEvent(QWheelEvent* event) override {
    if (onWheel) onWheel(std::pow(1.0015, event->angleDelta().y()));
    event->accept();
  }
  void mousePressEvent(QMouseEvent* event) override {
    pressed_ = event->position().toPoint();
    QGraphicsView::mousePressEvent(event);
  }
  void mouseReleaseEvent(QMouseEvent* event) override {
    QGraphicsView::mouseReleaseEvent(event);
    if (event->button() == Qt::LeftButton &&
        (event->position().toPoint() - pressed_).manhattanLength() < 4 && onClick)
      onClick(pressed_);
  }

 private:
  QPoint pressed_;
};

// Graphviz keeps a context per layout; freed in every path (gvFreeLayout, agclose,
// gvFreeContext).
struct Layout {
  GVC_t* context = gvContext();
  Agraph_t* graph = nullptr;
  ~Layout() {
    if (graph) {
      gvFreeLayout(context, graph);
      agclose(graph);
    }
    gvFreeContext(context);
  }
};

}  // namespace

GraphPanel::GraphPanel(QWidget* parent) : QWidget(parent) {
  scene_ = new QGraphicsScene(this);
  auto* view = new GraphView(scene_);
  view_ = view;
  view_->setObjectName("graphView");
  view_->setRenderHint(QPainter::Antialiasing);
  view_->setDragMode(QGraphicsView::ScrollHandDrag);
  // Which names are whole in the view changes as it pans.
  connect(view_->horizontalScrollBar(), &QScrollBar::valueChanged, this,
          [this] { updateLabelVisibility(); });
  connect(view_->verticalScrollBar(), &QScrollBar::valueChanged, this,
          [this] { updateLabelVisibility(); });
  view->onWheel = [this](double factor) { zoomBy(factor); };
  view->onClick = [this](QPoint at) {
    const TransitionIndex t = transitionNear(at);
    if (t >= 0 && document_) selectTransition(document_->graphProblem()->graph->transition(t).name);
  };
  auto* zoomIn = new QPushButton(tr("+"));
  zoomIn->setObjectName("graphZoomIn");
  zoomIn->setToolTip(tr("Zoom in (or the mouse wheel)"));
  connect(zoomIn, &QPushButton::clicked, this, [this] { zoomBy(1.25); });
  auto* zoomOut = new QPushButton(tr("-"));
  zoomOut->setObjectName("graphZoomOut");
  zoomOut->setToolTip(tr("Zoom out (or the mouse wheel)"));
  connect(zoomOut, &QPushButton::clicked, this, [this] { zoomBy(0.8); });
  auto* fit = new QPushButton(tr("Fit"));
  fit->setObjectName("graphFit");
  fit->setToolTip(tr("The whole graph in the view"));
  connect(fit, &QPushButton::clicked, this, [this] { fitGraph(); });
  for (QPushButton* b : {zoomIn, zoomOut}) b->setMaximumWidth(32);
  auto* legend = new QLabel(
      tr("Drag to pan. Edges of the run shown: green = tries succeeded, red = failed; wider = "
         "more tries; thick = on the solution; blue = followed now. Click an edge for its "
         "numbers."));
  legend->setWordWrap(true);
  QFont small = legend->font();
  small.setPointSizeF(small.pointSizeF() * 0.85);
  legend->setFont(small);
  details_ = new QLabel;
  details_->setObjectName("transitionDetails");
  details_->setWordWrap(true);
  details_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  statistics_ = new QTableWidget(0, 6);
  statistics_->setObjectName("transitionStatistics");
  statistics_->setHorizontalHeaderLabels({tr("transition"), tr("tries"), tr("projection"),
                                          tr("continuity"), tr("collision"), tr("successes")});
  statistics_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  statistics_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  statistics_->setSortingEnabled(true);
  relayout_ = new QTimer(this);
  relayout_->setSingleShot(true);
  relayout_->setInterval(300);
  connect(relayout_, &QTimer::timeout, this, [this] {
    if (!isVisible()) return;  // showEvent lays it out
    try {
      ensureLayout();
    } catch (const std::exception& e) {
      scene_->clear();
      scene_->addSimpleText(tr("The constraint graph cannot be built: %1").arg(e.what()));
    }
  });
  // Weights: one row per transition or chain a planner selects (inner chain edges carry 1).
  weights_ = new QTableWidget(0, 3);
  weights_->setObjectName("graphWeights");
  weights_->setHorizontalHeaderLabels({tr("transition or chain"), tr("kind"), tr("weight")});
  weights_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  weights_->setToolTip(
      tr("How often a planner picks the transition among those leaving its state. Clear a "
         "weight to go back to the default."));
  connect(weights_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
    if (filling_ || item->column() != 2 || !document_) return;
    const std::string name = weights_->item(item->row(), 0)->text().toStdString();
    const QString text = item->text().trimmed();
    bool ok = true;
    const double value = text.toDouble(&ok);
    try {
      if (text.isEmpty())
        document_->execute(editor::setGraphWeight(name, std::nullopt));
      else if (!ok)
        throw std::invalid_argument("graph weight '" + text.toStdString() + "' of '" + name +
                                    "' is not a number");
      else
        document_->execute(editor::setGraphWeight(name, value));
    } catch (const std::exception& e) {
      // Back to the document's values, after this signal (the item is deleted then).
      QTimer::singleShot(0, this, [this] { fillTables(); });
      if (onError) onError(e);
    }
  });
  // Rules: edited in the table, applied as one set-rules command.
  rules_ = new QTableWidget(0, 3);
  rules_->setObjectName("graphRules");
  rules_->setHorizontalHeaderLabels({tr("grippers (regex)"), tr("handles (regex)"), tr("allow")});
  rules_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  auto* addRule = new QPushButton(tr("Add rule"));
  addRule->setObjectName("addRuleButton");
  connect(addRule, &QPushButton::clicked, this, [this] { appendRule(GraphRule()); });
  auto* removeRule = new QPushButton(tr("Remove rule"));
  removeRule->setObjectName("removeRuleButton");
  connect(removeRule, &QPushButton::clicked, this, [this] {
    if (rules_->currentRow() >= 0) rules_->removeRow(rules_->currentRow());
  });
  auto* applyRules = new QPushButton(tr("Apply rules"));
  applyRules->setObjectName("applyRulesButton");
  connect(applyRules, &QPushButton::clicked, this, [this] {
    if (!document_) return;
    std::vector<GraphRule> rules;
    for (int r = 0; r < rules_->rowCount(); ++r)
      rules.push_back({rules_->item(r, 0)->text().toStdString(),
                       rules_->item(r, 1)->text().toStdString(),
                       rules_->item(r, 2)->checkState() == Qt::Checked});
    try {
      document_->execute(editor::setGraphRules(std::move(rules)));
    } catch (const std::exception& e) {
      if (onError) onError(e);
    }
  });
  auto* rulesBox = new QWidget;
  auto* rulesLayout = new QVBoxLayout(rulesBox);
  rulesLayout->setContentsMargins(0, 0, 0, 0);
  rulesLayout->addWidget(rules_, 1);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(addRule);
  buttons->addWidget(removeRule);
  buttons->addStretch(1);
  buttons->addWidget(applyRules);
  rulesLayout->addLayout(buttons);
  tabs_ = new QTabWidget;
  auto* tabs = tabs_;
  tabs->setObjectName("graphTabs");
  tabs->addTab(statistics_, tr("Run statistics"));
  tabs->addTab(weights_, tr("Weights"));
  tabs->addTab(rulesBox, tr("Rules"));
  connect(statistics_, &QTableWidget::cellClicked, this, [this](int row, int) {
    if (QTableWidgetItem* item = statistics_->item(row, 0))
      selectTransition(item->text().toStdString());
  });
  auto* top = new QWidget;
  auto* topLayout = new QVBoxLayout(top);
  topLayout->setContentsMargins(0, 0, 0, 0);
  auto* tools = new QHBoxLayout;
  tools->addWidget(zoomIn);
  tools->addWidget(zoomOut);
  tools->addWidget(fit);
  tools->addWidget(legend, 1);
  topLayout->addLayout(tools);
  topLayout->addWidget(view_, 1);
  topLayout->addWidget(details_);
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(top);
  split->addWidget(tabs);
  split->setStretchFactor(0, 3);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(split);
}

void GraphPanel::setDocument(StudioDocument* document) {
  // Another document: nothing of the last one stays. The same one edited: the old picture
  // stays until the new layout replaces it.
  if (document != document_) {
    scene_->clear();
    stateItems_.clear();
    transitionItems_.clear();
    transitionLabels_.clear();
    statisticsOf_.clear();
    onPath_.clear();
    statistics_->setRowCount(0);
    details_->clear();
    highlighted_ = 0;
    currentState_ = currentTransition_ = selected_ = -1;
    fitted_ = true;
  }
  document_ = document;
  // Laid out when shown, and after edits only once they pause (300 ms): Graphviz takes
  // seconds for the larger graphs, and every model or task edit changes the graph.
  stale_ = document_ != nullptr;
  if (stale_) relayout_->start();
}

void GraphPanel::ensureLayout() {
  if (!stale_ || !document_) return;
  stale_ = false;
  fillTables();
  layout();
}

void GraphPanel::appendRule(const GraphRule& rule) {
  const int row = rules_->rowCount();
  rules_->insertRow(row);
  rules_->setItem(row, 0, new QTableWidgetItem(QString::fromStdString(rule.grippers)));
  rules_->setItem(row, 1, new QTableWidgetItem(QString::fromStdString(rule.handles)));
  auto* allow = new QTableWidgetItem(rule.allow ? tr("allow") : tr("forbid"));
  allow->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsUserCheckable);
  allow->setCheckState(rule.allow ? Qt::Checked : Qt::Unchecked);
  rules_->setItem(row, 2, allow);
}

void GraphPanel::fillTables() {
  if (!document_) return;
  filling_ = true;
  const CellDescription& cell = document_->cell();
  rules_->setRowCount(0);
  for (const GraphRule& rule : cell.graphRules) appendRule(rule);
  weights_->setRowCount(0);
  const Graph& graph = *document_->graphProblem()->graph;
  auto row = [&](const std::string& name, TransitionKind kind, double weight) {
    const int r = weights_->rowCount();
    weights_->insertRow(r);
    auto* n = new QTableWidgetItem(QString::fromStdString(name));
    n->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    weights_->setItem(r, 0, n);
    auto* k = new QTableWidgetItem(toString(kind));
    k->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    weights_->setItem(r, 1, k);
    auto* w = new QTableWidgetItem(QString::number(weight, 'g', 6));
    if (!cell.graphWeights.count(name))
      w->setForeground(palette().brush(QPalette::PlaceholderText));
    weights_->setItem(r, 2, w);
  };
  for (const WaypointChain& c : graph.chains()) row(c.name, c.kind, c.weight);
  for (const Transition& t : graph.transitions())
    if (t.chain < 0) row(t.name, t.kind, t.weight);
  weights_->resizeColumnToContents(1);
  filling_ = false;
}

void GraphPanel::layout() {
  const Graph& graph = *document_->graphProblem()->graph;
  scene_->clear();
  stateItems_.clear();
  transitionItems_.clear();
  transitionLabels_.clear();
  stateLabels_.clear();
  statisticsOf_.assign(graph.transitions().size(), {});
  onPath_.assign(graph.transitions().size(), 0);
  highlighted_ = 0;
  currentState_ = currentTransition_ = selected_ = -1;
  const std::string dot = toDot(graph);
  Layout gv;
  gv.graph = agmemread(dot.c_str());
  if (!gv.graph) throw std::runtime_error("Graphviz could not read the constraint graph's DOT");
  if (gvLayout(gv.context, gv.graph, "dot") != 0)
    throw std::runtime_error("Graphviz could not lay out the constraint graph");
  // Graphviz works in points with y up; the scene has y down.
  const double top = GD_bb(gv.graph).UR.y;
  auto point = [top](pointf p) { return QPointF(p.x, top - p.y); };
  stateItems_.assign(graph.states().size(), nullptr);
  transitionItems_.assign(graph.transitions().size(), {});
  std::map<std::string, TransitionIndex> byName;
  for (std::size_t t = 0; t < graph.transitions().size(); ++t)
    byName[graph.transitions()[t].name] = TransitionIndex(t);
  for (Agnode_t* n = agfstnode(gv.graph); n; n = agnxtnode(gv.graph, n)) {
    const std::string id = agnameof(n);  // "s<state index>"
    const int s = std::stoi(id.substr(1));
    const QPointF c = point(ND_coord(n));
    const double w = 72.0 * ND_width(n), h = 72.0 * ND_height(n);
    auto* box = scene_->addRect(c.x() - w / 2, c.y() - h / 2, w, h, QPen(kEdge), QBrush(kState));
    box->setToolTip(QString::fromStdString(graph.state(s).name));
    box->setZValue(1);
    QGraphicsItem* label = fixedSizeLabel(*scene_, QString::fromStdString(graph.state(s).name),
                                          kStateFont, c, QColor(20, 20, 30));
    label->setZValue(3);
    stateLabels_.push_back({label, graph.state(s).isWaypoint() ? 1 : 0});
    stateItems_.at(std::size_t(s)) = box;
    for (Agedge_t* e = agfstout(gv.graph, n); e; e = agnxtout(gv.graph, e)) {
      if (!ED_spl(e) || ED_spl(e)->size == 0) continue;
      const bezier& b = ED_spl(e)->list[0];
      QPainterPath path(point(b.list[0]));
      for (int k = 1; k + 2 < b.size; k += 3)
        path.cubicTo(point(b.list[k]), point(b.list[k + 1]), point(b.list[k + 2]));
      if (b.eflag) path.lineTo(point(b.ep));
      auto* item = scene_->addPath(path, QPen(kEdge, 1.0));
      // The DOT label is "<transition name>\nw=<weight>"; cgraph gives it back with the
      // two-character escape "\n", not a line break.
      const char* text = agget(e, const_cast<char*>("label"));
      std::string name = text ? text : "";
      name = name.substr(0, std::min(name.find("\\n"), name.find('\n')));
      item->setToolTip(QString::fromStdString(name));
      if (auto it = byName.find(name); it != byName.end()) {
        transitionItems_[std::size_t(it->second)].push_back(item);
        item->setData(0, it->second);
      }
      if (ED_label(e) && !name.empty()) {
        QGraphicsItem* l = fixedSizeLabel(*scene_, QString::fromStdString(name), kTransitionFont,
                                          point(ED_label(e)->pos), QColor(70, 70, 80));
        l->setZValue(2);
        transitionLabels_.push_back(l);
      }
    }
  }
  scene_->setSceneRect(QRectF(0, 0, GD_bb(gv.graph).UR.x, top).adjusted(-20, -20, 20, 20));
  applyStyles();
  fitGraph();
}

void GraphPanel::fitGraph() {
  fitted_ = true;
  if (scene_->items().isEmpty()) return;
  // The grasp states' names keep their size on screen, so the scale that fits the graph's
  // rectangle would leave the names of the outer states cut at the view's edges. Each of those
  // names is a scene point with a fixed half-extent in pixels; the scene rectangle's corners
  // are points of zero extent. The extent on screen at scale k, max(k·x + w) − min(k·x − w),
  // grows with k, so the largest k that fits both axes is found by bisection.
  struct Extent {
    QPointF at;
    QSizeF half;
  };
  std::vector<Extent> extents;
  const QRectF rect = scene_->sceneRect();
  for (const QPointF& corner : {rect.topLeft(), rect.bottomRight()})
    extents.push_back({corner, QSizeF(0, 0)});
  for (const auto& [label, rank] : stateLabels_)
    if (rank == 0) extents.push_back({label->pos(), label->boundingRect().size() / 2});
  const QSizeF room = QSizeF(view_->viewport()->size()) - QSizeF(4, 4);
  auto screenBox = [&](double k) {
    QRectF box;
    for (const Extent& e : extents) {
      const QRectF r(k * e.at.x() - e.half.width(), k * e.at.y() - e.half.height(),
                     2 * e.half.width(), 2 * e.half.height());
      box = box.isNull() ? r : box.united(r);
    }
    return box;
  };
  auto fits = [&](double k) {
    const QRectF box = screenBox(k);
    return box.width() <= room.width() && box.height() <= room.height();
  };
  double low = 1e-4, high = 8.0;
  if (!fits(low)) {
    high = low;  // names wider than the view: the smallest scale, the centre in view
  } else if (fits(high)) {
    low = high;
  } else {
    for (int i = 0; i < 60; ++i) {
      const double mid = std::sqrt(low * high);
      (fits(mid) ? low : high) = mid;
    }
  }
  // The view's scrollable area takes in the names too, or a view that shows all of its scene
  // would centre the graph's rectangle instead of what is drawn.
  const QRectF box = screenBox(low);
  view_->setSceneRect(QRectF(box.topLeft() / low, box.bottomRight() / low).united(rect));
  view_->setTransform(QTransform::fromScale(low, low));
  view_->centerOn(box.center() / low);
  updateLabelVisibility();
}

double GraphPanel::zoom() const {
  return view_->transform().m11();
}

void GraphPanel::zoomBy(double factor) {
  const double next = std::clamp(zoom() * factor, 0.05, 8.0);
  view_->scale(next / zoom(), next / zoom());
  fitted_ = false;
  updateLabelVisibility();
}

void GraphPanel::updateLabelVisibility() {
  // Names keep their size on screen, so at a small zoom they would cover each other: each is
  // shown only where it overlaps no name shown before it. Grasp states come first, then
  // waypoint states, then transitions; a hidden name is still the box's or edge's tooltip.
  // Grasp states' names are kept whole in view by the fit; the others are shown only whole,
  // never cut at the view's edge.
  std::vector<QRectF> shown;
  const QRectF viewport(QPointF(0, 0), QSizeF(view_->viewport()->size()));
  auto place = [&](QGraphicsItem* label, bool mayBeCut) {
    const QPointF centre = view_->mapFromScene(label->pos());
    const QRectF r = label->boundingRect().translated(centre);  // pixels: it ignores zoom
    const QRectF padded = r.adjusted(-kLabelGap, -kLabelGap, kLabelGap, kLabelGap);
    const bool free = (mayBeCut || viewport.contains(r)) &&
                      std::none_of(shown.begin(), shown.end(),
                                   [&](const QRectF& o) { return o.intersects(padded); });
    label->setVisible(free);
    if (free) shown.push_back(r);
  };
  for (const int rank : {0, 1})
    for (const auto& [label, labelRank] : stateLabels_)
      if (labelRank == rank) place(label, rank == 0);
  for (QGraphicsItem* l : transitionLabels_) place(l, false);
}

TransitionIndex GraphPanel::transitionNear(QPoint position) const {
  const QPointF at = view_->mapToScene(position);
  QPainterPathStroker stroker;
  stroker.setWidth(8.0 / std::max(1e-6, zoom()));  // 8 pixels wide whatever the zoom
  TransitionIndex best = -1;
  for (std::size_t t = 0; t < transitionItems_.size() && best < 0; ++t)
    for (QGraphicsItem* item : transitionItems_[t])
      if (stroker.createStroke(static_cast<QGraphicsPathItem*>(item)->path()).contains(at))
        best = TransitionIndex(t);
  return best;
}

void GraphPanel::applyStyles() {
  for (std::size_t s = 0; s < stateItems_.size(); ++s)
    if (auto* r = dynamic_cast<QGraphicsRectItem*>(stateItems_[s]))
      r->setPen(StateIndex(s) == currentState_ ? QPen(kCurrent, 4.0) : QPen(kEdge, 1.0));
  for (std::size_t t = 0; t < transitionItems_.size(); ++t) {
    const TransitionStatistics* st =
        t < statisticsOf_.size() && statisticsOf_[t].tries > 0 ? &statisticsOf_[t] : nullptr;
    QColor colour = st ? successColour(*st) : kEdge;
    double width = st ? 1.0 + std::log10(1.0 + double(st->tries)) : 1.0;
    if (t < onPath_.size() && onPath_[t]) width += 2.0;
    if (TransitionIndex(t) == currentTransition_) colour = kCurrent, width = std::max(width, 4.0);
    if (TransitionIndex(t) == selected_) width += 1.5;
    QPen pen(colour, width);
    if (TransitionIndex(t) == selected_) pen.setStyle(Qt::DashLine);
    for (QGraphicsItem* item : transitionItems_[t]) {
      auto* path = static_cast<QGraphicsPathItem*>(item);
      path->setPen(pen);
      path->setZValue(TransitionIndex(t) == currentTransition_ ? 1.5 : 0.0);
    }
  }
}

void GraphPanel::setCurrentTransition(const std::string& name) {
  // Not laid out yet (hidden panel, or a graph that does not build): nothing to outline; the
  // graph problem is only read once a layout made it.
  if (!document_ || stateItems_.empty()) return;
  const Graph& graph = *document_->graphProblem()->graph;
  const std::optional<TransitionIndex> t = name.empty() ? std::nullopt : graph.findTransition(name);
  const TransitionIndex next = t ? *t : -1;
  if (next == currentTransition_) return;
  currentTransition_ = next;
  currentState_ = t ? graph.transition(*t).containingState : -1;
  applyStyles();
}

bool GraphPanel::selectTransition(const std::string& name) {
  if (!document_) return false;
  ensureLayout();
  const Graph& graph = *document_->graphProblem()->graph;
  const std::optional<TransitionIndex> found = graph.findTransition(name);
  if (!found) return false;
  selected_ = *found;
  const Transition& t = graph.transition(*found);
  const TransitionStatistics none;
  const TransitionStatistics& st =
      std::size_t(*found) < statisticsOf_.size() ? statisticsOf_[std::size_t(*found)] : none;
  details_->setText(QString("<b>%1</b> (%2, %3 &rarr; %4): %5")
                        .arg(QString::fromStdString(t.name).toHtmlEscaped(), toString(t.kind),
                             QString::fromStdString(graph.state(t.from).name).toHtmlEscaped(),
                             QString::fromStdString(graph.state(t.to).name).toHtmlEscaped(),
                             statisticsText(st)));
  // Weights: a chain is weighted as a whole (the row of its name); level-set shortcuts and
  // loops by their own name.
  const std::string weighted = t.chain >= 0 ? graph.chain(t.chain).name : t.name;
  weights_->clearSelection();
  for (int r = 0; r < weights_->rowCount(); ++r)
    if (weights_->item(r, 0)->text().toStdString() == weighted) {
      weights_->selectRow(r);
      weights_->scrollToItem(weights_->item(r, 0));
    }
  // Rules: the rule deciding the grasp the transition makes or undoes.
  rules_->clearSelection();
  const ChainIndex chain = t.chain >= 0 ? t.chain : t.realizedBy;
  if (chain >= 0 && document_) {
    const GraspPair g = graph.chain(chain).grasp;
    const Model& m = graph.model();
    try {
      const int rule = RuleMatcher(document_->cell().graphRules)
                           .decidingRule(m.grippers.at(std::size_t(g.gripper)).name,
                                         m.handles.at(std::size_t(g.handle)).name);
      if (rule >= 0 && rule < rules_->rowCount()) rules_->selectRow(rule);
    } catch (const std::invalid_argument&) {
      // A rule with a bad pattern: the graph would not have built; nothing to select.
    }
  }
  applyStyles();
  return true;
}

std::string GraphPanel::selectedTransition() const {
  if (selected_ < 0 || !document_) return {};
  return document_->graphProblem()->graph->transition(selected_).name;
}

void GraphPanel::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  if (fitted_) fitGraph();
}

void GraphPanel::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  try {
    ensureLayout();
  } catch (const std::exception& e) {
    scene_->clear();
    scene_->addSimpleText(tr("The constraint graph cannot be built: %1").arg(e.what()));
  }
  if (fitted_) fitGraph();
}

void GraphPanel::showRun(const storage::RunRecord& run) {
  if (!document_) return;
  ensureLayout();
  const Graph& graph = *document_->graphProblem()->graph;
  for (auto* item : stateItems_)
    if (auto* r = dynamic_cast<QGraphicsRectItem*>(item)) r->setBrush(kState);
  statisticsOf_.assign(graph.transitions().size(), {});
  onPath_.assign(graph.transitions().size(), 0);
  for (const TransitionStatistics& st : run.statistics.transitions)
    if (const auto t = graph.findTransition(st.name)) statisticsOf_[std::size_t(*t)] = st;
  std::set<StateIndex> states;
  if (run.trajectory)
    for (const std::string& name : run.trajectory->transitionNames)
      if (const auto t = graph.findTransition(name)) {
        states.insert(graph.transition(*t).from);
        states.insert(graph.transition(*t).to);
        onPath_[std::size_t(*t)] = 1;
      }
  for (StateIndex s : states)
    if (auto* r = dynamic_cast<QGraphicsRectItem*>(stateItems_.at(std::size_t(s))))
      r->setBrush(kStateOn);
  highlighted_ = int(states.size());
  currentState_ = currentTransition_ = -1;
  applyStyles();
  statistics_->setSortingEnabled(false);
  statistics_->setRowCount(0);
  for (const TransitionStatistics& t : run.statistics.transitions) {
    if (t.tries == 0) continue;
    const int row = statistics_->rowCount();
    statistics_->insertRow(row);
    statistics_->setItem(row, 0, new QTableWidgetItem(QString::fromStdString(t.name)));
    const std::int64_t values[5] = {t.tries, t.projectionFailures, t.continuityFailures,
                                    t.collisionFailures, t.successes};
    for (int k = 0; k < 5; ++k) {
      auto* item = new QTableWidgetItem;
      item->setData(Qt::DisplayRole, qlonglong(values[k]));
      statistics_->setItem(row, k + 1, item);
    }
  }
  statistics_->setSortingEnabled(true);
}

}  // namespace afford::gui
