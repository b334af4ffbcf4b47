// The Task panel: the initial and goal values of the joints the cell lists, the robots'
// named configurations (SRDF group_states) to apply as initial, goal or home, the speed
// scaling of the time parametrization, the collision margins, disabled pairs and preplacement
// distances (task_collision_box.cpp), and the task diagnostics.
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSplitter>
#include <QStyle>
#include <QTimer>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <stdexcept>

#include "afford/editor/commands.hpp"
#include "afford/planning/problem_builder.hpp"
#include "panels.hpp"

namespace afford::gui {
namespace {

QString number(double v) {
  return QString::number(v, 'g', 6);
}

QString numbers(const std::vector<double>& values) {
  QStringList parts;
  for (double x : values) parts << number(x);
  return parts.join(' ');
}

}  // namespace

TaskPanel::TaskPanel(QWidget* parent) : QWidget(parent) {
  list_ = new QTreeWidget;
  list_->setObjectName("taskList");
  list_->setHeaderLabels({tr("joint"), tr("initial"), tr("goal"), tr("limits")});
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
  // Speed scaling: the fraction of the joints' velocity and acceleration limits a solution
  // is timed with.
  const auto scalingBox = [](const char* name, const QString& tip) {
    auto* box = new QDoubleSpinBox;
    box->setObjectName(name);
    box->setRange(0.001, 1.0);
    box->setSingleStep(0.05);
    box->setDecimals(3);
    box->setValue(1.0);
    box->setToolTip(tip);
    return box;
  };
  velocityScaling_ = scalingBox("velocityScaling", tr("Fraction of every joint's velocity limit "
                                                      "the trajectory may use"));
  accelerationScaling_ = scalingBox(
      "accelerationScaling", tr("Fraction of every joint's acceleration limit the trajectory "
                                "may use"));
  auto* applyScaling = new QPushButton(tr("Apply"));
  applyScaling->setObjectName("speedScalingButton");
  connect(applyScaling, &QPushButton::clicked, this, [this] {
    if (!document_) return;
    try {
      document_->execute(
          editor::setSpeedScaling(velocityScaling_->value(), accelerationScaling_->value()));
    } catch (const std::exception& e) {
      if (onError) onError(e);
    }
  });
  auto* scalingRow = new QWidget;
  auto* sh = new QHBoxLayout(scalingRow);
  sh->setContentsMargins(0, 0, 0, 0);
  sh->addWidget(new QLabel(tr("Speed scaling: velocity")));
  sh->addWidget(velocityScaling_);
  sh->addWidget(new QLabel(tr("acceleration")));
  sh->addWidget(accelerationScaling_);
  sh->addWidget(applyScaling);
  sh->addStretch(1);
  // Joint limits: the task's override of one joint (HPP's setJointBounds), or a free root's
  // translation bounds.
  limitJoint_ = new QComboBox;
  limitJoint_->setObjectName("limitJoint");
  limitJoint_->setToolTip(tr("The joint whose limits the task overrides"));
  connect(limitJoint_, &QComboBox::currentTextChanged, this, &TaskPanel::showLimitsOf);
  const char* limitNames[4] = {"limitLower", "limitUpper", "limitVelocity", "limitAcceleration"};
  const QString limitTips[4] = {
      tr("Lower bound (a free root: x y [z]); empty: the URDF's"),
      tr("Upper bound (a free root: x y [z]); empty: the URDF's"),
      tr("Velocity limit: one value, or one per velocity coordinate; empty: the URDF's"),
      tr("Acceleration limit: one value, or one per velocity coordinate; empty: none")};
  for (int k = 0; k < 4; ++k) {
    limitFields_[k] = new QLineEdit;
    limitFields_[k]->setObjectName(limitNames[k]);
    limitFields_[k]->setToolTip(limitTips[k]);
  }
  auto* setLimits = new QPushButton(tr("Set"));
  setLimits->setObjectName("setLimitsButton");
  connect(setLimits, &QPushButton::clicked, this, [this] {
    if (!document_ || limitJoint_->currentText().isEmpty()) return;
    try {
      std::vector<double> values[4];
      for (int k = 0; k < 4; ++k)
        for (const QString& word : limitFields_[k]->text().split(' ', Qt::SkipEmptyParts)) {
          bool ok = false;
          values[k].push_back(word.toDouble(&ok));
          if (!ok)
            throw std::invalid_argument("joint limits: '" + word.toStdString() +
                                        "' is not a number");
        }
      document_->execute(editor::setJointLimits(
          {limitJoint_->currentText().toStdString(), values[0], values[1], values[2], values[3]}));
    } catch (const std::exception& e) {
      if (onError) onError(e);
    }
  });
  auto* clearLimits = new QPushButton(tr("Clear"));
  clearLimits->setObjectName("clearLimitsButton");
  connect(clearLimits, &QPushButton::clicked, this, [this] {
    if (!document_ || limitJoint_->currentText().isEmpty()) return;
    try {
      document_->execute(editor::clearJointLimits(limitJoint_->currentText().toStdString()));
    } catch (const std::exception& e) {
      if (onError) onError(e);
    }
  });
  auto* limitRow = new QWidget;
  auto* lh = new QHBoxLayout(limitRow);
  lh->setContentsMargins(0, 0, 0, 0);
  lh->addWidget(new QLabel(tr("Limits of")));
  lh->addWidget(limitJoint_, 1);
  const QString limitLabels[4] = {tr("lower"), tr("upper"), tr("velocity"), tr("acceleration")};
  for (int k = 0; k < 4; ++k) {
    lh->addWidget(new QLabel(limitLabels[k]));
    lh->addWidget(limitFields_[k]);
  }
  lh->addWidget(setLimits);
  lh->addWidget(clearLimits);
  auto* top = new QWidget;
  auto* topLayout = new QVBoxLayout(top);
  topLayout->setContentsMargins(0, 0, 0, 0);
  topLayout->addWidget(namedRow);
  topLayout->addWidget(scalingRow);
  topLayout->addWidget(limitRow);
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

void TaskPanel::refreshLimitJoints() {
  const QString current = limitJoint_->currentText();
  const QSignalBlocker quiet(limitJoint_);
  limitJoint_->clear();
  if (!document_ || !document_->model()) return;
  for (const Joint& j : document_->model()->joints)
    if (j.nq > 0) limitJoint_->addItem(QString::fromStdString(j.name));
  if (const int k = limitJoint_->findText(current); k >= 0) limitJoint_->setCurrentIndex(k);
}

void TaskPanel::showLimitsOf(const QString& joint) {
  for (QLineEdit* field : limitFields_) field->clear();
  if (!document_) return;
  const CellDescription& cell = document_->cell();
  const std::string name = joint.toStdString();
  for (const CellPart& part : cell.parts)
    if (part.rootJoint != JointType::Fixed && name == part.prefix + "/root_joint" &&
        part.rootLower.allFinite() && part.rootUpper.allFinite()) {
      const int n = part.rootJoint == JointType::Planar ? 2 : 3;
      limitFields_[0]->setText(numbers({part.rootLower.data(), part.rootLower.data() + n}));
      limitFields_[1]->setText(numbers({part.rootUpper.data(), part.rootUpper.data() + n}));
    }
  for (const JointLimitOverride& l : cell.task.jointLimits)
    if (l.joint == name) {
      const std::vector<double>* given[4] = {&l.lower, &l.upper, &l.velocity, &l.acceleration};
      for (int k = 0; k < 4; ++k)
        if (!given[k]->empty()) limitFields_[k]->setText(numbers(*given[k]));
    }
}

void TaskPanel::refresh() {
  list_->clear();
  refreshNamedStates();
  refreshLimitJoints();
  showLimitsOf(limitJoint_->currentText());
  collision_->refresh();
  if (!document_) return;
  const CellDescription& cell = document_->cell();
  velocityScaling_->setValue(cell.task.velocityScaling);
  accelerationScaling_->setValue(cell.task.accelerationScaling);
  const auto text = numbers;
  struct Row {
    QString initial, goal, limits;
  };
  std::map<std::string, Row> rows;
  for (const auto& [joint, values] : cell.initialJointValues) rows[joint].initial = text(values);
  for (const auto& [joint, values] : cell.goalJointValues) rows[joint].goal = text(values);
  for (const CellPart& part : cell.parts)
    if (part.rootJoint != JointType::Fixed && part.rootLower.allFinite() &&
        part.rootUpper.allFinite()) {
      const int n = part.rootJoint == JointType::Planar ? 2 : 3;
      rows[part.prefix + "/root_joint"].limits =
          tr("bounds [%1] to [%2]")
              .arg(text({part.rootLower.data(), part.rootLower.data() + n}))
              .arg(text({part.rootUpper.data(), part.rootUpper.data() + n}));
    }
  for (const JointLimitOverride& l : cell.task.jointLimits) {
    QStringList limits;
    if (!l.lower.empty()) limits << tr("bounds [%1] to [%2]").arg(text(l.lower)).arg(text(l.upper));
    if (!l.velocity.empty()) limits << tr("velocity %1").arg(text(l.velocity));
    if (!l.acceleration.empty()) limits << tr("acceleration %1").arg(text(l.acceleration));
    QString& shown = rows[l.joint].limits;  // a free root's bounds come first
    if (!shown.isEmpty()) limits.prepend(shown);
    shown = limits.join(", ");
  }
  for (const auto& [joint, row] : rows)
    new QTreeWidgetItem(list_, {QString::fromStdString(joint), row.initial,
                                row.goal.isEmpty() ? tr("free") : row.goal,
                                row.limits.isEmpty() ? tr("URDF") : row.limits});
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
