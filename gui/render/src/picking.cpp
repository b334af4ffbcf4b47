#include "afford/render/picking.hpp"

#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "afford/render/camera.hpp"

namespace afford::render {
namespace {

// The eye's axes as OSG's lookAt builds them: forward, right (forward x up) and the image's
// up (right x forward).
struct EyeAxes {
  Vector3 forward, right, up;
};

EyeAxes eyeAxes(const Camera& c) {
  EyeAxes a;
  a.forward = (c.target - c.eye).normalized();
  a.right = a.forward.cross(c.up).normalized();
  a.up = a.right.cross(a.forward);
  return a;
}

void checkSize(int width, int height, const char* what) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument(std::string(what) + ": image size " + std::to_string(width) + "x" +
                                std::to_string(height) + ", expected positive sizes");
}

void checkRay(const Ray& ray) {
  if (!ray.origin.allFinite() || !ray.direction.allFinite() ||
      !(std::abs(ray.direction.norm() - 1.0) <= 1e-6)) {
    std::ostringstream os;
    os << "pick ray: origin (" << ray.origin.transpose() << "), direction ("
       << ray.direction.transpose() << "): expected finite values and a unit direction";
    throw std::invalid_argument(os.str());
  }
}

// A candidate hit in the frame of the shape: ray parameter, local normal, face.
struct LocalHit {
  double distance = std::numeric_limits<double>::infinity();
  Vector3 normal = Vector3::Zero();
  int face = -1;
};

// Slab test: the face through which the ray enters the box (half sides h, centred).
std::optional<LocalHit> hitBox(const Vector3& o, const Vector3& d, const Vector3& h) {
  double enter = -std::numeric_limits<double>::infinity();
  double leave = std::numeric_limits<double>::infinity();
  int enterFace = -1;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < -h[i] || o[i] > h[i]) return std::nullopt;
      continue;
    }
    // Entering through -h[i] when moving up the axis (face 2i + 1), through +h[i] otherwise.
    const double near = ((d[i] > 0.0 ? -h[i] : h[i]) - o[i]) / d[i];
    const double far = ((d[i] > 0.0 ? h[i] : -h[i]) - o[i]) / d[i];
    if (near > enter) {
      enter = near;
      enterFace = 2 * i + (d[i] > 0.0 ? 1 : 0);
    }
    leave = std::min(leave, far);
  }
  if (enterFace < 0 || !(enter <= leave) || enter < 0.0) return std::nullopt;
  LocalHit hit;
  hit.distance = enter;
  hit.face = enterFace;
  hit.normal = Vector3::Zero();
  hit.normal[enterFace / 2] = enterFace % 2 == 0 ? 1.0 : -1.0;
  return hit;
}

// Smallest root >= 0 of a s^2 + 2 b s + c = 0 for an outside origin (c > 0), if any.
std::optional<double> entryRoot(double a, double b, double c) {
  if (!(a > 0.0) || !(c > 0.0)) return std::nullopt;
  const double disc = b * b - a * c;
  if (disc < 0.0) return std::nullopt;
  const double s = (-b - std::sqrt(disc)) / a;
  if (s < 0.0) return std::nullopt;
  return s;
}

// Cylinder of axis z, centred: the side (face -1) or a cap (0: +z, 1: -z), entered from outside.
std::optional<LocalHit> hitCylinder(const Vector3& o, const Vector3& d, double radius,
                                    double length) {
  const double h = 0.5 * length, r2 = radius * radius;
  const bool insideSide = o.x() * o.x() + o.y() * o.y() <= r2;
  const bool insideCaps = std::abs(o.z()) <= h;
  if (insideSide && insideCaps) return std::nullopt;  // starts inside
  std::optional<LocalHit> best;
  // Caps: entered when moving towards the body from beyond the cap's plane.
  for (int face = 0; face < 2; ++face) {
    const double z = face == 0 ? h : -h;
    const bool beyond = face == 0 ? o.z() > h : o.z() < -h;
    if (!beyond || d.z() == 0.0) continue;
    const double s = (z - o.z()) / d.z();
    if (s < 0.0) continue;
    const Vector3 p = o + s * d;
    if (p.x() * p.x() + p.y() * p.y() > r2) continue;
    LocalHit hit;
    hit.distance = s;
    hit.face = face;
    hit.normal = Vector3(0, 0, face == 0 ? 1.0 : -1.0);
    if (!best || hit.distance < best->distance) best = hit;
  }
  // Side: the entry root of the infinite cylinder, within the caps.
  if (!insideSide) {
    const double a = d.x() * d.x() + d.y() * d.y();
    const double b = o.x() * d.x() + o.y() * d.y();
    const double c = o.x() * o.x() + o.y() * o.y() - r2;
    if (const auto s = entryRoot(a, b, c)) {
      const Vector3 p = o + *s * d;
      if (std::abs(p.z()) <= h && (!best || *s < best->distance)) {
        LocalHit hit;
        hit.distance = *s;
        hit.face = -1;
        hit.normal = Vector3(p.x(), p.y(), 0.0).normalized();
        best = hit;
      }
    }
  }
  return best;
}

std::optional<LocalHit> hitSphere(const Vector3& o, const Vector3& d, double radius) {
  const auto s = entryRoot(d.squaredNorm(), o.dot(d), o.squaredNorm() - radius * radius);
  if (!s) return std::nullopt;
  LocalHit hit;
  hit.distance = *s;
  hit.normal = (o + *s * d).normalized();
  hit.face = -1;
  return hit;
}

// Möller–Trumbore on every non-degenerate triangle, both sides; the nearest (lowest index on
// ties).
std::optional<LocalHit> hitMesh(const Vector3& o, const Vector3& d, const Mesh& mesh) {
  std::optional<LocalHit> best;
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const Eigen::Vector3i& t = mesh.triangles[k];
    const Vector3& a = mesh.vertices.at(std::size_t(t[0]));
    const Vector3 e1 = mesh.vertices.at(std::size_t(t[1])) - a;
    const Vector3 e2 = mesh.vertices.at(std::size_t(t[2])) - a;
    const Vector3 n = e1.cross(e2);
    const double area2 = n.norm();
    if (!(area2 > 0.0)) continue;  // degenerate: no plane
    const Vector3 p = d.cross(e2);
    const double det = e1.dot(p);
    // Parallel to the triangle's plane (relative to the edges' lengths): no single point.
    if (std::abs(det) <= 1e-12 * area2) continue;
    const double inv = 1.0 / det;
    const Vector3 s = o - a;
    const double u = s.dot(p) * inv;
    if (u < 0.0 || u > 1.0) continue;
    const Vector3 q = s.cross(e1);
    const double v = d.dot(q) * inv;
    if (v < 0.0 || u + v > 1.0) continue;
    const double distance = e2.dot(q) * inv;
    if (distance < 0.0) continue;
    if (!best || distance < best->distance) {
      LocalHit hit;
      hit.distance = distance;
      hit.normal = n / area2;
      hit.face = int(k);
      best = hit;
    }
  }
  return best;
}

// "<prefix>/<link>/collision_<k>" -> k, or -1 when the name does not end that way.
[[maybe_unused]] int collisionSuffix(const std::string& name) {
  const std::string tag = "/collision_";
  const auto at = name.rfind(tag);
  if (at == std::string::npos || at + tag.size() == name.size()) return -1;
  int k = 0;
  for (std::size_t i = at + tag.size(); i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    k = 10 * k + (name[i] - '0');
  }
  return k;
}

}  // namespace

Ray rayThroughPixel(const Camera& camera, int width, int height, double px, double py) {
  checkCamera(camera);
  checkSize(width, height, "rayThroughPixel");
  if (!std::isfinite(px) || !std::isfinite(py)) {
    std::ostringstream os;
    os << "rayThroughPixel: image point (" << px << ", " << py << ") is not finite";
    throw std::invalid_argument(os.str());
  }
  const EyeAxes a = eyeAxes(camera);
  const double aspect = double(width) / height;
  // Normalized device coordinates: x in [-1, 1] left to right, y in [-1, 1] bottom to top.
  const double x = 2.0 * px / width - 1.0;
  const double y = 1.0 - 2.0 * py / height;
  Ray ray;
  if (camera.projection == Projection::Perspective) {
    const double tanHalf = std::tan(0.5 * camera.verticalFovDegrees * M_PI / 180.0);
    ray.origin = camera.eye;
    ray.direction = (a.forward + x * tanHalf * aspect * a.right + y * tanHalf * a.up).normalized();
  } else {
    const double h = camera.orthoHalfHeight;
    ray.origin = camera.eye + x * h * aspect * a.right + y * h * a.up;
    ray.direction = a.forward;
  }
  return ray;
}

std::optional<Vector2> projectToPixel(const Camera& camera, int width, int height,
                                      const Vector3& world) {
  checkCamera(camera);
  checkSize(width, height, "projectToPixel");
  if (!world.allFinite()) throw std::invalid_argument("projectToPixel: the point is not finite");
  const EyeAxes a = eyeAxes(camera);
  const double aspect = double(width) / height;
  const Vector3 rel = world - camera.eye;
  const double depth = rel.dot(a.forward);
  double x = 0.0, y = 0.0;
  if (camera.projection == Projection::Perspective) {
    if (!(depth > 0.0)) return std::nullopt;
    const double tanHalf = std::tan(0.5 * camera.verticalFovDegrees * M_PI / 180.0);
    x = rel.dot(a.right) / (depth * tanHalf * aspect);
    y = rel.dot(a.up) / (depth * tanHalf);
  } else {
    if (depth < 0.0) return std::nullopt;
    x = rel.dot(a.right) / (camera.orthoHalfHeight * aspect);
    y = rel.dot(a.up) / camera.orthoHalfHeight;
  }
  return Vector2(0.5 * (x + 1.0) * width, 0.5 * (1.0 - y) * height);
}

double worldPerPixel(const Camera& camera, int height, const Vector3& at) {
  checkCamera(camera);
  checkSize(1, height, "worldPerPixel");
  if (!at.allFinite()) throw std::invalid_argument("worldPerPixel: the point is not finite");
  if (camera.projection == Projection::Orthographic) return 2.0 * camera.orthoHalfHeight / height;
  const double depth = std::max(1e-6, (at - camera.eye).dot(eyeAxes(camera).forward));
  return 2.0 * depth * std::tan(0.5 * camera.verticalFovDegrees * M_PI / 180.0) / height;
}

std::optional<PickHit> pickCollision(const Model& model, const Data& data, const Ray& ray,
                                     double maxDistance, const PartFilter& accept) {
  checkRay(ray);
  if (!(maxDistance >= 0.0))
    throw std::invalid_argument("pickCollision: maxDistance is " + std::to_string(maxDistance) +
                                ", expected a non-negative distance");
  assert(data.oMi.size() == model.joints.size());
  std::optional<PickHit> best;
  std::vector<int> rankInBody(model.frames.size(), 0);
  for (std::size_t gi = 0; gi < model.collisionGeometries.size(); ++gi) {
    const GeometryObject& g = model.collisionGeometries[gi];
    assert(g.body >= 0 && std::size_t(g.body) < model.frames.size());
    const int rank = rankInBody[std::size_t(g.body)]++;
    const Frame& body = model.frames[std::size_t(g.body)];
    if (accept && !accept(body.part)) continue;
    const SE3 worldMgeometry = data.oMi.at(std::size_t(g.parentJoint)) * g.placement;
    const Vector3 o = worldMgeometry.actInv(ray.origin);
    const Vector3 d = worldMgeometry.R.transpose() * ray.direction;
    std::optional<LocalHit> hit;
    if (const auto* box = std::get_if<Box>(&g.shape))
      hit = hitBox(o, d, 0.5 * box->size);
    else if (const auto* cylinder = std::get_if<Cylinder>(&g.shape))
      hit = hitCylinder(o, d, cylinder->radius, cylinder->length);
    else if (const auto* sphere = std::get_if<Sphere>(&g.shape))
      hit = hitSphere(o, d, sphere->radius);
    else if (const auto* mesh = std::get_if<MeshShape>(&g.shape); mesh && mesh->mesh)
      hit = hitMesh(o, d, *mesh->mesh);
    if (!hit || hit->distance > maxDistance || (best && hit->distance >= best->distance)) continue;
    PickHit out;
    out.frame = g.body;
    out.modelGeometry = int(gi);
    out.geometry = rank;
    // The builder's naming, "<prefix>/<link>/collision_<k>": k is the rank in the body.
    assert(collisionSuffix(g.name) < 0 || collisionSuffix(g.name) == rank);
    if (body.part >= 0) {
      out.part = model.parts.at(std::size_t(body.part)).prefix;
      const std::string head = out.part + "/";
      out.link =
          body.name.compare(0, head.size(), head) == 0 ? body.name.substr(head.size()) : body.name;
    } else {
      out.link = body.name;
    }
    out.face = hit->face;
    out.distance = hit->distance;
    out.point = ray.at(hit->distance);
    out.normal = worldMgeometry.R * hit->normal;
    best = std::move(out);
  }
  return best;
}

}  // namespace afford::render
