#include "afford/gui/viewport.hpp"

#include <QContextMenuEvent>
#include <QMouseEvent>
#include <QResizeEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <osg/Light>
#include <osg/LightSource>
#include <stdexcept>

namespace afford::gui {

const char* toString(ViewportBackend backend) {
  return backend == ViewportBackend::OpenGL ? "OpenGL" : "software (OSMesa)";
}

// The key light of afford::render's OffscreenRenderer (light 1, from above front-left, fixed in
// the world), so both back-ends and `afford render` light the scene alike; the headlight is the
// viewer's own.
struct Viewport::Lights {
  osg::ref_ptr<osg::Group> root = new osg::Group;
  osg::ref_ptr<osg::Group> content = new osg::Group;  ///< the scene and the gizmo
  osg::ref_ptr<osg::Group> sceneSlot = new osg::Group;
  osg::ref_ptr<osg::Group> gizmoSlot = new osg::Group;
  Lights() {
    render::addKeyLight(*root);
    root->addChild(content.get());
    content->addChild(sceneSlot.get());
    content->addChild(gizmoSlot.get());
  }
};

Viewport::Viewport(QWidget* parent) : QWidget(parent), lights_(std::make_unique<Lights>()) {
  setMinimumSize(160, 120);
  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(true);  // the gizmo handle under the mouse is highlighted
}

Viewport::~Viewport() = default;

osg::Group* Viewport::drawRoot() const {
  // The software back-end gets the key light from OffscreenRenderer itself.
  return backend() == ViewportBackend::Software ? lights_->content.get() : lights_->root.get();
}

void Viewport::setScene(std::shared_ptr<render::Scene> scene) {
  scene_ = std::move(scene);
  lights_->sceneSlot->removeChildren(0, lights_->sceneSlot->getNumChildren());
  if (scene_) lights_->sceneSlot->addChild(scene_->root().get());
  refresh();
}

void Viewport::setCamera(const render::Camera& camera) {
  camera_ = camera;
  fitted_ = false;
  updateGizmoSize();
  refresh();
}

double Viewport::aspect() const {
  return height() > 0 ? double(width()) / height() : 1.0;
}

void Viewport::fit(render::View view) {
  lastView_ = view;
  if (!scene_) return;
  const Matrix3 axes = render::viewAxes(view);
  const render::AxisAlignedBox box = scene_->bounds(axes);
  if (box.empty()) return;
  render::CameraFit fit;
  fit.view = view;
  setCamera(render::fitCamera(box, aspect(), fit, axes));
  fitted_ = true;
}

void Viewport::centreOn(const Vector3& target) {
  render::Camera c = camera_;
  const Vector3 shift = target - c.target;
  c.target += shift;
  c.eye += shift;
  setCamera(c);
}

void Viewport::fitLastView() {
  fit(lastView_);
}

bool Viewport::frameBodies(const std::vector<std::string>& frames) {
  if (!scene_ || frames.empty()) return false;
  // Body transforms are named after their body frame (render::Scene); their bounds are in
  // the scene root's frame, the world.
  osg::BoundingSphere bound;
  std::vector<osg::Node*> stack{scene_->root().get()};
  while (!stack.empty()) {
    osg::Node* node = stack.back();
    stack.pop_back();
    if (node->getName() == "ghost") continue;
    if (node->asTransform() &&
        std::find(frames.begin(), frames.end(), node->getName()) != frames.end()) {
      bound.expandBy(node->getBound());
      continue;
    }
    if (osg::Group* group = node->asGroup())
      for (unsigned k = 0; k < group->getNumChildren(); ++k) stack.push_back(group->getChild(k));
  }
  if (!bound.valid()) return false;
  // The view direction is kept; the bounding sphere fills the height of the picture (5 %
  // margin).
  const Vector3 back = (camera_.eye - camera_.target).normalized();
  const Vector3 centre(bound.center().x(), bound.center().y(), bound.center().z());
  const double r = std::max(double(bound.radius()), 0.05);
  render::Camera framed = camera_;
  framed.target = centre;
  const double distance = r / std::sin(0.5 * camera_.verticalFovDegrees * M_PI / 180.0) * 1.05;
  framed.eye = centre + distance * back;
  framed.orthoHalfHeight = 1.05 * r;
  setCamera(framed);
  return true;
}

render::Ray Viewport::rayAt(QPointF position) const {
  return render::rayThroughPixel(camera_, std::max(1, width()), std::max(1, height()),
                                 position.x() + 0.5, position.y() + 0.5);
}

double Viewport::worldPerPixel(const Vector3& p) const {
  return render::worldPerPixel(camera_, std::max(1, height()), p);
}

std::optional<QPointF> Viewport::pixelOf(const Vector3& p) const {
  if (width() <= 0 || height() <= 0) return std::nullopt;
  const auto at = render::projectToPixel(camera_, width(), height(), p);
  if (!at) return std::nullopt;
  // Continuous image coordinates to the pixel whose centre is nearest (facePickAt adds 0.5).
  return QPointF(at->x() - 0.5, at->y() - 0.5);
}

std::optional<std::string> Viewport::bodyAt(QPoint position) const {
  if (!scene_ || width() <= 0 || height() <= 0) return std::nullopt;
  const auto hit = scene_->pick(rayAt(position));
  if (!hit) return std::nullopt;
  return scene_->model().frames[std::size_t(hit->frame)].name;
}

std::optional<FacePick> Viewport::facePickAt(QPoint position) const {
  if (!scene_ || width() <= 0 || height() <= 0) return std::nullopt;
  const auto hit = scene_->pick(rayAt(position));
  if (!hit) return std::nullopt;
  FacePick pick;
  pick.part = hit->part;
  pick.link = hit->link;
  pick.geometry = hit->geometry;
  pick.face = hit->face;
  pick.point = hit->point;
  pick.normal = hit->normal;
  pick.distance = hit->distance;
  return pick;
}

void Viewport::setGizmo(std::optional<SE3> pose, bool localAxes) {
  if (!pose) {
    drag_.reset();
    if (gizmoShown_) {
      gizmoShown_ = false;
      lights_->gizmoSlot->removeChildren(0, lights_->gizmoSlot->getNumChildren());
      refresh();
    }
    return;
  }
  render::GizmoGeometry geometry = gizmo_ ? gizmo_->geometry() : render::GizmoGeometry();
  geometry.pose = *pose;
  geometry.localAxes = localAxes;
  if (height() > 0) geometry.length = render::gizmoLength(camera_, height(), pose->t);
  if (!gizmo_) {
    gizmo_ = std::make_unique<render::Gizmo>(geometry);
  } else {
    gizmo_->setGeometry(geometry);
  }
  if (!gizmoShown_) {
    gizmoShown_ = true;
    lights_->gizmoSlot->addChild(gizmo_->node().get());
  }
  refresh();
}

void Viewport::updateGizmoSize() {
  if (!gizmoShown_ || height() <= 0) return;
  render::GizmoGeometry geometry = gizmo_->geometry();
  geometry.length = render::gizmoLength(camera_, height(), geometry.pose.t);
  gizmo_->setGeometry(geometry);
}

void Viewport::setSnapping(double translationStep, double angleStep) {
  if (!std::isfinite(translationStep) || translationStep < 0.0 || !std::isfinite(angleStep) ||
      angleStep < 0.0)
    throw std::invalid_argument("snapping steps must be finite and >= 0");
  translationStep_ = translationStep;
  angleStep_ = angleStep;
}

void Viewport::mousePressEvent(QMouseEvent* event) {
  pressPosition_ = lastPosition_ = event->position().toPoint();
  dragged_ = false;
  drag_.reset();
  // In face-picking mode a click is for a face, even on the gizmo.
  if (event->button() != Qt::LeftButton || !gizmoShown_ || facePicking_ || width() <= 0 ||
      height() <= 0)
    return;
  const render::Ray ray = rayAt(event->position());
  const SE3 pose = gizmo_->geometry().pose;
  if (const auto handle = gizmo_->handleAt(ray, 6.0 * worldPerPixel(pose.t))) {
    // The axis is fixed at the press (with local axes a turn would move it otherwise).
    drag_ = GizmoDrag{*handle, gizmo_->geometry().axis(handle->axis), pose, ray, pose};
    gizmo_->setActive(*handle);
    refresh();
  }
}

void Viewport::mouseMoveEvent(QMouseEvent* event) {
  if (drag_) {
    const render::Ray ray = rayAt(event->position());
    const SE3 pose =
        drag_->handle.kind == render::GizmoKind::Translate
            ? render::dragTranslate(drag_->start, drag_->axis, drag_->pressed, ray,
                                    translationStep_)
            : render::dragRotate(drag_->start, drag_->axis, drag_->pressed, ray, angleStep_);
    if (pose.isApprox(drag_->last, 1e-15)) return;
    drag_->last = pose;
    emit gizmoDragged(pose);
    return;
  }
  if (event->buttons() == Qt::NoButton && gizmoShown_ && !facePicking_ && width() > 0 &&
      height() > 0) {
    // Hover: the handle a press would take is drawn in yellow.
    const auto handle =
        gizmo_->handleAt(rayAt(event->position()), 6.0 * worldPerPixel(gizmo_->geometry().pose.t));
    if (handle != gizmo_->active()) {
      gizmo_->setActive(handle);
      refresh();
    }
  }
  const QPoint p = event->position().toPoint();
  const QPoint d = p - lastPosition_;
  lastPosition_ = p;
  if ((p - pressPosition_).manhattanLength() > 3) dragged_ = true;
  if (!dragged_ || event->buttons() == Qt::NoButton) return;
  render::Camera c = camera_;
  const Vector3 back = c.eye - c.target;
  const Vector3 right = c.up.cross(back).normalized();
  const bool pan = event->buttons() & Qt::MiddleButton ||
                   (event->buttons() & Qt::LeftButton && event->modifiers() & Qt::ShiftModifier);
  if (pan) {
    const double metresPerPixel =
        2.0 * back.norm() * std::tan(0.5 * c.verticalFovDegrees * M_PI / 180.0) / height();
    const Vector3 up = back.normalized().cross(right);
    const Vector3 shift = metresPerPixel * (-d.x() * right + d.y() * up);
    c.eye += shift;
    c.target += shift;
  } else if (event->buttons() & Qt::LeftButton) {
    // Orbit: azimuth about the world z axis, elevation about the camera's right axis (kept
    // away from the poles so that `up` stays valid).
    const double azimuth = -0.01 * d.x(), elevation = -0.01 * d.y();
    Vector3 b = Eigen::AngleAxisd(azimuth, Vector3::UnitZ()) * back;
    const Vector3 r = Eigen::AngleAxisd(azimuth, Vector3::UnitZ()) * right;
    const Vector3 tilted = Eigen::AngleAxisd(elevation, r) * b;
    if (std::abs(tilted.normalized().z()) < 0.995) b = tilted;
    c.eye = c.target + b;
    c.up = Vector3::UnitZ();
  }
  setCamera(c);
}

void Viewport::mouseReleaseEvent(QMouseEvent* event) {
  if (drag_) {
    drag_.reset();
    if (gizmo_) gizmo_->setActive(std::nullopt);
    refresh();
    emit gizmoReleased();
    return;
  }
  if (dragged_ || event->button() != Qt::LeftButton) return;
  if (facePicking_) {
    if (const auto pick = facePickAt(event->position().toPoint()))
      emit facePicked(*pick);
    else
      emit facePickMissed();
  } else if (const auto body = bodyAt(event->position().toPoint())) {
    emit bodyPicked(QString::fromStdString(*body));
  }
}

void Viewport::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  // A fit made before the window got its size (a project opened at start) is made again;
  // a camera the user moved is kept.
  if (fitted_) fit(lastView_);
  updateGizmoSize();
}

void Viewport::contextMenuEvent(QContextMenuEvent* event) {
  emit contextMenuAt(event->globalPos());
}

void Viewport::wheelEvent(QWheelEvent* event) {
  const double factor = std::pow(0.9, event->angleDelta().y() / 120.0);
  render::Camera c = camera_;
  c.eye = c.target + factor * (c.eye - c.target);
  c.orthoHalfHeight *= factor;
  setCamera(c);
}

}  // namespace afford::gui
