/// @file picking.hpp
/// Picking without a GL context: the world ray through a pixel of a Camera, and exact ray
/// casting against a Model's **collision** geometry (boxes, cylinders, spheres, meshes) at a
/// configuration. A hit names the part, the link, the index of the geometry among that link's
/// collision geometries and the face, exactly as editor::contactFromFace takes them, so that a
/// face pick turns into a contact surface:
///
///     const Ray ray = rayThroughPixel(camera, width, height, x + 0.5, y + 0.5);
///     if (const auto hit = scene.pick(ray); hit && hit->face >= 0)
///       for (const CellPart& part : cellDescription.parts)
///         if (part.prefix == hit->part)
///           contact = editor::contactFromFace(part, hit->link, hit->geometry, hit->face, name);
///
/// How a geometry maps to (part, link, geometry): ModelBuilder names collision geometry
/// "<part prefix>/<link>/collision_<k>", k counting the link's <collision> elements from 0,
/// and attaches it to the link's body frame (GeometryObject::body, whose Frame::part indexes
/// Model::parts). So `part` is Model::parts[frame.part].prefix, `link` is the body frame's name
/// without "<prefix>/", and `geometry` is k: the rank of the geometry among the
/// Model::collisionGeometries of the same body (the builder adds them in order), which
/// pickCollision checks against the name's suffix. A body frame outside any part (part -1) has
/// an empty `part` and its whole name as `link`.
///
/// Thread safety: pure functions of their arguments; concurrent calls are safe.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>

#include "afford/model/model.hpp"
#include "afford/render/camera.hpp"

namespace afford::render {

using Vector2 = Eigen::Vector2d;

/// A half line in world coordinates: the points origin + s * direction, s >= 0.
struct Ray {
  Vector3 origin = Vector3::Zero();
  Vector3 direction = Vector3::UnitX();  ///< unit length
  Vector3 at(double s) const { return origin + s * direction; }
};

/// The ray through the image point (px, py) of a width x height image drawn by `camera`, as
/// the OffscreenRenderer and the studio viewport project (OSG lookAt, perspective or
/// orthographic projection with aspect width/height). Image coordinates are continuous: (0, 0)
/// is the top-left corner of the image, x to the right, y down, and pixel (i, j) covers
/// [i, i + 1) x [j, j + 1), so its centre is (i + 0.5, j + 0.5). Points outside the image are
/// allowed. Perspective: the ray starts at the eye; orthographic: on the plane through the eye
/// facing the view direction, along the view direction.
/// Throws std::invalid_argument for a non-positive size, a non-finite (px, py), or a camera the
/// renderer rejects (non-finite values, eye == target, up parallel to the view direction, a
/// field of view outside (0, 180), a non-positive orthographic half height).
Ray rayThroughPixel(const Camera& camera, int width, int height, double px, double py);

/// The image point (continuous coordinates, as rayThroughPixel takes them) where `world`
/// appears, or nullopt when it is not in front of the eye (perspective) or of the eye plane
/// (orthographic). Throws std::invalid_argument as rayThroughPixel does.
std::optional<Vector2> projectToPixel(const Camera& camera, int width, int height,
                                      const Vector3& world);

/// The world length that one pixel spans at the depth of `at` in an image of `height` pixels
/// (orthographic: the same everywhere; perspective: proportional to the depth, and that of a
/// point 1e-6 m in front of the eye for points at or behind it). Used to keep gizmos at a
/// constant size on screen and to turn a pick tolerance in pixels into metres.
/// Throws std::invalid_argument as rayThroughPixel does.
double worldPerPixel(const Camera& camera, int height, const Vector3& at);

/// A ray hit on a collision geometry.
struct PickHit {
  FrameIndex frame = -1;  ///< the body frame the geometry is attached to
  std::string part;       ///< the part's prefix, e.g. "box" (empty outside any part)
  std::string link;       ///< the link name as in the part's URDF, e.g. "base_link"
  /// Index of the geometry among the link's collision geometries (<collision> order), as
  /// contactFromFace takes it.
  int geometry = -1;
  /// Index into Model::collisionGeometries.
  int modelGeometry = -1;
  /// As contactFromFace takes it: for a Box 0..5 = +x, -x, +y, -y, +z, -z; for a Cylinder
  /// 0 = +z cap, 1 = -z cap and -1 for the side; for a mesh the index of the triangle in
  /// Mesh::triangles; -1 for a sphere.
  int face = -1;
  Vector3 point = Vector3::Zero();   ///< world
  Vector3 normal = Vector3::Zero();  ///< world, unit, out of the shape (mesh: by winding)
  double distance = 0.0;             ///< along the ray, metres
};

/// Returns true for the parts (index into Model::parts) to consider; parts it rejects are
/// skipped. Geometry outside any part is passed -1.
using PartFilter = std::function<bool(int part)>;

/// The nearest hit of `ray` on the collision geometry of `model`, each geometry at its world
/// pose data.oMi[geometry.parentJoint] * geometry.placement (so `data` must hold forward
/// kinematics of the configuration to pick in: forwardKinematics or framesForwardKinematics;
/// precondition: made for `model`).
/// Exact tests: slabs for boxes (the face entered), the side and both caps for cylinders
/// (axis z), the quadratic for spheres, Möller–Trumbore for every non-degenerate mesh
/// triangle (mesh vertices already carry the URDF scale, MeshShape::scale). Primitives are hit
/// from outside only: a ray that starts inside a box, cylinder or sphere does not hit it.
/// Mesh triangles are hit from both sides (CAD meshes are not always consistently wound); the
/// normal is that of the winding (counter-clockwise seen from outside). Hits at distances
/// beyond maxDistance are ignored; ties go to the lower geometry index.
/// Throws std::invalid_argument for a ray with a non-finite value or a direction that is not
/// unit length (within 1e-6), or a maxDistance that is NaN or negative.
/// Complexity: linear in the number of geometries and mesh triangles (no acceleration
/// structure: meant for clicks, not per-frame hover over large meshes).
std::optional<PickHit> pickCollision(const Model& model, const Data& data, const Ray& ray,
                                     double maxDistance = std::numeric_limits<double>::infinity(),
                                     const PartFilter& accept = {});

}  // namespace afford::render
