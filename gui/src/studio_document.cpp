#include "afford/gui/studio_document.hpp"

#include <cmath>
#include <stdexcept>

#include "afford/io/urdf.hpp"
#include "afford/planning/problem_builder.hpp"

namespace afford::gui {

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

StudioDocument::StudioDocument(std::filesystem::path path,
                               std::unique_ptr<storage::ProjectDatabase> db,
                               editor::Project project)
    : path_(std::move(path)), db_(std::move(db)), project_(std::move(project)) {
  project_.subscribe([this](const editor::ChangeSet& changes) { changed(changes); });
}

StudioDocument::~StudioDocument() = default;

std::unique_ptr<StudioDocument> StudioDocument::open(const std::filesystem::path& path) {
  auto db = std::make_unique<storage::ProjectDatabase>(storage::ProjectDatabase::open(path));
  editor::Project project = editor::Project::load(*db);
  std::unique_ptr<StudioDocument> doc(new StudioDocument(path, std::move(db), std::move(project)));
  doc->runs_ = doc->db_->listRuns();
  doc->rebuild();
  doc->updateUndoTexts();
  return doc;
}

void StudioDocument::rebuild() {
  Cell built = buildCell(project_.cell(), ImportOptions());
  model_ = built.model;
  initial_ = built.initialConfiguration;
  graphProblem_.reset();
}

Vector StudioDocument::goalConfiguration() const {
  Vector q = initial_;
  for (const auto& [joint, values] : project_.cell().goalJointValues)
    if (auto j = model_->findJoint(joint)) setJointConfiguration(*model_, *j, values, q);
  return q;
}

std::shared_ptr<const Problem> StudioDocument::graphProblem() const {
  if (!graphProblem_)
    graphProblem_ = buildSolveProblem(project_.cell(), 0, project_.settings().seed);
  return graphProblem_;
}

storage::RunRecord StudioDocument::loadRun(storage::RunId id) const {
  return db_->loadRun(id);
}

void StudioDocument::notifyRunStored() {
  project_.notifyRunStored();
}

void StudioDocument::updateUndoTexts() {
  undoText_ = QString::fromStdString(project_.undoDescription());
  redoText_ = QString::fromStdString(project_.redoDescription());
}

void StudioDocument::changed(const editor::ChangeSet& changes) {
  using editor::ChangeKind;
  if (changes.contains(ChangeKind::Run)) {
    runs_ = db_->listRuns();
    emit runsChanged();
  }
  const bool model =
      changes.contains(ChangeKind::Model) || changes.contains(ChangeKind::Annotation);
  const bool task = changes.contains(ChangeKind::Task);
  if (!model && !task && !changes.contains(ChangeKind::Settings)) return;  // a run only
  // Throws when the edited cell does not build; execute() then undoes the command.
  if (model) {
    rebuild();
  } else if (task) {
    // The built configuration follows the cell's joint values; the model is unchanged.
    initial_ = buildCell(project_.cell(), ImportOptions()).initialConfiguration;
    graphProblem_.reset();
  }
  updateUndoTexts();
  if (model) emit modelChanged();
  if (task || model) {
    emit initialConfigurationChanged();
    emit goalChanged();
  }
  if (task) emit taskChanged();
  if (changes.contains(ChangeKind::Settings)) {
    graphProblem_.reset();  // the seed is part of the problem
    emit settingsChanged();
  }
  emit undoStateChanged();
  emit modifiedChanged(isModified());
}

void StudioDocument::execute(editor::CommandPtr command) {
  const std::uint64_t before = project_.revision();
  try {
    project_.execute(std::move(command));
  } catch (...) {
    // The command applied but the cell does not build: back to the state before it.
    if (project_.revision() != before && project_.canUndo()) project_.undo();
    throw;
  }
}

void StudioDocument::undo() {
  if (project_.canUndo()) project_.undo();
}

void StudioDocument::redo() {
  if (project_.canRedo()) project_.redo();
}

void StudioDocument::save() {
  project_.save(*db_);
  emit modifiedChanged(isModified());
}

}  // namespace afford::gui
