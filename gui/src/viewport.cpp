#include "afford/gui/viewport.hpp"

#include <QMouseEvent>
#include <QWheelEvent>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <osg/Light>
#include <osg/LightSource>
#include <osgUtil/IntersectionVisitor>
#include <osgUtil/LineSegmentIntersector>

#include "afford/model/kinematics.hpp"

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

namespace {

osg::Vec3d toOsg(const Vector3& x) {
  return osg::Vec3d(x.x(), x.y(), x.z());
}

// The camera's view times projection, as OpenSceneGraph multiplies (row vectors), for the
// picture's aspect ratio: the matrices the back-ends draw with.
osg::Matrixd viewProjection(const render::Camera& camera, double aspect) {
  const double distance = (camera.target - camera.eye).norm();
  const osg::Matrixd view =
      osg::Matrixd::lookAt(toOsg(camera.eye), toOsg(camera.target), toOsg(camera.up));
  osg::Matrixd projection;
  if (camera.projection == render::Projection::Perspective)
    projection = osg::Matrixd::perspective(camera.verticalFovDegrees, aspect, 0.01 * distance,
                                           100.0 * distance);
  else
    projection = osg::Matrixd::ortho(-camera.orthoHalfHeight * aspect,
                                     camera.orthoHalfHeight * aspect, -camera.orthoHalfHeight,
                                     camera.orthoHalfHeight, 0.0, 2.0 * distance + 1.0);
  return view * projection;
}

struct RayHit {
  double t = std::numeric_limits<double>::infinity();
  int face = -1;
  Vector3 normal = Vector3::Zero();  ///< in the geometry frame
};

// Ray (o + t d, t > 0) against an axis-aligned box centred on the origin (slabs).
RayHit hitBox(const Vector3& o, const Vector3& d, const Vector3& size) {
  double enter = -std::numeric_limits<double>::infinity(),
         leave = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    const double h = 0.5 * size[k];
    if (std::abs(d[k]) < 1e-15) {
      if (std::abs(o[k]) > h) return {};
      continue;
    }
    double t0 = (-h - o[k]) / d[k], t1 = (h - o[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > enter) {
      enter = t0;
      axis = k;
    }
    leave = std::min(leave, t1);
  }
  if (axis < 0 || enter > leave || enter <= 0.0) return {};
  RayHit hit;
  hit.t = enter;
  // The ray enters through the side it comes from: +axis when it travels towards -axis.
  const bool plus = d[axis] < 0.0;
  hit.face = 2 * axis + (plus ? 0 : 1);
  hit.normal[axis] = plus ? 1.0 : -1.0;
  return hit;
}

// A cylinder along z centred on the origin: the caps are faces 0 (+z) and 1 (-z), the side
// has no flat face.
RayHit hitCylinder(const Vector3& o, const Vector3& d, double radius, double length) {
  RayHit best;
  const double h = 0.5 * length;
  for (int cap = 0; cap < 2; ++cap) {
    const double z = cap == 0 ? h : -h;
    if (std::abs(d.z()) < 1e-15) continue;
    const double t = (z - o.z()) / d.z();
    const Vector3 p = o + t * d;
    if (t > 0.0 && t < best.t && p.head<2>().squaredNorm() <= radius * radius) {
      best.t = t;
      best.face = cap;
      best.normal = Vector3(0, 0, cap == 0 ? 1.0 : -1.0);
    }
  }
  const double a = d.head<2>().squaredNorm(), b = 2.0 * o.head<2>().dot(d.head<2>()),
               c = o.head<2>().squaredNorm() - radius * radius;
  const double disc = b * b - 4.0 * a * c;
  if (a > 1e-15 && disc >= 0.0) {
    const double t = (-b - std::sqrt(disc)) / (2.0 * a);
    const Vector3 p = o + t * d;
    if (t > 0.0 && t < best.t && std::abs(p.z()) <= h) {
      best.t = t;
      best.face = -1;
      best.normal = Vector3(p.x(), p.y(), 0.0).normalized();
    }
  }
  return best;
}

RayHit hitSphere(const Vector3& o, const Vector3& d, double radius) {
  const double b = o.dot(d), c = o.squaredNorm() - radius * radius, disc = b * b - c;
  if (disc < 0.0) return {};
  const double t = -b - std::sqrt(disc);
  if (t <= 0.0) return {};
  RayHit hit;
  hit.t = t;
  hit.normal = (o + t * d).normalized();
  return hit;
}

// Möller–Trumbore over the triangles; the face is the triangle's index.
RayHit hitMesh(const Vector3& o, const Vector3& d, const Mesh& mesh) {
  RayHit best;
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const Eigen::Vector3i& tri = mesh.triangles[k];
    const Vector3 &a = mesh.vertices[std::size_t(tri[0])], &b = mesh.vertices[std::size_t(tri[1])],
                  &c = mesh.vertices[std::size_t(tri[2])];
    const Vector3 e1 = b - a, e2 = c - a, p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-18) continue;
    const Vector3 s = o - a;
    const double u = s.dot(p) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Vector3 q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    const double t = e2.dot(q) / det;
    if (t > 0.0 && t < best.t) {
      best.t = t;
      best.face = int(k);
      best.normal = e1.cross(e2).normalized();
    }
  }
  return best;
}

}  // namespace

std::pair<Vector3, Vector3> Viewport::rayAt(QPoint position) const {
  const osg::Matrixd toWorld = osg::Matrixd::inverse(viewProjection(camera_, aspect()));
  const double x = 2.0 * (position.x() + 0.5) / width() - 1.0;
  const double y = 1.0 - 2.0 * (position.y() + 0.5) / height();
  const osg::Vec3d nearPoint = osg::Vec3d(x, y, -1.0) * toWorld,
                   farPoint = osg::Vec3d(x, y, 1.0) * toWorld;
  const Vector3 o(nearPoint.x(), nearPoint.y(), nearPoint.z()),
      f(farPoint.x(), farPoint.y(), farPoint.z());
  return {o, (f - o).normalized()};
}

std::optional<QPointF> Viewport::pixelOf(const Vector3& p) const {
  if (width() <= 0 || height() <= 0) return std::nullopt;
  const osg::Matrixd m = viewProjection(camera_, aspect());
  const osg::Vec4d clip = osg::Vec4d(p.x(), p.y(), p.z(), 1.0) * m;
  if (clip.w() <= 0.0) return std::nullopt;
  const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return QPointF(0.5 * (x + 1.0) * width() - 0.5, 0.5 * (1.0 - y) * height() - 0.5);
}

std::optional<std::string> Viewport::bodyAt(QPoint position) const {
  if (!scene_ || width() <= 0 || height() <= 0) return std::nullopt;
  const osg::Matrixd toWorld = osg::Matrixd::inverse(viewProjection(camera_, aspect()));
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

// The seam of the face pick: a ray cast on the collision geometry written here for boxes,
// cylinders, spheres and meshes; render::pickCollision (afford/render/picking.hpp) replaces
// the loop below when it lands.
std::optional<FacePick> Viewport::facePickAt(QPoint position) const {
  if (!scene_ || width() <= 0 || height() <= 0) return std::nullopt;
  const Model& model = scene_->model();
  Data data(model);
  forwardKinematics(model, data, scene_->configuration());
  const auto [origin, direction] = rayAt(position);
  std::optional<FacePick> best;
  for (const GeometryObject& g : model.collisionGeometries) {
    const SE3 world_M_geometry = data.oMi[std::size_t(g.parentJoint)] * g.placement;
    const SE3 inverse = world_M_geometry.inverse();
    const Vector3 o = inverse.act(origin), d = inverse.R * direction;
    RayHit hit;
    if (const auto* box = std::get_if<Box>(&g.shape))
      hit = hitBox(o, d, box->size);
    else if (const auto* cylinder = std::get_if<Cylinder>(&g.shape))
      hit = hitCylinder(o, d, cylinder->radius, cylinder->length);
    else if (const auto* sphere = std::get_if<Sphere>(&g.shape))
      hit = hitSphere(o, d, sphere->radius);
    else if (const auto* mesh = std::get_if<MeshShape>(&g.shape); mesh && mesh->mesh)
      hit = hitMesh(o, d, *mesh->mesh);
    if (!std::isfinite(hit.t) || (best && hit.t >= best->distance)) continue;
    // "<prefix>/<link>/collision_<k>"
    const Frame& body = model.frames[std::size_t(g.body)];
    const std::string& prefix = model.parts.at(std::size_t(body.part)).prefix;
    const auto at = g.name.rfind("/collision_");
    assert(at != std::string::npos && "collision geometries are named <link>/collision_<k>");
    FacePick pick;
    pick.part = prefix;
    pick.link = body.name.substr(prefix.size() + 1);
    pick.geometry = std::stoi(g.name.substr(at + std::string("/collision_").size()));
    pick.face = hit.face;
    pick.distance = hit.t;
    pick.point = origin + hit.t * direction;
    pick.normal = world_M_geometry.R * hit.normal;
    best = pick;
  }
  return best;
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

void Viewport::wheelEvent(QWheelEvent* event) {
  const double factor = std::pow(0.9, event->angleDelta().y() / 120.0);
  render::Camera c = camera_;
  c.eye = c.target + factor * (c.eye - c.target);
  c.orthoHalfHeight *= factor;
  setCamera(c);
}

}  // namespace afford::gui
