// render/gizmo.hpp: the handle hit test, the translate and rotate drag math (analytic drags,
// snapping, degenerate rays), and the gizmo's node (constant screen size, colours).
#include <gtest/gtest.h>

#include <osg/Geode>
#include <osg/Geometry>

#include <cmath>
#include <limits>
#include <random>

#include "afford/render/camera.hpp"
#include "afford/render/gizmo.hpp"
#include "afford/render/offscreen_renderer.hpp"

namespace afford::render {
namespace {

Ray ray(const Vector3& origin, const Vector3& direction) {
  return Ray{origin, direction.normalized()};
}

SE3 somePose() {
  return SE3(exp3(Vector3(0.3, -0.5, 0.8)), Vector3(0.4, -0.2, 0.7));
}

TEST(Gizmo, HandleAtFindsArrowsAndRings) {
  GizmoGeometry g;
  g.pose = somePose();
  g.length = 0.2;
  for (bool local : {false, true}) {
    SCOPED_TRACE(local ? "local axes" : "world axes");
    g.localAxes = local;
    const Vector3 c = g.pose.t;
    for (int k = 0; k < 3; ++k) {
      SCOPED_TRACE(k);
      const Vector3 a = g.axis(k), u = g.axis((k + 1) % 3), v = g.axis((k + 2) % 3);
      // At the middle of the arrow, from the side along u + v (out of every ring's plane),
      // passing 3 mm from the shaft.
      const Vector3 onArrow = c + 0.5 * g.length * a;
      const Vector3 side = (u + v).normalized(), off = (u - v).normalized();
      auto h = gizmoHandleAt(g, ray(onArrow + 2.0 * side + 0.003 * off, -side), 0.005);
      ASSERT_TRUE(h);
      EXPECT_EQ(*h, (GizmoHandle{GizmoKind::Translate, k}));
      // 6 mm off with a 5 mm tolerance: nothing.
      EXPECT_FALSE(gizmoHandleAt(g, ray(onArrow + 2.0 * side + 0.006 * off, -side), 0.005));
      // On the ring of axis k (in the u-v plane), looking along the axis.
      const double angle = 0.7;
      const Vector3 onRing =
          c + kGizmoRingRadius * g.length * (std::cos(angle) * u + std::sin(angle) * v);
      h = gizmoHandleAt(g, ray(onRing + 2.0 * a, -a), 0.005);
      ASSERT_TRUE(h);
      EXPECT_EQ(*h, (GizmoHandle{GizmoKind::Rotate, k}));
      // Rings hidden: nothing there.
      GizmoGeometry arrowsOnly = g;
      arrowsOnly.rotate = false;
      EXPECT_FALSE(gizmoHandleAt(arrowsOnly, ray(onRing + 2.0 * a, -a), 0.005));
    }
    // Far away: nothing; a degenerate ray: nothing, no throw.
    EXPECT_FALSE(gizmoHandleAt(g, ray(c + Vector3(5, 5, 5), Vector3::UnitX()), 0.01));
    EXPECT_FALSE(gizmoHandleAt(g, Ray{c, Vector3::Zero()}, 0.01));
    EXPECT_FALSE(gizmoHandleAt(g, Ray{Vector3::Constant(std::nan("")), Vector3::UnitX()}, 0.01));
  }
  EXPECT_THROW(gizmoHandleAt(g, ray(Vector3::Zero(), Vector3::UnitX()), -1.0),
               std::invalid_argument);
}

TEST(Gizmo, DragTranslateMovesByTheRayShiftAlongTheAxis) {
  const SE3 start = somePose();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector3 axis = Vector3(u(rng), u(rng), u(rng)).normalized();
    // A press ray through a point of the axis line, from a direction not along the axis.
    const Vector3 grabbed = start.t + 0.3 * u(rng) * axis;
    Vector3 dir = Vector3(u(rng), u(rng), u(rng)).normalized();
    if (std::abs(dir.dot(axis)) > 0.9) continue;
    const Ray pressed = ray(grabbed - 2.0 * dir, dir);
    const double d = 0.5 * u(rng);
    const Ray now = ray(pressed.origin + d * axis, dir);
    const SE3 moved = dragTranslate(start, axis, pressed, now);
    EXPECT_LT((moved.t - (start.t + d * axis)).norm(), 1e-9);
    EXPECT_TRUE(moved.R.isApprox(start.R, 1e-15));
    // Shifting the ray across the axis (within the drag plane's normal) changes nothing.
    const Vector3 across = axis.cross(dir).normalized();
    const SE3 sideways = dragTranslate(start, axis, pressed, ray(now.origin + 0.2 * across, dir));
    EXPECT_LT((sideways.t - moved.t).norm(), 1e-9);
  }
  // Closest points: a ray now that passes through the axis at distance 0.37 from the
  // grabbed point, from another direction, gives 0.37.
  const Vector3 axis = Vector3::UnitX();
  const Ray pressed = ray(start.t + Vector3(0, -2, 0), Vector3::UnitY());
  const Ray now = ray(start.t + Vector3(0.37, 0, 0) + Vector3(0, -1, -1), Vector3(0, 1, 1));
  EXPECT_NEAR(dragTranslate(start, axis, pressed, now).t.x() - start.t.x(), 0.37, 1e-12);
}

TEST(Gizmo, DragTranslateSnapsToSteps) {
  const SE3 start = somePose();
  const Vector3 axis = Vector3::UnitZ();
  const Ray pressed = ray(start.t + Vector3(-2, 0, 0), Vector3::UnitX());
  for (double d : {0.0149, 0.0151, -0.0149, -0.0151, 0.034, 0.036}) {
    SCOPED_TRACE(d);
    const Ray now = ray(pressed.origin + d * axis, Vector3::UnitX());
    const double moved = dragTranslate(start, axis, pressed, now, 0.01).t.z() - start.t.z();
    EXPECT_NEAR(moved, 0.01 * std::round(d / 0.01), 1e-12);
  }
  EXPECT_THROW(dragTranslate(start, axis, pressed, pressed, -0.01), std::invalid_argument);
  EXPECT_THROW(dragTranslate(start, Vector3(0, 0, 2), pressed, pressed), std::invalid_argument);
}

TEST(Gizmo, DragRotateTurnsByTheAngleOfTheHitPoint) {
  const SE3 start = somePose();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector3 axis = Vector3(u(rng), u(rng), u(rng)).normalized();
    // A point of the rotation plane, then that point turned by theta about the axis.
    Vector3 radial = Vector3(u(rng), u(rng), u(rng)).cross(axis).normalized() * 0.25;
    const double theta = 3.0 * u(rng);  // within (-pi, pi)
    const Vector3 p0 = start.t + radial;
    const Vector3 p1 = start.t + exp3(theta * axis) * radial;
    // Rays from the eye through both points (the plane is not seen edge-on from there).
    const Vector3 eye = start.t + 2.0 * axis + Vector3(0.3, -0.2, 0.1);
    const SE3 turned = dragRotate(start, axis, ray(eye, p0 - eye), ray(eye, p1 - eye));
    EXPECT_TRUE(turned.R.isApprox(exp3(theta * axis) * start.R, 1e-9)) << theta;
    EXPECT_LT((turned.t - start.t).norm(), 1e-15);
    EXPECT_TRUE(turned.R.allFinite());
  }
}

TEST(Gizmo, DragRotateSnapsToSteps) {
  const SE3 start = somePose();
  const Vector3 axis = Vector3::UnitZ();
  const Vector3 eye = start.t + Vector3(0, 0, 3);
  const Vector3 radial(0.2, 0, 0);
  const double step = M_PI / 36;  // 5 degrees
  for (double degrees : {7.4, 7.6, -7.4, -7.6, 92.0, 178.0}) {
    SCOPED_TRACE(degrees);
    const double theta = degrees * M_PI / 180.0;
    const Ray pressed = ray(eye, start.t + radial - eye);
    const Ray now = ray(eye, start.t + exp3(theta * axis) * radial - eye);
    const SE3 turned = dragRotate(start, axis, pressed, now, step);
    const double expected = step * std::round(theta / step);
    EXPECT_TRUE(turned.R.isApprox(exp3(expected * axis) * start.R, 1e-12));
  }
}

TEST(Gizmo, DegenerateRaysKeepThePose) {
  const SE3 start = somePose();
  const Vector3 axis = Vector3::UnitX();
  const Ray good = ray(start.t + Vector3(0.1, -2, 0.1), Vector3::UnitY());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Ray> bad = {Ray{start.t, Vector3::Zero()},
                                Ray{Vector3(nan, 0, 0), Vector3::UnitY()},
                                Ray{Vector3::Zero(), Vector3(inf, 0, 0)}};
  for (const Ray& b : bad) {
    for (const SE3& m : {dragTranslate(start, axis, good, b), dragTranslate(start, axis, b, good),
                         dragRotate(start, axis, good, b), dragRotate(start, axis, b, good)}) {
      EXPECT_TRUE(m.R.allFinite() && m.t.allFinite());
      EXPECT_TRUE(m.isApprox(start, 0.0));
    }
  }
  // Pressed looking along the translation axis: keep.
  const Ray alongAxis = ray(start.t - 2.0 * axis, axis);
  EXPECT_TRUE(dragTranslate(start, axis, alongAxis, good).isApprox(start, 0.0));
  // A current ray parallel to the drag plane (normal y): keep.
  const Ray inPlane = ray(start.t + Vector3(0, -1, 0), Vector3(1, 0, 1));
  EXPECT_TRUE(dragTranslate(start, axis, good, inPlane).isApprox(start, 0.0));
  // The rotation plane seen edge-on: the points closest to the centre, projected; no NaN.
  const Ray edgeOn0 = ray(start.t + Vector3(-2, 0.3, 0.0), Vector3::UnitX());
  const Ray edgeOn1 = ray(start.t + Vector3(0.3, -2, 0.05), Vector3::UnitY());
  const SE3 r = dragRotate(start, Vector3::UnitZ(), edgeOn0, edgeOn1);
  EXPECT_TRUE(r.R.allFinite());
  EXPECT_TRUE(r.R.isApprox(exp3(-M_PI / 2 * Vector3::UnitZ()) * start.R, 1e-12));
  // A ray through the rotation centre: keep.
  const Ray throughCentre = ray(start.t + Vector3(0, 0, 1), -Vector3::UnitZ());
  EXPECT_TRUE(dragRotate(start, Vector3::UnitZ(), good, throughCentre).isApprox(start, 0.0));
}

TEST(Gizmo, NodeHasSixHandlesAndAConstantScreenSize) {
  GizmoGeometry g;
  g.pose = somePose();
  g.localAxes = true;
  Camera camera;
  camera.eye = g.pose.t + Vector3(2, -2, 1.5);
  camera.target = g.pose.t;
  g.length = gizmoLength(camera, 300, g.pose.t, 90.0);
  // The arrow tip is 90 pixels from the origin in the image when seen side-on; here check
  // the world length against worldPerPixel.
  EXPECT_NEAR(g.length, 90.0 * worldPerPixel(camera, 300, g.pose.t), 1e-15);
  Camera farther = camera;
  farther.eye = g.pose.t + 2.0 * (camera.eye - g.pose.t);
  EXPECT_NEAR(gizmoLength(farther, 300, g.pose.t, 90.0), 2.0 * g.length, 1e-12);
  Gizmo gizmo(g);
  osg::ref_ptr<osg::MatrixTransform> node = gizmo.node();
  ASSERT_EQ(node->getNumChildren(), 6u);
  const char* names[6] = {"translate x", "translate y", "translate z",
                          "rotate x",    "rotate y",    "rotate z"};
  for (unsigned i = 0; i < 6; ++i) EXPECT_EQ(node->getChild(i)->getName(), names[i]);
  // The node maps the unit tip of arrow k to pose.t + L * axis k.
  for (int k = 0; k < 3; ++k) {
    const osg::Vec3d tip = osg::Vec3d(k == 0, k == 1, k == 2) * node->getMatrix();
    const Vector3 expected = g.pose.t + g.length * g.axis(k);
    EXPECT_LT((Vector3(tip.x(), tip.y(), tip.z()) - expected).norm(), 1e-12);
  }
  // Colours: x red, y green, z blue; the active one yellow.
  const auto colourOf = [&](unsigned i) {
    const auto* geometry = node->getChild(i)->asGeode()->getDrawable(0)->asGeometry();
    return (*static_cast<const osg::Vec4Array*>(geometry->getColorArray()))[0];
  };
  EXPECT_GT(colourOf(0).r(), 0.8f);
  EXPECT_GT(colourOf(1).g(), 0.6f);
  EXPECT_GT(colourOf(2).b(), 0.8f);
  EXPECT_GT(colourOf(5).b(), 0.8f);
  gizmo.setActive(GizmoHandle{GizmoKind::Rotate, 2});
  EXPECT_GT(colourOf(5).r(), 0.9f);
  EXPECT_GT(colourOf(5).g(), 0.8f);
  EXPECT_GT(colourOf(2).b(), 0.8f);
  // Hiding the rings masks them.
  g.rotate = false;
  gizmo.setGeometry(g);
  EXPECT_EQ(gizmo.node()->getChild(4)->getNodeMask(), 0u);
  EXPECT_NE(gizmo.node()->getChild(1)->getNodeMask(), 0u);
  g.length = 0.0;
  EXPECT_THROW(gizmo.setGeometry(g), std::invalid_argument);
}

TEST(Gizmo, DrawnArrowTipIsWhereThePickRayFindsIt) {
  // Rendered by OSMesa: the x arrow (red) is where projectToPixel puts it, and the ray through
  // that pixel finds the translate-x handle with a 4-pixel tolerance.
  GizmoGeometry g;
  g.pose = SE3::translation(Vector3(0.1, 0.0, 0.2));
  Camera camera;
  camera.eye = Vector3(1.5, -2.5, 1.8);
  camera.target = g.pose.t;
  const int width = 240, height = 180;
  g.length = gizmoLength(camera, height, g.pose.t, 60.0);
  Gizmo gizmo(g);
  OffscreenRenderer renderer(RenderOptions{width, height});
  const Image image = renderer.render(*gizmo.node(), camera);
  const Vector3 mid = g.pose.t + 0.5 * g.length * g.axis(0);
  const Vector2 px = *projectToPixel(camera, width, height, mid);
  bool red = false;
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const std::uint8_t* p = image.pixel(int(px.x()) + dx, int(px.y()) + dy);
      red = red || (p[0] > 180 && p[1] < 100 && p[2] < 100);
    }
  EXPECT_TRUE(red) << "no red arrow pixel near (" << px.x() << ", " << px.y() << ")";
  const Ray r = rayThroughPixel(camera, width, height, px.x(), px.y());
  const auto h = gizmo.handleAt(r, 4.0 * worldPerPixel(camera, height, g.pose.t));
  ASSERT_TRUE(h);
  EXPECT_EQ(*h, (GizmoHandle{GizmoKind::Translate, 0}));
}

}  // namespace
}  // namespace afford::render
