/// @file gizmo.hpp
/// A translate/rotate gizmo for moving objects and annotations in the viewport, Qt-free: its
/// OSG node, the hit test of its handles against a pick ray, and the drag math.
///
/// Geometry, in units of GizmoGeometry::length (L) from the gizmo origin: three arrows along
/// the axes (shaft from 0.15 L to 0.85 L, cone to the tip at L) and three rings of radius
/// 1.25 L, the ring of axis k in the plane of the two other axes (so the rings never cross the
/// arrows). Axes x, y, z in red, green, blue; the active handle in yellow. Drawn unlit and over
/// everything (no depth test). Keep it a constant size on screen by setting length from the
/// camera at each view change:
///
///     geometry.length = gizmoLength(camera, viewportHeight, geometry.pose.t);  // 90 pixels
///     gizmo.setGeometry(geometry);
///
/// A drag, from the mouse press to each move (rays from rayThroughPixel):
///
///     press:  handle = gizmo.handleAt(ray, 6 * worldPerPixel(camera, height, pose.t));
///             start = pose; pressed = ray;
///     move:   axis = gizmo.geometry().axis(handle->axis);
///             pose = handle->kind == GizmoKind::Translate
///                        ? dragTranslate(start, axis, pressed, ray, 0.01)      // 1 cm steps
///                        : dragRotate(start, axis, pressed, ray, M_PI / 36);   // 5 degrees
///
/// Thread safety: the free functions are pure; a Gizmo is used by one thread.
#pragma once

#include <osg/MatrixTransform>
#include <osg/ref_ptr>

#include <optional>

#include "afford/render/picking.hpp"

namespace afford::render {

enum class GizmoKind { Translate, Rotate };

/// One handle of the gizmo: an arrow (Translate) or a ring (Rotate) of axis 0, 1 or 2.
struct GizmoHandle {
  GizmoKind kind = GizmoKind::Translate;
  int axis = 0;
  bool operator==(const GizmoHandle& o) const { return kind == o.kind && axis == o.axis; }
};

/// Where the gizmo is and what it shows.
struct GizmoGeometry {
  SE3 pose;                ///< of the thing moved: the gizmo's origin is pose.t
  bool localAxes = false;  ///< the axes of pose.R; world axes otherwise
  double length = 0.1;     ///< L, metres; > 0 (gizmoLength keeps it constant on screen)
  bool translate = true;   ///< show the arrows
  bool rotate = true;      ///< show the rings
  /// The gizmo's axes as columns (world_R_gizmo): pose.R or the identity.
  Matrix3 axes() const { return localAxes ? pose.R : Matrix3::Identity(); }
  /// Axis k (0, 1, 2) in world coordinates, unit. Throws std::out_of_range otherwise.
  Vector3 axis(int k) const;
};

inline constexpr double kGizmoShaftStart = 0.15;  ///< times L
inline constexpr double kGizmoArrowTip = 1.0;     ///< times L
inline constexpr double kGizmoRingRadius = 1.25;  ///< times L

/// The length L that makes the gizmo at `origin` span `pixels` pixels on an image of
/// `height` pixels: pixels * worldPerPixel(camera, height, origin). Throws
/// std::invalid_argument as worldPerPixel does, or for pixels <= 0.
double gizmoLength(const Camera& camera, int height, const Vector3& origin, double pixels = 90.0);

/// The handle of `gizmo` under `ray`: the arrow shafts and cones (as segments from
/// kGizmoShaftStart L to kGizmoArrowTip L) and the rings whose distance to the ray is at most
/// `tolerance` (metres: pixels times worldPerPixel at the origin); the closest one wins, an
/// arrow on ties. Hidden kinds are not hit. nullopt when none is that close, or for a ray with
/// a non-finite value or a zero direction (treated as a miss). Throws std::invalid_argument
/// for a negative or NaN tolerance or a non-positive length.
std::optional<GizmoHandle> gizmoHandleAt(const GizmoGeometry& gizmo, const Ray& ray,
                                         double tolerance);

/// The pose after dragging the translation arrow of world axis `axis` (unit) from the ray at
/// the press to the ray now: the point of each ray on the drag plane (the plane that contains
/// the axis line through start.t and faces the pressed ray, fixed for the whole drag) is
/// projected onto the axis, and start moves by the difference of the two projections (so a
/// ray shifted by d along the axis moves the pose by d, and rays closest to the axis give the
/// closest points between the axis and the ray). With step > 0 the displacement is rounded to
/// a multiple of step (relative to start, not to a world grid). The rotation is unchanged.
/// Degenerate input keeps start: a ray with a non-finite value or a zero direction, a pressed
/// ray parallel to the axis (within 1e-6), a ray now parallel to the drag plane or meeting it
/// behind its origin. Throws std::invalid_argument for an axis that is not unit length (within
/// 1e-6) or a negative or non-finite step.
SE3 dragTranslate(const SE3& start, const Vector3& axis, const Ray& pressed, const Ray& now,
                  double step = 0.0);

/// The pose after dragging the rotation ring of world axis `axis` (unit) from the ray at the
/// press to the ray now: the signed angle about the axis from the pressed ray's point on the
/// ring's plane (through start.t, normal axis) to the current one, so rotating the pressed
/// point by theta about the axis gives a rotation of theta. The pose turns about the axis
/// line through start.t: R = exp(theta axis) start.R, start.t unchanged. A ray meeting the
/// plane at a grazing angle (|direction . axis| < 1e-3) or behind its origin uses its point
/// closest to start.t, projected onto the plane. With step > 0, theta is rounded to a multiple
/// of step. Degenerate input keeps start: a ray with a non-finite value or a zero direction, a
/// point on the axis (within 1e-9 m). Throws std::invalid_argument as dragTranslate does.
SE3 dragRotate(const SE3& start, const Vector3& axis, const Ray& pressed, const Ray& now,
               double step = 0.0);

/// The gizmo's OSG node, to add beside Scene::root() in the viewer's graph.
class Gizmo {
 public:
  /// Throws std::invalid_argument for a non-positive or non-finite length.
  explicit Gizmo(const GizmoGeometry& geometry = {});
  /// A MatrixTransform (named "gizmo") placing the unit gizmo: world_M_gizmo scaled by L. Its
  /// children are Geodes named "translate x", "translate y", "translate z", "rotate x",
  /// "rotate y", "rotate z" (hidden kinds have a node mask of 0).
  osg::ref_ptr<osg::MatrixTransform> node() const { return node_; }
  /// Moves, turns, scales the gizmo or shows other kinds. Throws as the constructor.
  void setGeometry(const GizmoGeometry& geometry);
  const GizmoGeometry& geometry() const { return geometry_; }
  /// Draws `handle` in yellow (the one being dragged or hovered); nullopt for none.
  void setActive(std::optional<GizmoHandle> handle);
  std::optional<GizmoHandle> active() const { return active_; }
  /// gizmoHandleAt(geometry(), ray, tolerance).
  std::optional<GizmoHandle> handleAt(const Ray& ray, double tolerance) const {
    return gizmoHandleAt(geometry_, ray, tolerance);
  }

 private:
  void rebuild();
  GizmoGeometry geometry_;
  std::optional<GizmoHandle> active_;
  osg::ref_ptr<osg::MatrixTransform> node_;
};

}  // namespace afford::render
