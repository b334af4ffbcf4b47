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
#include <QPushButton>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <map>
#include <set>

#include "afford/editor/commands.hpp"
#include "afford/graph/export.hpp"
#include "afford/graph/graph.hpp"
#include "panels.hpp"

namespace afford::gui {
namespace {

const QColor kState(250, 250, 252), kStateOn(255, 214, 120), kEdge(120, 120, 130),
    kEdgeOn(220, 120, 20);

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
  view_ = new QGraphicsView(scene_);
  view_->setObjectName("graphView");
  view_->setRenderHint(QPainter::Antialiasing);
  view_->setDragMode(QGraphicsView::ScrollHandDrag);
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
  auto* tabs = new QTabWidget;
  tabs->setObjectName("graphTabs");
  tabs->addTab(statistics_, tr("Run statistics"));
  tabs->addTab(weights_, tr("Weights"));
  tabs->addTab(rulesBox, tr("Rules"));
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(view_);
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
    statistics_->setRowCount(0);
    highlighted_ = 0;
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
  highlighted_ = 0;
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
    auto* label = scene_->addSimpleText(QString::fromStdString(graph.state(s).name));
    QFont f = label->font();
    f.setPointSizeF(7);
    label->setFont(f);
    label->setPos(c -
                  QPointF(label->boundingRect().width() / 2, label->boundingRect().height() / 2));
    label->setZValue(2);
    stateItems_.at(std::size_t(s)) = box;
    for (Agedge_t* e = agfstout(gv.graph, n); e; e = agnxtout(gv.graph, e)) {
      if (!ED_spl(e) || ED_spl(e)->size == 0) continue;
      const bezier& b = ED_spl(e)->list[0];
      QPainterPath path(point(b.list[0]));
      for (int k = 1; k + 2 < b.size; k += 3)
        path.cubicTo(point(b.list[k]), point(b.list[k + 1]), point(b.list[k + 2]));
      if (b.eflag) path.lineTo(point(b.ep));
      auto* item = scene_->addPath(path, QPen(kEdge, 1.0));
      // The DOT label is "<transition name>\nw=<weight>".
      const char* text = agget(e, const_cast<char*>("label"));
      const std::string name =
          text ? std::string(text).substr(0, std::string(text).find('\n')) : "";
      item->setToolTip(QString::fromStdString(name));
      if (auto it = byName.find(name); it != byName.end())
        transitionItems_[std::size_t(it->second)].push_back(item);
    }
  }
  scene_->setSceneRect(scene_->itemsBoundingRect().adjusted(-10, -10, 10, 10));
  view_->fitInView(scene_->sceneRect(), Qt::KeepAspectRatio);
}

void GraphPanel::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  if (!scene_->items().isEmpty()) view_->fitInView(scene_->sceneRect(), Qt::KeepAspectRatio);
}

void GraphPanel::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  try {
    ensureLayout();
  } catch (const std::exception& e) {
    scene_->clear();
    scene_->addSimpleText(tr("The constraint graph cannot be built: %1").arg(e.what()));
  }
  if (!scene_->items().isEmpty()) view_->fitInView(scene_->sceneRect(), Qt::KeepAspectRatio);
}

void GraphPanel::showRun(const storage::RunRecord& run) {
  if (!document_) return;
  ensureLayout();
  const Graph& graph = *document_->graphProblem()->graph;
  for (auto* item : stateItems_)
    if (auto* r = dynamic_cast<QGraphicsRectItem*>(item)) r->setBrush(kState);
  for (auto& items : transitionItems_)
    for (auto* item : items) static_cast<QGraphicsPathItem*>(item)->setPen(QPen(kEdge, 1.0));
  std::set<StateIndex> states;
  if (run.trajectory)
    for (const std::string& name : run.trajectory->transitionNames)
      if (const auto t = graph.findTransition(name)) {
        states.insert(graph.transition(*t).from);
        states.insert(graph.transition(*t).to);
        for (auto* item : transitionItems_[std::size_t(*t)])
          static_cast<QGraphicsPathItem*>(item)->setPen(QPen(kEdgeOn, 2.5));
      }
  for (StateIndex s : states)
    if (auto* r = dynamic_cast<QGraphicsRectItem*>(stateItems_.at(std::size_t(s))))
      r->setBrush(kStateOn);
  highlighted_ = int(states.size());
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
