// The studio's main window: the 3D view of the document — the scene rebuilt from the model
// and the View toggles, the configuration shown (initial or replayed), the colliding pairs in
// red, the selection's glow, following the gripper, the gizmo at the selection and its drags
// (editor commands), and the viewport's context menu.
#include <QMenu>
#include <QStatusBar>
#include <cmath>

#include "afford/editor/commands.hpp"
#include "afford/gui/main_window.hpp"
#include "afford/gui/viewport.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/render/collisions.hpp"
#include "afford/render/scene.hpp"
#include "panels.hpp"

namespace afford::gui {
namespace {

const CellPart* partNamed(const CellDescription& cell, const std::string& prefix) {
  for (const CellPart& p : cell.parts)
    if (p.prefix == prefix) return &p;
  return nullptr;
}

// The floating root joint of an object part of the model, if it has one.
std::optional<JointIndex> floatingRootOf(const Model& model, const std::string& prefix) {
  for (const Part& p : model.parts)
    if (p.prefix == prefix)
      for (JointIndex j : p.joints)
        if (model.joints[std::size_t(j)].type == JointType::Floating) return j;
  return std::nullopt;
}

}  // namespace

void MainWindow::rebuildScene() {
  if (!document_) return;
  render::SceneOptions options;
  options.showFrames = showFrames_->isChecked();
  options.showContacts = showContacts_->isChecked();
  options.showApproach = showApproach_->isChecked();
  options.showCollision = showCollision_->isChecked();
  if (showGoal_->isChecked() && !document_->cell().goalJointValues.empty())
    options.ghostConfiguration = document_->goalConfiguration();
  const Vector q =
      replaying_ && scene_ ? scene_->configuration() : document_->initialConfiguration();
  scene_ = std::make_shared<render::Scene>(
      document_->model(),
      q.size() == document_->model()->nq ? q : document_->initialConfiguration(), options);
  refreshCollisionModel();
  updateCollisions();
  updateSelectionGlow();
  viewport_->setScene(scene_);
  updateGizmo();
}

void MainWindow::refreshCollisionModel() {
  if (!document_) return;
  // The model's own pair filters (SRDF disabled collisions, adjacent links) and the task's
  // margins and disabled pairs, as the planner checks them: red means closer than the pair's
  // margin.
  const TaskModel& task = document_->cell().task;
  CollisionOptions options;
  options.margins = task.pairTypeMargins;
  options.marginOverrides = task.marginOverrides;
  options.disabledPairs = task.disabledPairs;
  if (collisionModelOf_ != document_->model() || collisionOptionsOf_.margins != options.margins ||
      collisionOptionsOf_.marginOverrides != options.marginOverrides ||
      collisionOptionsOf_.disabledPairs != options.disabledPairs) {
    collisionData_.reset();
    collisionKinematics_.reset();
    collision_.reset();
    collisionModelOf_ = document_->model();
    collisionOptionsOf_ = options;
    try {
      collision_ = std::make_unique<CollisionModel>(collisionModelOf_, options);
    } catch (const std::invalid_argument& e) {
      showError(tr("Collision margins"), e);  // the overlay then uses the model's filters only
      collision_ = std::make_unique<CollisionModel>(collisionModelOf_);
    }
    collisionData_ = std::make_unique<CollisionData>(*collision_);
    collisionKinematics_ = std::make_unique<Data>(*collisionModelOf_);
  }
}

void MainWindow::showConfiguration(const Vector& q) {
  if (!scene_) return;
  scene_->setConfiguration(q);
  updateCollisions();
  updateGizmo();
  viewport_->refresh();
}

void MainWindow::followGripper() {
  if (!scene_) return;
  const Model& model = scene_->model();
  const Data& data = scene_->data();
  // The gripper that moved most since the last frame (the one at work); the same one while
  // none moves.
  std::vector<Vector3> positions;
  for (const GripperAnnotation& g : model.grippers)
    positions.push_back((data.oMf.at(std::size_t(model.frameIndex(g.link))) * g.position).t);
  if (positions.empty()) return;
  if (followed_.size() != positions.size()) {
    followed_ = positions;
    followedIndex_ = 0;
  }
  double moved = 0.0;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const double d = (positions[k] - followed_[k]).norm();
    if (d > moved + 1e-9) moved = d, followedIndex_ = k;
  }
  followed_ = positions;
  viewport_->centreOn(positions.at(followedIndex_));
}

void MainWindow::updateCollisions() {
  if (!scene_ || !collision_ || &collision_->model() != &scene_->model()) return;
  render::CollidingPairsOptions touching;
  touching.touchTolerance = 1e-6;  // an object resting on its support is not in red
  try {
    const std::string transition = replaying_ ? timeline_->currentTransition() : std::string();
    if (!transition.empty()) {
      if (!replayCollisions_)
        replayCollisions_ = std::make_unique<render::ReplayCollisions>(document_->graphProblem());
      scene_->setHighlightedBodies(replayCollisions_->collidingBodies(
          scene_->model(), scene_->configuration(), transition, touching.touchTolerance));
      return;
    }
    scene_->setHighlightedBodies(render::collidingBodies(render::collidingPairs(
        *collision_, *collisionData_, *collisionKinematics_, scene_->configuration(), touching)));
  } catch (const std::exception& e) {
    scene_->setHighlightedBodies({});
    statusBar()->showMessage(
        tr("Cannot check the collisions: %1").arg(QString::fromStdString(e.what())));
  }
}

void MainWindow::updateSelectionGlow() {
  if (!scene_ || !document_) return;
  const Selection s = inspector_->selection();
  const Model& model = scene_->model();
  std::vector<FrameIndex> bodies;
  auto add = [&](const std::string& frame) {
    if (const auto f = model.findFrame(frame)) bodies.push_back(*f);
  };
  switch (s.kind) {
    case Selection::Kind::Part:
      for (const Part& p : model.parts)
        if (p.prefix == s.part) bodies.insert(bodies.end(), p.bodies.begin(), p.bodies.end());
      break;
    case Selection::Kind::Link:
      add(s.name);
      break;
    case Selection::Kind::Gripper:
    case Selection::Kind::Handle:
    case Selection::Kind::Contact:
      if (const CellPart* part = partNamed(document_->cell(), s.part)) {
        const PartAnnotations a = annotationsOf(*part);
        auto linkOf = [&](const auto& list) {
          for (const auto& x : list)
            if (x.name == s.name) add(s.part + "/" + x.link);
        };
        if (s.kind == Selection::Kind::Gripper) linkOf(a.grippers);
        if (s.kind == Selection::Kind::Handle) linkOf(a.handles);
        if (s.kind == Selection::Kind::Contact) linkOf(a.contacts);
      }
      break;
    case Selection::Kind::None:
      break;
  }
  scene_->setSelectedBodies(bodies);
}

std::optional<SE3> MainWindow::gizmoPose() const {
  if (!document_ || replaying_) return std::nullopt;
  const Selection s = inspector_->selection();
  const CellPart* part = partNamed(document_->cell(), s.part);
  if (!part) return std::nullopt;
  const Model& model = *document_->model();
  if (s.kind == Selection::Kind::Part) {
    if (part->rootJoint == JointType::Fixed) return part->basePose;
    const auto root = floatingRootOf(model, part->prefix);
    if (!root) return std::nullopt;
    const Vector& q = document_->initialConfiguration();
    const int i = model.joints[std::size_t(*root)].idxQ;
    // Floating joint values: x y z, then the quaternion x y z w.
    return SE3(Eigen::Quaterniond(q[i + 6], q[i + 3], q[i + 4], q[i + 5]),
               Vector3(q[i], q[i + 1], q[i + 2]));
  }
  if (s.kind != Selection::Kind::Handle && s.kind != Selection::Kind::Gripper) return std::nullopt;
  const PartAnnotations a = annotationsOf(*part);
  std::optional<std::pair<std::string, SE3>> local;  // link, position
  if (s.kind == Selection::Kind::Handle) {
    for (const HandleAnnotation& h : a.handles)
      if (h.name == s.name) local.emplace(h.link, h.position);
  } else {
    for (const GripperAnnotation& g : a.grippers)
      if (g.name == s.name) local.emplace(g.link, g.position);
  }
  if (!local) return std::nullopt;
  const auto frame = model.findFrame(part->prefix + "/" + local->first);
  if (!frame) return std::nullopt;
  Data data(model);
  framesForwardKinematics(model, data, document_->initialConfiguration());
  return data.oMf[std::size_t(*frame)] * local->second;
}

void MainWindow::updateGizmo() {
  viewport_->setGizmo(gizmoPose(), gizmoLocalAxes_->isChecked());
}

void MainWindow::dragSelectionTo(const SE3& pose) {
  if (!document_) return;
  const Selection s = inspector_->selection();
  const CellPart* part = partNamed(document_->cell(), s.part);
  if (!part) return;
  // The first move of a drag starts a new undo step; the next ones merge into it.
  if (!gizmoDragOpen_) document_->closeMerge();
  gizmoDragOpen_ = true;
  try {
    if (s.kind == Selection::Kind::Part) {
      if (part->rootJoint == JointType::Fixed)
        document_->execute(editor::setBasePose(part->prefix, pose));
      else
        document_->execute(editor::setObjectPose(editor::JointRole::Initial, part->prefix, pose));
    } else if (s.kind == Selection::Kind::Handle || s.kind == Selection::Kind::Gripper) {
      document_->execute(editor::setAnnotationWorldPose(part->prefix,
                                                        s.kind == Selection::Kind::Handle
                                                            ? editor::FrameAnnotation::Handle
                                                            : editor::FrameAnnotation::Gripper,
                                                        s.name, pose));
    }
  } catch (const std::exception& e) {
    statusBar()->showMessage(tr("Move refused: %1").arg(QString::fromStdString(e.what())));
    return;
  }
  updateGizmo();
}

void MainWindow::viewportMenu(QPoint globalPosition) {
  QMenu menu(this);
  menu.setObjectName("viewportMenu");
  menu.addAction(tr("&Fit"), viewport_, &Viewport::fitLastView);
  const Selection s = inspector_->selection();
  const CellPart* object =
      document_ && s.kind == Selection::Kind::Part ? partNamed(document_->cell(), s.part) : nullptr;
  if (object && object->kind == PartKind::Object && !annotationsOf(*object).contacts.empty()) {
    const std::optional<SE3> pose = gizmoPose();
    QMenu* place = menu.addMenu(tr("&Snap onto support"));
    place->setObjectName("snapOntoSupportMenu");
    for (const CellPart& p : document_->cell().parts) {
      if (p.prefix == object->prefix) continue;
      for (const ContactAnnotation& c : annotationsOf(p).contacts) {
        const std::string support = p.prefix + "/" + c.name;
        QAction* a = place->addAction(QString::fromStdString(support), this, [=, this] {
          // Where the object is now, in x and y, keeping its turn about the vertical.
          editor::PlaceRequest request;
          request.object = object->prefix;
          request.support = support;
          if (pose) {
            request.x = pose->t.x();
            request.y = pose->t.y();
            request.yaw = std::atan2(pose->R(1, 0), pose->R(0, 0));
          }
          try {
            document_->execute(editor::placeObject(request));
            statusBar()->showMessage(
                tr("%1 placed on %2.")
                    .arg(QString::fromStdString(request.object), QString::fromStdString(support)));
          } catch (const std::exception& e) {
            statusBar()->showMessage(tr("Place refused: %1").arg(QString::fromStdString(e.what())));
            showError(tr("Cannot place the object"), e);
          }
        });
        a->setObjectName(QString::fromStdString("placeOn:" + support));
      }
    }
    if (place->isEmpty()) place->setEnabled(false);
  }
  menu.exec(globalPosition);
}

}  // namespace afford::gui
