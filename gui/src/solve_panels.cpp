#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "afford/editor/commands.hpp"
#include "afford/planning/outcome_explanation.hpp"
#include "afford/planning/parameters.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/planning/segment_labels.hpp"
#include "afford/planning/trajectory_sampling.hpp"
#include "afford/session/solve_and_store.hpp"
#include "afford/storage/replay.hpp"
#include "panels.hpp"

namespace afford::gui {

const PluginRegistry& studioPlugins(std::vector<std::string>* loadErrors) {
  static std::vector<std::string> errors;
  static PluginRegistry registry;
  static const bool loaded = (registry.loadDefault(&errors), true);
  (void)loaded;
  if (loadErrors) *loadErrors = errors;
  return registry;
}

// --- solve ---------------------------------------------------------------------------------

SolveWorker::SolveWorker(std::filesystem::path path, CellDescription cell, SolveSettings settings,
                         QObject* parent)
    : QThread(parent),
      path_(std::move(path)),
      cell_(std::move(cell)),
      settings_(std::move(settings)) {}

void SolveWorker::run() {
  try {
    // Exactly what `afford solve FILE` does, on a connection of this thread.
    constexpr int kAcmSamples = 2000;  // the CLI's default
    const auto problem = buildSolveProblem(cell_, kAcmSamples, kCollisionMatrixSeed);
    auto db = storage::ProjectDatabase::open(path_);
    lastReport_.start();
    const session::StoredSolve stored = session::solveAndStore(
        db, studioPlugins(), cell_, problem, settings_, &cancel, [this](const Progress& p) {
          if (lastReport_.elapsed() < 100) return;  // the GUI needs 10 updates a second at most
          lastReport_.restart();
          emit progress(p.iterations, p.nodes, p.leavesReached, p.elapsed);
        });
    storedRun = stored.run;
    status = stored.outcome.status;
    statistics = stored.outcome.statistics;
    planner = stored.outcome.winningPlanner;
  } catch (const std::exception& e) {
    error = QString::fromStdString(e.what());
  }
}

SolvePanel::SolvePanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  planner_ = new QComboBox;
  planner_->setObjectName("plannerChoice");
  form->addRow(tr("planner"), planner_);
  timeLimit_ = new QDoubleSpinBox;
  timeLimit_->setObjectName("timeLimit");
  timeLimit_->setRange(0.1, 3600);
  timeLimit_->setSuffix(" s");
  form->addRow(tr("time limit"), timeLimit_);
  seed_ = new QSpinBox;
  seed_->setObjectName("seed");
  seed_->setRange(0, 1 << 30);
  seed_->setToolTip(tr("The same seed and settings give the same run"));
  form->addRow(tr("seed"), seed_);
  threads_ = new QSpinBox;
  threads_->setObjectName("threads");
  threads_->setRange(1, 64);
  threads_->setToolTip(
      tr("Planners racing with seeds seed, seed + 1, ...; the first to solve wins"));
  form->addRow(tr("threads"), threads_);
  layout->addLayout(form);
  // The planner's declared parameters: what most solves leave at their defaults.
  advanced_ = new QToolButton;
  advanced_->setObjectName("advancedToggle");
  advanced_->setCheckable(true);
  advanced_->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  advanced_->setArrowType(Qt::RightArrow);
  advanced_->setAutoRaise(true);
  layout->addWidget(advanced_);
  parametersBox_ = new QWidget;
  parametersBox_->setObjectName("advancedParameters");
  parameters_ = new QFormLayout(parametersBox_);
  parameters_->setContentsMargins(12, 0, 0, 0);
  parametersBox_->setVisible(false);
  layout->addWidget(parametersBox_);
  connect(advanced_, &QToolButton::toggled, this, [this](bool open) {
    advanced_->setArrowType(open ? Qt::DownArrow : Qt::RightArrow);
    parametersBox_->setVisible(open);
  });
  auto* buttons = new QHBoxLayout;
  solveButton_ = new QPushButton(tr("Solve"));
  solveButton_->setObjectName("solveButton");
  solveButton_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
  solveButton_->setToolTip(tr("Solve the saved project and store the run (Ctrl+R)"));
  cancelButton_ = new QPushButton(tr("Cancel"));
  cancelButton_->setObjectName("cancelButton");
  cancelButton_->setEnabled(false);
  buttons->addWidget(solveButton_);
  buttons->addWidget(cancelButton_);
  layout->addLayout(buttons);
  progress_ = new QLabel;
  progress_->setObjectName("solveProgress");
  layout->addWidget(progress_);
  log_ = new QPlainTextEdit;
  log_->setObjectName("solveLog");
  log_->setReadOnly(true);
  layout->addWidget(log_, 1);
  connect(solveButton_, &QPushButton::clicked, this, &SolvePanel::solve);
  connect(cancelButton_, &QPushButton::clicked, this, &SolvePanel::cancel);
  connect(planner_, &QComboBox::currentTextChanged, this, [this] {
    if (updating_) return;
    rebuildParameters();
    storeSettings();
  });
  connect(timeLimit_, &QDoubleSpinBox::editingFinished, this, &SolvePanel::storeSettings);
  connect(seed_, &QSpinBox::editingFinished, this, &SolvePanel::storeSettings);
  connect(threads_, &QSpinBox::editingFinished, this, &SolvePanel::storeSettings);
  std::vector<std::string> errors;
  const PluginRegistry& registry = studioPlugins(&errors);
  for (const auto& e : errors)
    log_->appendPlainText(tr("plugin warning: ") + QString::fromStdString(e));
  for (const PluginInfo& p : registry.planners()) planner_->addItem(QString::fromStdString(p.name));
  setEnabled(false);
}

void SolvePanel::setDocument(StudioDocument* document) {
  document_ = document;
  setEnabled(document_ != nullptr);
  if (!document_) return;
  connect(document_, &StudioDocument::settingsChanged, this, [this] {
    if (!updating_) setDocument(document_);
  });
  const SolveSettings& s = document_->settings();
  updating_ = true;
  if (planner_->findText(QString::fromStdString(s.planner)) < 0)
    log_->appendPlainText(tr("The project's planner '%1' is not installed here.")
                              .arg(QString::fromStdString(s.planner)));
  else
    planner_->setCurrentText(QString::fromStdString(s.planner));
  timeLimit_->setValue(s.timeLimit);
  seed_->setValue(int(s.seed));
  threads_->setValue(s.threads);
  updating_ = false;
  rebuildParameters();
}

void SolvePanel::rebuildParameters() {
  assignments_.clear();
  while (parameters_->rowCount() > 0) parameters_->removeRow(0);
  const std::string planner = planner_->currentText().toStdString();
  if (planner.empty() || !document_) return;
  ParameterSet params = studioPlugins().createPlanner(planner)->parameters();
  // The project's assignments apply on top of the declared defaults (ignored when they do not
  // fit this planner: the form then shows the defaults).
  if (document_->settings().planner == planner)
    for (const std::string& a : document_->settings().plannerParameters) try {
        params.setFromAssignment(a);
      } catch (const std::exception& e) {
        log_->appendPlainText(QString::fromStdString(e.what()));
      }
  // One editor per declared parameter, by type (DESIGN §8.4): no per-planner code.
  for (const ParameterSpec& spec : params.specs()) {
    const ParameterValue value = params.get(spec.name);
    QWidget* editor = nullptr;
    std::function<std::string()> read;
    switch (spec.type) {
      case ParameterType::Bool: {
        auto* box = new QCheckBox;
        box->setChecked(std::get<bool>(value));
        connect(box, &QCheckBox::toggled, this, &SolvePanel::storeSettings);
        read = [box] { return std::string(box->isChecked() ? "true" : "false"); };
        editor = box;
        break;
      }
      case ParameterType::Int: {
        auto* box = new QSpinBox;
        box->setRange(int(std::max(spec.minimum, -2e9)), int(std::min(spec.maximum, 2e9)));
        box->setValue(int(std::get<std::int64_t>(value)));
        connect(box, &QSpinBox::editingFinished, this, &SolvePanel::storeSettings);
        read = [box] { return std::to_string(box->value()); };
        editor = box;
        break;
      }
      case ParameterType::Double: {
        auto* box = new QDoubleSpinBox;
        box->setDecimals(4);
        box->setRange(std::max(spec.minimum, -1e9), std::min(spec.maximum, 1e9));
        box->setValue(std::holds_alternative<double>(value)
                          ? std::get<double>(value)
                          : double(std::get<std::int64_t>(value)));
        connect(box, &QDoubleSpinBox::editingFinished, this, &SolvePanel::storeSettings);
        read = [box] { return formatParameterValue(box->value()); };
        editor = box;
        break;
      }
      case ParameterType::Choice: {
        auto* box = new QComboBox;
        for (const auto& c : spec.choices) box->addItem(QString::fromStdString(c));
        box->setCurrentText(QString::fromStdString(std::get<std::string>(value)));
        connect(box, &QComboBox::currentTextChanged, this, &SolvePanel::storeSettings);
        read = [box] { return box->currentText().toStdString(); };
        editor = box;
        break;
      }
      case ParameterType::Text: {
        auto* line = new QLineEdit(QString::fromStdString(std::get<std::string>(value)));
        connect(line, &QLineEdit::editingFinished, this, &SolvePanel::storeSettings);
        read = [line] { return line->text().toStdString(); };
        editor = line;
        break;
      }
    }
    editor->setObjectName(QString::fromStdString("param:" + spec.name));
    editor->setToolTip(QString::fromStdString(spec.help));
    const std::string name = spec.name;
    const std::string byDefault = formatParameterValue(spec.defaultValue);
    // Only values that differ from the default are stored, as `--param` would give them.
    assignments_.push_back([read, name, byDefault] {
      const std::string v = read();
      return v == byDefault ? std::string() : name + "=" + v;
    });
    parameters_->addRow(QString::fromStdString(spec.name), editor);
    if (QWidget* label = parameters_->labelForField(editor))
      label->setToolTip(QString::fromStdString(spec.help));
  }
  advanced_->setText(tr("Advanced: %n parameter(s) of %1", nullptr, parameters_->rowCount())
                         .arg(QString::fromStdString(planner)));
  advanced_->setEnabled(parameters_->rowCount() > 0);
}

void SolvePanel::storeSettings() {
  if (!document_ || updating_) return;
  SolveSettings s = document_->settings();
  s.planner = planner_->currentText().toStdString();
  s.timeLimit = timeLimit_->value();
  s.seed = std::uint64_t(seed_->value());
  s.threads = threads_->value();
  s.plannerParameters.clear();
  for (const auto& assignment : assignments_)
    if (std::string a = assignment(); !a.empty()) s.plannerParameters.push_back(a);
  if (s == document_->settings()) return;
  updating_ = true;
  try {
    document_->execute(editor::setSolveSettings(s));
  } catch (const std::exception& e) {
    if (onError) onError(e);
  }
  updating_ = false;
}

void SolvePanel::solve() {
  if (!document_ || worker_) return;
  if (document_->isModified()) {
    // A run belongs to the cell in the file: solve what is saved.
    const auto answer = QMessageBox::question(
        this, tr("Save before solving"),
        tr("The project has unsaved changes. A run is stored with the project file's cell, so "
           "the project is saved first."),
        QMessageBox::Save | QMessageBox::Cancel, QMessageBox::Save);
    if (answer != QMessageBox::Save) return;
    try {
      document_->save();
    } catch (const std::exception& e) {
      if (onError) onError(e);
      return;
    }
  }
  worker_ = new SolveWorker(document_->path(), document_->cell(), document_->settings(), this);
  connect(worker_, &SolveWorker::progress, this,
          [this](qint64 iterations, qulonglong nodes, qulonglong leaves, double elapsed) {
            progress_->setText(tr("%1 iterations, %2 nodes, %3 leaves, %4 s")
                                   .arg(iterations)
                                   .arg(nodes)
                                   .arg(leaves)
                                   .arg(elapsed, 0, 'f', 1));
          });
  connect(worker_, &QThread::finished, this, &SolvePanel::finished);
  solveButton_->setEnabled(false);
  cancelButton_->setEnabled(true);
  const SolveSettings& s = document_->settings();
  log_->appendPlainText(tr("Solving with %1 (seed %2, at most %3 s)...")
                            .arg(QString::fromStdString(s.planner))
                            .arg(s.seed)
                            .arg(s.timeLimit));
  progress_->setText(tr("building the problem..."));
  worker_->start();
}

void SolvePanel::cancel() {
  if (worker_) worker_->cancel = true;
}

void SolvePanel::finished() {
  SolveWorker* w = std::exchange(worker_, nullptr);
  w->deleteLater();
  solveButton_->setEnabled(true);
  cancelButton_->setEnabled(false);
  progress_->clear();
  if (!w->error.isEmpty() && !w->status) {
    log_->appendPlainText(tr("The solve failed: ") + w->error);
    if (document_) document_->notifyRunStored();  // a failed solve is stored as a failed run
    emit solveFinished(0, false);
    return;
  }
  const PlannerStatistics& st = w->statistics;
  const bool solved = *w->status == PlannerStatus::Solved;
  log_->appendPlainText(
      tr("Run %1: %2 in %3 s; %4 iterations, %5 nodes, %6 states reached, %7 leaves.")
          .arg(w->storedRun)
          .arg(toString(*w->status))
          .arg(st.time, 0, 'f', 3)
          .arg(st.iterations)
          .arg(st.nodes)
          .arg(st.statesReached)
          .arg(st.leaves));
  if (solved)
    log_->appendPlainText(tr("Path length %1 (optimized %2), duration %3 s.")
                              .arg(st.pathLength, 0, 'g', 4)
                              .arg(st.optimizedLength, 0, 'g', 4)
                              .arg(st.duration, 0, 'f', 2));
  for (const std::string& sentence : explainOutcome(*w->status, w->planner, st))
    log_->appendPlainText(QString::fromStdString(sentence));
  if (document_) document_->notifyRunStored();
  emit solveFinished(w->storedRun, solved);
}

// --- runs ----------------------------------------------------------------------------------

RunsPanel::RunsPanel(QWidget* parent) : QWidget(parent) {
  table_ = new QTableWidget(0, 7);
  table_->setObjectName("runsTable");
  table_->setHorizontalHeaderLabels({tr("run"), tr("status"), tr("planner"), tr("seed"),
                                     tr("started (UTC)"), tr("length"), tr("duration")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  compareButton_ = new QPushButton(tr("Compare the two selected runs"));
  compareButton_->setObjectName("compareRunsButton");
  compareButton_->setEnabled(false);
  comparison_ = new QTableWidget(0, 3);
  comparison_->setObjectName("runComparison");
  comparison_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  comparison_->verticalHeader()->hide();
  comparison_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  comparison_->hide();
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(table_);
  split->addWidget(comparison_);
  split->setStretchFactor(1, 2);
  layout->addWidget(split, 1);
  layout->addWidget(compareButton_);
  auto selectedIds = [this] {
    std::vector<storage::RunId> ids;
    for (const QModelIndex& row : table_->selectionModel()->selectedRows())
      ids.push_back(table_->item(row.row(), 0)->data(Qt::UserRole).toLongLong());
    std::sort(ids.begin(), ids.end());
    return ids;
  };
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this, selectedIds] {
    const auto ids = selectedIds();
    compareButton_->setEnabled(ids.size() == 2);
    if (ids.size() == 1) emit runPicked(ids.front());
  });
  connect(compareButton_, &QPushButton::clicked, this, [this, selectedIds] {
    const auto ids = selectedIds();
    if (ids.size() != 2) return;
    try {
      compare(ids[0], ids[1]);
    } catch (const std::exception& e) {
      if (onError) onError(e);
    }
  });
}

void RunsPanel::compare(storage::RunId a, storage::RunId b) {
  if (!document_) return;
  const storage::RunRecord ra = document_->loadRun(a), rb = document_->loadRun(b);
  comparison_->setRowCount(0);
  comparison_->setHorizontalHeaderLabels(
      {tr("quantity"), tr("run %1").arg(a), tr("run %1").arg(b)});
  auto row = [this](const QString& what, const QString& x, const QString& y) {
    const int r = comparison_->rowCount();
    comparison_->insertRow(r);
    comparison_->setItem(r, 0, new QTableWidgetItem(what));
    comparison_->setItem(r, 1, new QTableWidgetItem(x));
    comparison_->setItem(r, 2, new QTableWidgetItem(y));
    if (x != y)
      for (int c = 0; c < 3; ++c) {
        QFont f = comparison_->item(r, c)->font();
        f.setBold(true);
        comparison_->item(r, c)->setFont(f);
      }
  };
  auto text = [](const std::string& s) { return QString::fromStdString(s); };
  auto count = [](auto v) { return QString::number(qlonglong(v)); };
  auto real = [](double v, int decimals) { return QString::number(v, 'f', decimals); };
  const PlannerStatistics &sa = ra.statistics, &sb = rb.statistics;
  row(tr("status"), storage::toString(ra.status), storage::toString(rb.status));
  row(tr("planner"), text(ra.settings.planner), text(rb.settings.planner));
  row(tr("optimizer"), text(ra.settings.optimizer), text(rb.settings.optimizer));
  row(tr("seed"), count(ra.settings.seed), count(rb.settings.seed));
  row(tr("time (s)"), real(sa.time, 3), real(sb.time, 3));
  row(tr("iterations"), count(sa.iterations), count(sb.iterations));
  row(tr("nodes"), count(sa.nodes), count(sb.nodes));
  row(tr("connected components"), count(sa.connectedComponents), count(sb.connectedComponents));
  row(tr("states reached"), count(sa.statesReached), count(sb.statesReached));
  row(tr("leaves"), count(sa.leaves), count(sb.leaves));
  row(tr("path length"), real(sa.pathLength, 4), real(sb.pathLength, 4));
  row(tr("optimized length"), real(sa.optimizedLength, 4), real(sb.optimizedLength, 4));
  row(tr("duration (s)"), real(sa.duration, 3), real(sb.duration, 3));
  // The settings that differ besides the planner, optimizer and seed shown above.
  const SolveSettings &xa = ra.settings, &xb = rb.settings;
  auto list = [](const std::vector<std::string>& v) {
    QStringList out;
    for (const std::string& s : v) out << QString::fromStdString(s);
    return out.isEmpty() ? QStringLiteral("(defaults)") : out.join(' ');
  };
  if (xa.timeLimit != xb.timeLimit)
    row(tr("time limit (s)"), real(xa.timeLimit, 1), real(xb.timeLimit, 1));
  if (xa.maxIterations != xb.maxIterations)
    row(tr("iteration cap"), count(xa.maxIterations), count(xb.maxIterations));
  if (xa.threads != xb.threads) row(tr("threads"), count(xa.threads), count(xb.threads));
  if (xa.plannerParameters != xb.plannerParameters)
    row(tr("planner parameters"), list(xa.plannerParameters), list(xb.plannerParameters));
  if (xa.optimizerParameters != xb.optimizerParameters)
    row(tr("optimizer parameters"), list(xa.optimizerParameters), list(xb.optimizerParameters));
  comparison_->show();
}

void RunsPanel::setDocument(StudioDocument* document) {
  document_ = document;
  if (document_) connect(document_, &StudioDocument::runsChanged, this, &RunsPanel::refresh);
  refresh();
}

void RunsPanel::refresh() {
  const QSignalBlocker block(table_);
  table_->setRowCount(0);
  if (!document_) return;
  for (const storage::RunSummary& r : document_->runs()) {
    const int row = table_->rowCount();
    table_->insertRow(row);
    auto* id = new QTableWidgetItem(QString::number(r.id));
    id->setData(Qt::UserRole, qlonglong(r.id));
    table_->setItem(row, 0, id);
    table_->setItem(row, 1, new QTableWidgetItem(storage::toString(r.status)));
    table_->setItem(row, 2, new QTableWidgetItem(QString::fromStdString(r.planner)));
    table_->setItem(row, 3, new QTableWidgetItem(QString::number(r.seed)));
    table_->setItem(row, 4, new QTableWidgetItem(QString::fromStdString(r.startedAt)));
    const auto length =
        r.optimizedLength && *r.optimizedLength > 0 ? r.optimizedLength : r.pathLength;
    table_->setItem(row, 5, new QTableWidgetItem(length ? QString::number(*length, 'f', 3) : ""));
    table_->setItem(
        row, 6,
        new QTableWidgetItem(r.duration ? QString::number(*r.duration, 'f', 2) + " s" : ""));
  }
}

void RunsPanel::selectRun(storage::RunId id) {
  for (int row = 0; row < table_->rowCount(); ++row)
    if (table_->item(row, 0)->data(Qt::UserRole).toLongLong() == id) table_->selectRow(row);
}

// --- timeline ------------------------------------------------------------------------------

namespace {
constexpr int kSliderSteps = 1000;
}

TimelinePanel::TimelinePanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  play_ = new QPushButton(tr("Play"));
  play_->setObjectName("playButton");
  play_->setCheckable(true);
  play_->setShortcut(QKeySequence(Qt::Key_Space));
  speed_ = new QComboBox;
  speed_->setObjectName("playSpeed");
  for (const char* s : {"0.25x", "0.5x", "1x", "2x", "4x"}) speed_->addItem(s);
  speed_->setCurrentText("1x");
  slider_ = new QSlider(Qt::Horizontal);
  slider_->setObjectName("timelineSlider");
  slider_->setRange(0, kSliderSteps);
  time_ = new QLabel;
  time_->setObjectName("timelineTime");
  time_->setMinimumWidth(110);
  row->addWidget(play_);
  row->addWidget(speed_);
  row->addWidget(slider_, 1);
  row->addWidget(time_);
  layout->addLayout(row);
  segment_ = new QLabel;
  segment_->setObjectName("timelineSegment");
  layout->addWidget(segment_);
  events_ = new QListWidget;
  events_->setObjectName("gripperEvents");
  events_->setMaximumHeight(90);
  layout->addWidget(events_);
  timer_ = new QTimer(this);
  timer_->setInterval(33);
  connect(timer_, &QTimer::timeout, this, &TimelinePanel::step);
  connect(slider_, &QSlider::valueChanged, this,
          [this](int v) { seek(duration() * v / kSliderSteps); });
  connect(play_, &QPushButton::toggled, this, [this](bool on) {
    if (on) {
      if (current_ >= duration()) seek(0.0);
      playStart_ = current_;
      clock_.start();
      timer_->start();
    } else {
      timer_->stop();
    }
    play_->setText(on ? tr("Pause") : tr("Play"));
  });
  connect(events_, &QListWidget::itemActivated, this,
          [this](QListWidgetItem* item) { seek(item->data(Qt::UserRole).toDouble()); });
  clear();
}

void TimelinePanel::clear() {
  play_->setChecked(false);
  trajectory_.reset();
  samples_ = TrajectoryExport();
  steps_.clear();
  model_.reset();
  events_->clear();
  segment_->setText(tr("No run loaded: solve, or pick a solved run in the Runs panel."));
  time_->clear();
  setEnabled(false);
}

void TimelinePanel::setRun(std::shared_ptr<const Model> model, const storage::RunRecord& run,
                           const Graph* graph) {
  if (!run.trajectory)
    throw std::invalid_argument("run " + std::to_string(run.id) + " is " +
                                storage::toString(run.status) + " and has no trajectory to play");
  storage::expectSameCoordinates(*model, *run.trajectory);
  play_->setChecked(false);
  model_ = std::move(model);
  trajectory_ = *run.trajectory;
  samples_ = storage::trajectoryExportOf(run, std::string());
  steps_.clear();
  std::vector<std::string> eventNames(samples_.events.size());
  if (graph) {
    steps_ = sampleLabels(*graph, samples_);
    eventNames = eventSteps(*graph, samples_);
  }
  events_->clear();
  for (std::size_t k = 0; k < trajectory_->events.size(); ++k) {
    const storage::RunGripperEvent& e = trajectory_->events[k];
    const QString what =
        QString("%1 %2 on %3")
            .arg(e.kind == GripperEvent::Kind::Close ? tr("close") : tr("open"))
            .arg(QString::fromStdString(e.gripper), QString::fromStdString(e.handle));
    auto* item = new QListWidgetItem(k < eventNames.size() && !eventNames[k].empty()
                                         ? QString("%1 s  %2 (%3)")
                                               .arg(e.time, 0, 'f', 2)
                                               .arg(QString::fromStdString(eventNames[k]), what)
                                         : QString("%1 s  %2").arg(e.time, 0, 'f', 2).arg(what));
    item->setData(Qt::UserRole, e.time);
    events_->addItem(item);
  }
  setEnabled(true);
  seek(0.0);
}

void TimelinePanel::seek(double time) {
  if (!trajectory_) return;
  current_ = std::clamp(time, 0.0, trajectory_->duration);
  {
    const QSignalBlocker block(slider_);
    slider_->setValue(trajectory_->duration > 0
                          ? int(std::lround(kSliderSteps * current_ / trajectory_->duration))
                          : 0);
  }
  time_->setText(
      QString("%1 / %2 s").arg(current_, 0, 'f', 2).arg(trajectory_->duration, 0, 'f', 2));
  const std::string transition = storage::transitionAt(*trajectory_, current_);
  const QString graphName =
      transition.empty() ? tr("(unlabelled)") : QString::fromStdString(transition);
  const QString step = currentStep();
  // People read the step; the graph's name stays at hand for developers (tooltip).
  segment_->setText(step.isEmpty() ? tr("following: ") + graphName : step);
  segment_->setToolTip(tr("graph transition: ") + graphName);
  emit configurationAt(
      afford::configurationAt(*model_, trajectory_->times, trajectory_->configurations, current_));
}

QString TimelinePanel::currentStep() const {
  if (!trajectory_ || steps_.empty()) return {};
  return QString::fromStdString(steps_.at(sampleAt(samples_, current_)));
}

std::string TimelinePanel::currentTransition() const {
  return trajectory_ ? storage::transitionAt(*trajectory_, current_) : std::string();
}

void TimelinePanel::step() {
  const double speed = speed_->currentText().chopped(1).toDouble();
  const double t = playStart_ + speed * clock_.elapsed() / 1000.0;
  seek(t);
  if (t >= duration()) play_->setChecked(false);
}

}  // namespace afford::gui
