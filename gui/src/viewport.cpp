#include "afford/gui/viewport.hpp"

#include <QMouseEvent>
#include <QWheelEvent>
#include <cmath>
#include <osg/Light>
#include <osg/LightSource>
#include <osgUtil/IntersectionVisitor>
#include <osgUtil/LineSegmentIntersector>

namespace afford::gui {

const char* toString(ViewportBackend backend) {
  return backend == ViewportBackend::OpenGL ? "OpenGL" : "software (OSMesa)";
}

// The key light of afford::render's OffscreenRenderer (light 1, from above front-left, fixed in
// the world), so both back-ends and `afford render` light the scene alike; the headlight is the
// viewer's own.
struct Viewport::Lights {
  osg::ref_ptr<osg::Group> root = new osg::Group;
  osg::ref_ptr<osg::Group> sceneSlot = new osg::Group;
  Lights() {
    osg::ref_ptr<osg::Light> key = new osg::Light(1);
    key->setPosition(osg::Vec4(-0.5f, -0.7f, 1.0f, 0.0f));
    key->setAmbient(osg::Vec4(0, 0, 0, 1));
    key->setDiffuse(osg::Vec4(0.45f, 0.45f, 0.43f, 1));
    key->setSpecular(osg::Vec4(0.25f, 0.25f, 0.25f, 1));
    osg::ref_ptr<osg::LightSource> source = new osg::LightSource;
    source->setLight(key.get());
    source->setStateSetModes(*root->getOrCreateStateSet(), osg::StateAttribute::ON);
    root->addChild(source.get());
    root->addChild(sceneSlot.get());
  }
};

Viewport::Viewport(QWidget* parent) : QWidget(parent), lights_(std::make_unique<Lights>()) {
  setMinimumSize(160, 120);
  setFocusPolicy(Qt::StrongFocus);
}

Viewport::~Viewport() = default;

osg::Group* Viewport::drawRoot() const {
  // The software back-end gets the key light from OffscreenRenderer itself.
  return backend() == ViewportBackend::Software ? lights_->sceneSlot.get() : lights_->root.get();
}

void Viewport::setScene(std::shared_ptr<render::Scene> scene) {
  scene_ = std::move(scene);
  lights_->sceneSlot->removeChildren(0, lights_->sceneSlot->getNumChildren());
  if (scene_) lights_->sceneSlot->addChild(scene_->root().get());
  refresh();
}

void Viewport::setCamera(const render::Camera& camera) {
  camera_ = camera;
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
}

void Viewport::fitLastView() {
  fit(lastView_);
}

std::optional<std::string> Viewport::bodyAt(QPoint position) const {
  if (!scene_ || width() <= 0 || height() <= 0) return std::nullopt;
  const auto v = [](const Vector3& x) { return osg::Vec3d(x.x(), x.y(), x.z()); };
  const double distance = (camera_.target - camera_.eye).norm();
  const osg::Matrixd view = osg::Matrixd::lookAt(v(camera_.eye), v(camera_.target), v(camera_.up));
  osg::Matrixd projection;
  if (camera_.projection == render::Projection::Perspective)
    projection = osg::Matrixd::perspective(camera_.verticalFovDegrees, aspect(), 0.01 * distance,
                                           100.0 * distance);
  else
    projection = osg::Matrixd::ortho(-camera_.orthoHalfHeight * aspect(),
                                     camera_.orthoHalfHeight * aspect(), -camera_.orthoHalfHeight,
                                     camera_.orthoHalfHeight, 0.0, 2.0 * distance + 1.0);
  const osg::Matrixd toWorld = osg::Matrixd::inverse(view * projection);
  const double x = 2.0 * (position.x() + 0.5) / width() - 1.0;
  const double y = 1.0 - 2.0 * (position.y() + 0.5) / height();
  osg::ref_ptr<osgUtil::LineSegmentIntersector> ray = new osgUtil::LineSegmentIntersector(
      osg::Vec3d(x, y, -1.0) * toWorld, osg::Vec3d(x, y, 1.0) * toWorld);
  osgUtil::IntersectionVisitor visitor(ray.get());
  scene_->root()->accept(visitor);
  const Model& model = scene_->model();
  for (const auto& hit : ray->getIntersections()) {
    bool ghost = false;
    for (const osg::Node* node : hit.nodePath) ghost = ghost || node->getName() == "ghost";
    if (ghost) continue;
    // Body transforms are named after their body frame (render::Scene).
    for (auto it = hit.nodePath.rbegin(); it != hit.nodePath.rend(); ++it) {
      const auto frame = model.findFrame((*it)->getName());
      if (frame && (*it)->asTransform()) return (*it)->getName();
    }
  }
  return std::nullopt;
}

void Viewport::mousePressEvent(QMouseEvent* event) {
  pressPosition_ = lastPosition_ = event->position().toPoint();
  dragged_ = false;
}

void Viewport::mouseMoveEvent(QMouseEvent* event) {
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
  if (!dragged_ && event->button() == Qt::LeftButton) {
    if (const auto body = bodyAt(event->position().toPoint()))
      emit bodyPicked(QString::fromStdString(*body));
  }
}

void Viewport::wheelEvent(QWheelEvent* event) {
  const double factor = std::pow(0.9, event->angleDelta().y() / 120.0);
  render::Camera c = camera_;
  c.eye = c.target + factor * (c.eye - c.target);
  c.orthoHalfHeight *= factor;
  setCamera(c);
}

}  // namespace afford::gui
