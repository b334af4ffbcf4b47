#include "afford/gui/studio_document.hpp"

#include <cmath>
#include <stdexcept>

#include "afford/io/urdf.hpp"
#include "afford/storage/solve_run.hpp"

namespace afford::gui {

// --- edits ---------------------------------------------------------------------------------

SetJointValues::SetJointValues(const CellDescription& cell, Target target, std::string joint,
                               std::vector<double> after)
    : target_(target), joint_(std::move(joint)), after_(std::move(after)) {
  const auto& values = target_ == Target::Initial ? cell.initialJointValues : cell.goalJointValues;
  if (auto it = values.find(joint_); it != values.end()) before_ = it->second;
}

QString SetJointValues::text() const {
  return (target_ == Target::Initial ? QStringLiteral("initial value of ")
                                     : QStringLiteral("goal of ")) +
         QString::fromStdString(joint_);
}

ChangeKind SetJointValues::change() const {
  return target_ == Target::Initial ? ChangeKind::InitialConfiguration : ChangeKind::Goal;
}

void SetJointValues::redo(CellDescription& cell, SolveSettings&) const {
  auto& values = target_ == Target::Initial ? cell.initialJointValues : cell.goalJointValues;
  values[joint_] = after_;
}

void SetJointValues::undo(CellDescription& cell, SolveSettings&) const {
  auto& values = target_ == Target::Initial ? cell.initialJointValues : cell.goalJointValues;
  if (before_)
    values[joint_] = *before_;
  else
    values.erase(joint_);
}

bool SetJointValues::mergeWith(const DocumentEdit& next) {
  const auto* same = dynamic_cast<const SetJointValues*>(&next);
  if (!same || same->target_ != target_ || same->joint_ != joint_) return false;
  after_ = same->after_;
  return true;
}

namespace {
CellPart& partNamed(CellDescription& cell, const std::string& prefix) {
  for (CellPart& p : cell.parts)
    if (p.prefix == prefix) return p;
  throw std::invalid_argument("the cell has no model '" + prefix + "'");
}
template <class Annotation>
bool replaceNamed(std::vector<Annotation>& list, const Annotation& a) {
  for (Annotation& x : list)
    if (x.name == a.name) {
      x = a;
      return true;
    }
  return false;
}
}  // namespace

SetAnnotation::SetAnnotation(const CellDescription& cell, const std::string& part,
                             HandleAnnotation after)
    : part_(part), name_(after.name) {
  before_ = annotationsOf(partNamed(const_cast<CellDescription&>(cell), part));
  after_ = before_;
  if (!replaceNamed(after_.handles, after))
    throw std::invalid_argument("model '" + part + "' has no handle '" + after.name + "'");
}

SetAnnotation::SetAnnotation(const CellDescription& cell, const std::string& part,
                             GripperAnnotation after)
    : part_(part), name_(after.name) {
  before_ = annotationsOf(partNamed(const_cast<CellDescription&>(cell), part));
  after_ = before_;
  if (!replaceNamed(after_.grippers, after))
    throw std::invalid_argument("model '" + part + "' has no gripper '" + after.name + "'");
}

QString SetAnnotation::text() const {
  return QStringLiteral("annotation ") + QString::fromStdString(part_ + "/" + name_);
}

void SetAnnotation::put(CellDescription& cell, const PartAnnotations& annotations) const {
  partNamed(cell, part_).annotations = annotations;
}

void SetAnnotation::redo(CellDescription& cell, SolveSettings&) const {
  put(cell, after_);
}

void SetAnnotation::undo(CellDescription& cell, SolveSettings&) const {
  put(cell, before_);
}

bool SetAnnotation::mergeWith(const DocumentEdit& next) {
  const auto* same = dynamic_cast<const SetAnnotation*>(&next);
  if (!same || same->part_ != part_ || same->name_ != name_) return false;
  after_ = same->after_;
  return true;
}

SetSolveSettings::SetSolveSettings(const SolveSettings& before, SolveSettings after)
    : before_(before), after_(std::move(after)) {
  validate(after_);
}

void SetSolveSettings::redo(CellDescription&, SolveSettings& settings) const {
  settings = after_;
}

void SetSolveSettings::undo(CellDescription&, SolveSettings& settings) const {
  settings = before_;
}

// --- document ------------------------------------------------------------------------------

std::vector<double> jointValues(const Model& model, const Vector& q, JointIndex joint) {
  const Joint& j = model.joints.at(static_cast<std::size_t>(joint));
  const double* v = q.data() + j.idxQ;
  switch (j.type) {
    case JointType::Continuous:
      return {std::atan2(v[1], v[0])};
    case JointType::Planar:
      return {v[0], v[1], std::atan2(v[3], v[2])};
    default:
      return std::vector<double>(v, v + j.nq);
  }
}

StudioDocument::StudioDocument(std::filesystem::path path) : path_(std::move(path)) {}

StudioDocument::~StudioDocument() = default;

std::unique_ptr<StudioDocument> StudioDocument::open(const std::filesystem::path& path) {
  std::unique_ptr<StudioDocument> doc(new StudioDocument(path));
  doc->db_ = std::make_unique<storage::ProjectDatabase>(storage::ProjectDatabase::open(path));
  doc->cell_ = doc->db_->loadCell();
  doc->settings_ = doc->db_->loadSettings();
  doc->runs_ = doc->db_->listRuns();
  doc->rebuild();
  return doc;
}

void StudioDocument::rebuild() {
  Cell built = buildCell(cell_, ImportOptions());
  model_ = built.model;
  initial_ = built.initialConfiguration;
  graphProblem_.reset();
}

Vector StudioDocument::goalConfiguration() const {
  Vector q = initial_;
  for (const auto& [joint, values] : cell_.goalJointValues)
    if (auto j = model_->findJoint(joint)) setJointConfiguration(*model_, *j, values, q);
  return q;
}

std::shared_ptr<const Problem> StudioDocument::graphProblem() const {
  if (!graphProblem_) graphProblem_ = storage::buildSolveProblem(cell_, 0, settings_.seed);
  return graphProblem_;
}

storage::RunRecord StudioDocument::loadRun(storage::RunId id) const {
  return db_->loadRun(id);
}

void StudioDocument::refreshRuns() {
  runs_ = db_->listRuns();
  emit runsChanged();
}

void StudioDocument::notify(ChangeKind change) {
  switch (change) {
    case ChangeKind::InitialConfiguration: {
      // The built configuration follows the cell's joint values; the model is unchanged.
      initial_ = buildCell(cell_, ImportOptions()).initialConfiguration;
      emit initialConfigurationChanged();
      break;
    }
    case ChangeKind::Goal:
      emit goalChanged();
      break;
    case ChangeKind::Annotations:
      rebuild();
      emit modelChanged();
      break;
    case ChangeKind::SolveSettings:
      emit settingsChanged();
      break;
  }
  emit undoStateChanged();
  emit modifiedChanged(isModified());
}

void StudioDocument::apply(std::unique_ptr<DocumentEdit> edit) {
  CellDescription cell = cell_;
  SolveSettings settings = settings_;
  edit->redo(cell, settings);
  // The edited cell must still build before it replaces the current one.
  const CellDescription previous = std::exchange(cell_, std::move(cell));
  try {
    if (edit->change() == ChangeKind::Annotations ||
        edit->change() == ChangeKind::InitialConfiguration)
      buildCell(cell_, ImportOptions());
  } catch (...) {
    cell_ = previous;
    throw;
  }
  settings_ = std::move(settings);
  const ChangeKind change = edit->change();
  redo_.clear();
  if (!undo_.empty() && undo_.size() != savedDepth_ && undo_.back()->mergeWith(*edit)) {
    // merged: one undo step for the whole drag
  } else {
    if (undo_.size() < savedDepth_) savedDepthLost_ = true;
    undo_.push_back(std::move(edit));
  }
  notify(change);
}

QString StudioDocument::undoText() const {
  return undo_.empty() ? QString() : undo_.back()->text();
}

QString StudioDocument::redoText() const {
  return redo_.empty() ? QString() : redo_.back()->text();
}

void StudioDocument::undo() {
  if (undo_.empty()) return;
  std::unique_ptr<DocumentEdit> edit = std::move(undo_.back());
  undo_.pop_back();
  edit->undo(cell_, settings_);
  const ChangeKind change = edit->change();
  redo_.push_back(std::move(edit));
  notify(change);
}

void StudioDocument::redo() {
  if (redo_.empty()) return;
  std::unique_ptr<DocumentEdit> edit = std::move(redo_.back());
  redo_.pop_back();
  edit->redo(cell_, settings_);
  const ChangeKind change = edit->change();
  undo_.push_back(std::move(edit));
  notify(change);
}

void StudioDocument::save() {
  db_->saveCell(cell_);
  db_->saveSettings(settings_);
  savedDepth_ = undo_.size();
  savedDepthLost_ = false;
  emit modifiedChanged(false);
}

}  // namespace afford::gui
