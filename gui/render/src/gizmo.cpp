#include "afford/render/gizmo.hpp"

#include <osg/Geode>
#include <osg/Geometry>
#include <osg/LineWidth>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "afford/render/camera.hpp"

namespace afford::render {
namespace {

constexpr int kRingSegments = 96;          // drawn
constexpr int kRingSamples = 360;          // hit test, refined
constexpr double kArrowHeadRadius = 0.05;  // times L
constexpr double kArrowHeadBase = 0.85;    // times L

const char* const kAxisNames[3] = {"x", "y", "z"};

osg::Vec4 axisColour(int axis) {
  static const osg::Vec4 colours[3] = {
      {0.9f, 0.12f, 0.12f, 1}, {0.12f, 0.72f, 0.12f, 1}, {0.12f, 0.3f, 0.95f, 1}};
  return colours[axis];
}
const osg::Vec4 kActiveColour(1.0f, 0.85f, 0.1f, 1);

osg::Vec3 toOsg(const Vector3& v) {
  return osg::Vec3(float(v.x()), float(v.y()), float(v.z()));
}

bool usable(const Ray& r) {
  return r.origin.allFinite() && r.direction.allFinite() && r.direction.norm() > 0.0;
}

void checkAxis(const Vector3& axis, const char* what) {
  if (!axis.allFinite() || !(std::abs(axis.norm() - 1.0) <= 1e-6)) {
    std::ostringstream os;
    os << what << ": axis (" << axis.transpose() << ") is not a unit vector";
    throw std::invalid_argument(os.str());
  }
}

void checkStep(double step, const char* what) {
  if (!(step >= 0.0) || !std::isfinite(step))
    throw std::invalid_argument(std::string(what) + ": step is " + std::to_string(step) +
                                ", expected a non-negative finite value");
}

double snap(double value, double step) {
  return step > 0.0 ? step * std::round(value / step) : value;
}

double pointRayDistance(const Vector3& p, const Vector3& o, const Vector3& d) {
  const double s = std::max(0.0, (p - o).dot(d));
  return (o + s * d - p).norm();
}

// Distance from the segment [p0, p1] to the ray: the distance to a convex set along a segment
// is convex, so a ternary search finds its minimum.
double segmentRayDistance(const Vector3& p0, const Vector3& p1, const Vector3& o,
                          const Vector3& d) {
  double lo = 0.0, hi = 1.0;
  const auto f = [&](double t) { return pointRayDistance(p0 + t * (p1 - p0), o, d); };
  for (int i = 0; i < 80; ++i) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (f(m1) <= f(m2))
      hi = m2;
    else
      lo = m1;
  }
  return f(0.5 * (lo + hi));
}

// Distance from the circle (centre c, unit axes u, v of its plane, radius r) to the ray:
// sampled, then refined around the best sample.
double circleRayDistance(const Vector3& c, const Vector3& u, const Vector3& v, double r,
                         const Vector3& o, const Vector3& d) {
  const auto f = [&](double angle) {
    return pointRayDistance(c + r * (std::cos(angle) * u + std::sin(angle) * v), o, d);
  };
  const double h = 2.0 * M_PI / kRingSamples;
  int best = 0;
  double bestValue = f(0.0);
  for (int k = 1; k < kRingSamples; ++k)
    if (const double value = f(k * h); value < bestValue) bestValue = value, best = k;
  double lo = (best - 1) * h, hi = (best + 1) * h;
  for (int i = 0; i < 60; ++i) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (f(m1) <= f(m2))
      hi = m2;
    else
      lo = m1;
  }
  return std::min(bestValue, f(0.5 * (lo + hi)));
}

// The ray's point on the plane through `centre` of unit normal n, when it meets it in front of
// its origin at more than a grazing angle; otherwise its point closest to the centre,
// projected onto the plane.
Vector3 pointOnRotationPlane(const Ray& ray, const Vector3& centre, const Vector3& n) {
  const Vector3 d = ray.direction.normalized();
  const double dn = d.dot(n);
  if (std::abs(dn) >= 1e-3) {
    const double s = (centre - ray.origin).dot(n) / dn;
    if (s >= 0.0) return ray.origin + s * d;
  }
  const Vector3 x = ray.origin + std::max(0.0, (centre - ray.origin).dot(d)) * d;
  return x - (x - centre).dot(n) * n;
}

osg::ref_ptr<osg::Geometry> lines(const std::vector<Vector3>& points, GLenum mode,
                                  const osg::Vec4& colour) {
  osg::ref_ptr<osg::Vec3Array> v = new osg::Vec3Array;
  for (const Vector3& p : points) v->push_back(toOsg(p));
  osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
  g->setVertexArray(v.get());
  osg::ref_ptr<osg::Vec4Array> c = new osg::Vec4Array(1, &colour);
  g->setColorArray(c.get(), osg::Array::BIND_OVERALL);
  g->addPrimitiveSet(new osg::DrawArrays(mode, 0, GLsizei(v->size())));
  return g;
}

// Unit gizmo, in its own axes: the arrow of axis k.
osg::ref_ptr<osg::Geode> arrow(int k, const osg::Vec4& colour) {
  const Vector3 a = Vector3::Unit(k), u = Vector3::Unit((k + 1) % 3),
                v = Vector3::Unit((k + 2) % 3);
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->setName(std::string("translate ") + kAxisNames[k]);
  geode->addDrawable(lines({kGizmoShaftStart * a, kArrowHeadBase * a}, GL_LINES, colour).get());
  std::vector<Vector3> cone{kGizmoArrowTip * a};
  for (int i = 0; i <= 16; ++i) {
    const double angle = 2.0 * M_PI * i / 16;
    cone.push_back(kArrowHeadBase * a +
                   kArrowHeadRadius * (std::cos(angle) * u + std::sin(angle) * v));
  }
  geode->addDrawable(lines(cone, GL_TRIANGLE_FAN, colour).get());
  return geode;
}

osg::ref_ptr<osg::Geode> ring(int k, const osg::Vec4& colour) {
  const Vector3 u = Vector3::Unit((k + 1) % 3), v = Vector3::Unit((k + 2) % 3);
  std::vector<Vector3> points;
  for (int i = 0; i < kRingSegments; ++i) {
    const double angle = 2.0 * M_PI * i / kRingSegments;
    points.push_back(kGizmoRingRadius * (std::cos(angle) * u + std::sin(angle) * v));
  }
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->setName(std::string("rotate ") + kAxisNames[k]);
  geode->addDrawable(lines(points, GL_LINE_LOOP, colour).get());
  return geode;
}

void checkGeometry(const GizmoGeometry& g) {
  if (!(g.length > 0.0) || !std::isfinite(g.length))
    throw std::invalid_argument("gizmo length is " + std::to_string(g.length) +
                                ", expected a positive length");
  if (!g.pose.t.allFinite() || !g.pose.R.allFinite())
    throw std::invalid_argument("gizmo pose is not finite");
}

}  // namespace

Vector3 GizmoGeometry::axis(int k) const {
  if (k < 0 || k > 2)
    throw std::out_of_range("gizmo axis " + std::to_string(k) + ", expected 0, 1 or 2");
  return localAxes ? Vector3(pose.R.col(k).normalized()) : Vector3(Vector3::Unit(k));
}

double gizmoLength(const Camera& camera, int height, const Vector3& origin, double pixels) {
  if (!(pixels > 0.0) || !std::isfinite(pixels))
    throw std::invalid_argument("gizmoLength: " + std::to_string(pixels) +
                                " pixels, expected a positive size");
  return pixels * worldPerPixel(camera, height, origin);
}

std::optional<GizmoHandle> gizmoHandleAt(const GizmoGeometry& gizmo, const Ray& ray,
                                         double tolerance) {
  if (!(tolerance >= 0.0))
    throw std::invalid_argument("gizmoHandleAt: tolerance is " + std::to_string(tolerance) +
                                ", expected a non-negative distance");
  checkGeometry(gizmo);
  if (!usable(ray)) return std::nullopt;
  const Vector3 o = ray.origin, d = ray.direction.normalized();
  const Vector3 c = gizmo.pose.t;
  const double L = gizmo.length;
  std::optional<GizmoHandle> best;
  double bestDistance = std::numeric_limits<double>::infinity();
  const auto consider = [&](GizmoKind kind, int axis, double distance) {
    if (distance <= tolerance && distance < bestDistance) {
      bestDistance = distance;
      best = GizmoHandle{kind, axis};
    }
  };
  for (int k = 0; k < 3 && gizmo.translate; ++k) {
    const Vector3 a = gizmo.axis(k);
    // The cone is kArrowHeadRadius thick: it counts as that much closer.
    const double shaft =
        segmentRayDistance(c + kGizmoShaftStart * L * a, c + kArrowHeadBase * L * a, o, d);
    const double head = std::max(
        0.0, segmentRayDistance(c + kArrowHeadBase * L * a, c + kGizmoArrowTip * L * a, o, d) -
                 kArrowHeadRadius * L);
    consider(GizmoKind::Translate, k, std::min(shaft, head));
  }
  for (int k = 0; k < 3 && gizmo.rotate; ++k)
    consider(GizmoKind::Rotate, k,
             circleRayDistance(c, gizmo.axis((k + 1) % 3), gizmo.axis((k + 2) % 3),
                               kGizmoRingRadius * L, o, d));
  return best;
}

SE3 dragTranslate(const SE3& start, const Vector3& axis, const Ray& pressed, const Ray& now,
                  double step) {
  checkAxis(axis, "dragTranslate");
  checkStep(step, "dragTranslate");
  if (!usable(pressed) || !usable(now)) return start;
  const Vector3 d0 = pressed.direction.normalized(), d1 = now.direction.normalized();
  // The drag plane contains the axis line and faces the pressed ray.
  Vector3 n = d0 - d0.dot(axis) * axis;
  if (!(n.norm() > 1e-6)) return start;
  n.normalize();
  const auto along = [&](const Ray& ray, const Vector3& d) -> std::optional<double> {
    const double dn = d.dot(n);
    if (!(std::abs(dn) > 1e-9)) return std::nullopt;
    const double s = (start.t - ray.origin).dot(n) / dn;
    if (!(s >= 0.0)) return std::nullopt;
    return (ray.origin + s * d - start.t).dot(axis);
  };
  const auto s0 = along(pressed, d0), s1 = along(now, d1);
  if (!s0 || !s1) return start;
  const double delta = snap(*s1 - *s0, step);
  SE3 out = start;
  out.t = start.t + delta * axis;
  return out.t.allFinite() ? out : start;
}

SE3 dragRotate(const SE3& start, const Vector3& axis, const Ray& pressed, const Ray& now,
               double step) {
  checkAxis(axis, "dragRotate");
  checkStep(step, "dragRotate");
  if (!usable(pressed) || !usable(now)) return start;
  const Vector3 v0 = pointOnRotationPlane(pressed, start.t, axis) - start.t;
  const Vector3 v1 = pointOnRotationPlane(now, start.t, axis) - start.t;
  if (!(v0.norm() > 1e-9) || !(v1.norm() > 1e-9)) return start;
  const double theta = snap(std::atan2(axis.dot(v0.cross(v1)), v0.dot(v1)), step);
  SE3 out = start;
  out.R = exp3(theta * axis) * start.R;
  return out.R.allFinite() ? out : start;
}

Gizmo::Gizmo(const GizmoGeometry& geometry) : node_(new osg::MatrixTransform) {
  node_->setName("gizmo");
  osg::StateSet* s = node_->getOrCreateStateSet();
  s->setMode(GL_LIGHTING, osg::StateAttribute::OFF | osg::StateAttribute::PROTECTED);
  // Over everything, after the scene (translucent bin included).
  s->setMode(GL_DEPTH_TEST, osg::StateAttribute::OFF | osg::StateAttribute::PROTECTED);
  s->setRenderBinDetails(100, "RenderBin");
  s->setAttributeAndModes(new osg::LineWidth(3.0f));
  setGeometry(geometry);
}

void Gizmo::setGeometry(const GizmoGeometry& geometry) {
  checkGeometry(geometry);
  geometry_ = geometry;
  rebuild();
}

void Gizmo::setActive(std::optional<GizmoHandle> handle) {
  if (handle && (handle->axis < 0 || handle->axis > 2))
    throw std::invalid_argument("gizmo handle axis " + std::to_string(handle->axis) +
                                ", expected 0, 1 or 2");
  active_ = handle;
  rebuild();
}

void Gizmo::rebuild() {
  // OSG multiplies row vectors: scale, then rotate into world_R_gizmo, then translate.
  const Matrix3 R = geometry_.axes();
  osg::Matrixd rotation;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) rotation(c, r) = R(r, c);
  const double L = geometry_.length;
  const Vector3& t = geometry_.pose.t;
  node_->setMatrix(osg::Matrixd::scale(L, L, L) * rotation *
                   osg::Matrixd::translate(t.x(), t.y(), t.z()));
  // Scaling a unit gizmo: no normals are used (unlit), nothing to renormalize.
  node_->removeChildren(0, node_->getNumChildren());
  const auto colour = [&](GizmoKind kind, int k) {
    return active_ && *active_ == GizmoHandle{kind, k} ? kActiveColour : axisColour(k);
  };
  for (int k = 0; k < 3; ++k) {
    osg::ref_ptr<osg::Geode> a = arrow(k, colour(GizmoKind::Translate, k));
    a->setNodeMask(geometry_.translate ? ~0u : 0u);
    node_->addChild(a.get());
  }
  for (int k = 0; k < 3; ++k) {
    osg::ref_ptr<osg::Geode> r = ring(k, colour(GizmoKind::Rotate, k));
    r->setNodeMask(geometry_.rotate ? ~0u : 0u);
    node_->addChild(r.get());
  }
}

}  // namespace afford::render
