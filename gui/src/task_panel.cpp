// The Task panel: the initial and goal values of the joints the cell lists, the robots'
// named configurations (SRDF group_states) to apply as initial, goal or home, the collision
// margins, disabled pairs and preplacement distances (task_collision_box.cpp), and the task
// diagnostics.
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSplitter>
#include <QStyle>
#include <QTimer>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "afford/editor/commands.hpp"
#include "afford/planning/problem_builder.hpp"
#include "panels.hpp"

namespace afford::gui {
namespace {

QString number(double v) {
  return QString::number(v, 'g', 6);
}

}  // namespace

TaskPanel::TaskPanel(QWidget* parent) : QWidget(parent) {
  list_ = new QTreeWidget;
  list_->setObjectName("taskList");
  list_->setHeaderLabels({tr("joint"), tr("initial"), tr("goal")});
  list_->setRootIsDecorated(false);
  summary_ = new QLabel;
  summary_->setObjectName("diagnosticsSummary");
  summary_->setWordWrap(true);
  diagnosticsList_ = new QTreeWidget;
  diagnosticsList_->setObjectName("diagnosticsList");
  diagnosticsList_->setHeaderLabels({tr("diagnostic"), tr("message")});
  diagnosticsList_->setRootIsDecorated(false);
  diagnosticsList_->setWordWrap(true);
  detail_ = new QLabel;
  detail_->setObjectName("diagnosticDetail");
  detail_->setWordWrap(true);
  detail_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  connect(diagnosticsList_, &QTreeWidget::itemClicked, this, [this](QTreeWidgetItem* item) {
    detail_->setText(item->toolTip(0));
    emit subjectsActivated(item->data(0, Qt::UserRole).toStringList());
  });
  timer_ = new QTimer(this);
  timer_->setSingleShot(true);
  timer_->setInterval(300);
  connect(timer_, &QTimer::timeout, this, &TaskPanel::runDiagnostics);
  // Named configurations: a robot's SRDF group_state as where it starts, where it ends, or
  // both (home).
  namedState_ = new QComboBox;
  namedState_->setObjectName("namedStateChoice");
  namedState_->setToolTip(tr("A named configuration of the cell's SRDFs (group_state)"));
  namedRole_ = new QComboBox;
  namedRole_->setObjectName("namedStateRole");
  namedRole_->addItem(tr("as initial"), QString("initial"));
  namedRole_->addItem(tr("as goal"), QString("goal"));
  namedRole_->addItem(tr("as home (initial and goal)"), QString("home"));
  auto* apply = new QPushButton(tr("Apply"));
  apply->setObjectName("namedStateButton");
  connect(apply, &QPushButton::clicked, this, [this] {
    if (!document_ || namedState_->currentIndex() < 0) return;
    const QStringList key = namedState_->currentData().toStringList();  // prefix, state
    if (key.size() != 2) return;
    try {
      document_->execute(editor::setNamedState(
          key[0].toStdString(), key[1].toStdString(),
          editor::namedStateRoleFromString(namedRole_->currentData().toString().toStdString())));
    } catch (const std::exception& e) {
      if (onError) onError(e);
    }
  });
  auto* namedRow = new QWidget;
  auto* h = new QHBoxLayout(namedRow);
  h->setContentsMargins(0, 0, 0, 0);
  h->addWidget(new QLabel(tr("Named configuration")));
  h->addWidget(namedState_, 1);
  h->addWidget(namedRole_);
  h->addWidget(apply);
  auto* top = new QWidget;
  auto* topLayout = new QVBoxLayout(top);
  topLayout->setContentsMargins(0, 0, 0, 0);
  topLayout->addWidget(namedRow);
  topLayout->addWidget(list_, 1);
  collision_ = new TaskCollisionBox;
  collision_->onError = [this](const std::exception& e) {
    if (onError) onError(e);
  };
  topLayout->addWidget(collision_, 1);
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(top);
  auto* diagnosticsBox = new QWidget;
  auto* v = new QVBoxLayout(diagnosticsBox);
  v->setContentsMargins(0, 0, 0, 0);
  v->addWidget(summary_);
  v->addWidget(diagnosticsList_, 1);
  v->addWidget(detail_);
  split->addWidget(diagnosticsBox);
  split->setStretchFactor(1, 2);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(split);
}

void TaskPanel::setDocument(StudioDocument* document) {
  document_ = document;
  collision_->setDocument(document);
  diagnostics_.clear();
  diagnosedRevision_.reset();
  diagnosticsList_->setProperty("diagnosedRevision", QVariant());
  diagnosticsList_->clear();
  summary_->clear();
  refresh();
}

void TaskPanel::refreshNamedStates() {
  const QString current = namedState_->currentText();
  namedState_->clear();
  if (!document_ || !document_->model()) return;
  for (const GroupStateDescription& s : document_->model()->groupStates) {
    const std::size_t slash = s.name.find('/');
    if (slash == std::string::npos) continue;
    namedState_->addItem(QString::fromStdString(s.name),
                         QStringList{QString::fromStdString(s.name.substr(0, slash)),
                                     QString::fromStdString(s.name.substr(slash + 1))});
  }
  if (const int k = namedState_->findText(current); k >= 0) namedState_->setCurrentIndex(k);
}

void TaskPanel::refresh() {
  list_->clear();
  refreshNamedStates();
  collision_->refresh();
  if (!document_) return;
  const CellDescription& cell = document_->cell();
  auto text = [](const std::vector<double>& v) {
    QStringList parts;
    for (double x : v) parts << number(x);
    return parts.join(' ');
  };
  std::map<std::string, std::pair<QString, QString>> rows;
  for (const auto& [joint, values] : cell.initialJointValues) rows[joint].first = text(values);
  for (const auto& [joint, values] : cell.goalJointValues) rows[joint].second = text(values);
  for (const auto& [joint, texts] : rows)
    new QTreeWidgetItem(list_, {QString::fromStdString(joint), texts.first,
                                texts.second.isEmpty() ? tr("free") : texts.second});
  list_->header()->resizeSections(QHeaderView::ResizeToContents);
  if (!diagnosedRevision_ || document_->project().revision() != *diagnosedRevision_) {
    summary_->setText(tr("Checking the task..."));
    timer_->start();  // restarted by every edit: one run when they pause
  }
}

void TaskPanel::runDiagnostics() {
  timer_->stop();
  if (!document_) return;
  const CellDescription cell = document_->cell();
  const SolveSettings settings = document_->settings();
  DiagnosticOptions options;
  options.seed = settings.seed;
  diagnostics_.clear();
  try {
    // As `afford check` and Solve: the same problem (collision matrix of 2000 samples).
    diagnostics_ = diagnoseCell(
                       cell,
                       [&](const CellDescription& c) {
                         return buildSolveProblem(c, 2000, kCollisionMatrixSeed);
                       },
                       options)
                       .diagnostics;
  } catch (const std::exception& e) {
    diagnostics_.push_back({Severity::Error, "diagnostics-failed", e.what(), {}, ""});
  }
  diagnosedRevision_ = document_->project().revision();
  // For tests and accessibility tools: which revision the list describes.
  diagnosticsList_->setProperty("diagnosedRevision", qulonglong(*diagnosedRevision_));
  diagnosticsList_->clear();
  detail_->clear();
  int counts[3] = {0, 0, 0};
  for (const Diagnostic& d : diagnostics_) {
    ++counts[int(d.severity)];
    auto* item = new QTreeWidgetItem(
        diagnosticsList_, {QString::fromStdString(d.code), QString::fromStdString(d.message)});
    const QStyle::StandardPixmap icon =
        d.severity == Severity::Error     ? QStyle::SP_MessageBoxCritical
        : d.severity == Severity::Warning ? QStyle::SP_MessageBoxWarning
                                          : QStyle::SP_MessageBoxInformation;
    item->setIcon(0, style()->standardIcon(icon));
    QStringList subjects;
    for (const std::string& subject : d.subjects) subjects << QString::fromStdString(subject);
    item->setData(0, Qt::UserRole, subjects);
    item->setData(0, Qt::UserRole + 1, QString(toString(d.severity)));
    const QString tip =
        QString::fromStdString(d.message) +
        (d.fix.empty() ? QString() : "\n" + tr("Fix: ") + QString::fromStdString(d.fix));
    item->setToolTip(0, tip);
    item->setToolTip(1, tip);
  }
  diagnosticsList_->resizeColumnToContents(0);
  summary_->setText(diagnostics_.empty()
                        ? tr("No finding: the task is ready to solve.")
                        : tr("%1 error(s), %2 warning(s), %3 info — click one to see the "
                             "object concerned.")
                              .arg(counts[0])
                              .arg(counts[1])
                              .arg(counts[2]));
}

}  // namespace afford::gui
