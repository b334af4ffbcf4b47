#include "afford/editor/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>
#include <stdexcept>

#include "afford/io/srdf.hpp"
#include "afford/model/finger_joints.hpp"
#include "cell_access.hpp"

namespace afford::editor {
namespace {

constexpr double kPi = 3.141592653589793;

const LinkDescription& linkOf(const RobotDescription& robot, const std::string& link) {
  const LinkDescription* l = robot.findLink(link);
  if (!l)
    throw std::invalid_argument("link '" + link + "' is not a link of '" + robot.name +
                                "' (its links: " + linkNames(robot) + ")");
  return *l;
}

const GeometryDescription& collisionOf(const LinkDescription& link, int geometry) {
  if (geometry < 0 || std::size_t(geometry) >= link.collisions.size())
    throw std::invalid_argument("collision geometry " + std::to_string(geometry) + " of link '" +
                                link.name + "' (it has " + std::to_string(link.collisions.size()) +
                                ")");
  return link.collisions[std::size_t(geometry)];
}

/// Convex hull of points in the plane (Andrew's monotone chain), counter-clockwise, without
/// collinear points. Returns indices into `points`.
std::vector<std::size_t> convexHull(const std::vector<Eigen::Vector2d>& points, double eps) {
  std::vector<std::size_t> order(points.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return points[a].x() < points[b].x() ||
           (points[a].x() == points[b].x() && points[a].y() < points[b].y());
  });
  const auto cross = [&](std::size_t o, std::size_t a, std::size_t b) {
    const Eigen::Vector2d oa = points[a] - points[o], ob = points[b] - points[o];
    return oa.x() * ob.y() - oa.y() * ob.x();
  };
  std::vector<std::size_t> hull(2 * order.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], order[i]) <= eps) --k;
    hull[k++] = order[i];
  }
  for (std::size_t i = order.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], order[i]) <= eps) --k;
    hull[k++] = order[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  return hull;
}

/// A unit vector orthogonal to n.
Vector3 orthogonal(const Vector3& n) {
  const Vector3 a = std::abs(n.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY();
  return (a - a.dot(n) * n).normalized();
}

ContactAnnotation polygonContact(const std::string& name, const std::string& link,
                                 const SE3& link_M_geometry, const std::vector<Vector3>& points) {
  ContactAnnotation c;
  c.name = name;
  c.link = link;
  std::vector<int> polygon;
  for (const Vector3& p : points) {
    polygon.push_back(int(c.points.size()));
    c.points.push_back(link_M_geometry.act(p));
  }
  c.polygons.push_back(polygon);
  return c;
}

ContactAnnotation boxFace(const Box& box, int face, const std::string& name,
                          const std::string& link, const SE3& origin) {
  if (face < 0 || face > 5)
    throw std::invalid_argument("box face " + std::to_string(face) +
                                " (0..5 for +x, -x, +y, -y, +z, -z)");
  const int a = face / 2;
  const double sign = face % 2 == 0 ? 1.0 : -1.0;
  const Vector3 half = box.size / 2;
  const Vector3 n = sign * Vector3::Unit(a);
  const Vector3 u = Vector3::Unit((a + 1) % 3);
  const Vector3 v = n.cross(u);  // (u, v, n) right-handed: counter-clockwise about n
  const double hu = half[(a + 1) % 3], hv = v.cwiseAbs().dot(half);
  const Vector3 c = n * half[a];
  return polygonContact(
      name, link, origin,
      {c + hu * u + hv * v, c - hu * u + hv * v, c - hu * u - hv * v, c + hu * u - hv * v});
}

ContactAnnotation cylinderCap(const Cylinder& cylinder, int face, const std::string& name,
                              const std::string& link, const SE3& origin) {
  if (face != 0 && face != 1)
    throw std::invalid_argument("cylinder face " + std::to_string(face) +
                                " (0: +z cap, 1: -z cap)");
  const double sign = face == 0 ? 1.0 : -1.0;
  std::vector<Vector3> points;
  constexpr int kSides = 32;
  for (int k = 0; k < kSides; ++k) {
    const double theta = sign * 2 * kPi * k / kSides;  // counter-clockwise about the cap normal
    points.emplace_back(cylinder.radius * std::cos(theta), cylinder.radius * std::sin(theta),
                        sign * cylinder.length / 2);
  }
  return polygonContact(name, link, origin, points);
}

ContactAnnotation meshFace(const Mesh& mesh, int face, const std::string& name,
                           const std::string& link, const SE3& origin,
                           const FaceContactOptions& options) {
  if (face < 0 || std::size_t(face) >= mesh.triangles.size())
    throw std::invalid_argument("triangle " + std::to_string(face) + " of mesh '" + mesh.source +
                                "' (it has " + std::to_string(mesh.triangles.size()) + ")");
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vector3& p : mesh.vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double extent = std::max((hi - lo).norm(), 1e-12);
  // Weld vertices that repeat (STL stores three per triangle) so triangles share edges.
  const double cell = options.weldTolerance * extent;
  std::map<std::array<long long, 3>, int> welded;
  std::vector<int> weldOf(mesh.vertices.size());
  std::vector<Vector3> vertices;
  for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
    const Vector3& p = mesh.vertices[k];
    const std::array<long long, 3> key = {std::llround(p.x() / cell), std::llround(p.y() / cell),
                                          std::llround(p.z() / cell)};
    const auto [it, added] = welded.emplace(key, int(vertices.size()));
    if (added) vertices.push_back(p);
    weldOf[k] = it->second;
  }
  std::vector<std::array<int, 3>> triangles;
  for (const auto& t : mesh.triangles)
    triangles.push_back({weldOf[t[0]], weldOf[t[1]], weldOf[t[2]]});
  const auto normalOf = [&](const std::array<int, 3>& t) {
    return Vector3((vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]));
  };
  const Vector3 n0raw = normalOf(triangles[std::size_t(face)]);
  if (n0raw.norm() < 1e-12 * extent * extent)
    throw std::invalid_argument("triangle " + std::to_string(face) + " of mesh '" + mesh.source +
                                "' is degenerate");
  const Vector3 n0 = n0raw.normalized();
  const double d0 = n0.dot(vertices[std::size_t(triangles[std::size_t(face)][0])]);
  const double planeTolerance = options.planeTolerance * extent;
  const double cosTolerance = std::cos(options.normalToleranceRadians);

  std::map<std::pair<int, int>, std::vector<std::size_t>> byEdge;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      const int a = triangles[t][e], b = triangles[t][(e + 1) % 3];
      byEdge[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  const auto inPlane = [&](std::size_t t) {
    const Vector3 n = normalOf(triangles[t]);
    if (n.norm() < 1e-12 * extent * extent || n.normalized().dot(n0) < cosTolerance) return false;
    for (int v : triangles[t])
      if (std::abs(n0.dot(vertices[std::size_t(v)]) - d0) > planeTolerance) return false;
    return true;
  };
  std::vector<char> seen(triangles.size(), 0);
  std::queue<std::size_t> open;
  open.push(std::size_t(face));
  seen[std::size_t(face)] = 1;
  std::set<int> region;
  while (!open.empty()) {
    const std::size_t t = open.front();
    open.pop();
    for (int e = 0; e < 3; ++e) {
      const int a = triangles[t][e], b = triangles[t][(e + 1) % 3];
      region.insert(a);
      for (std::size_t u : byEdge[{std::min(a, b), std::max(a, b)}])
        if (!seen[u] && inPlane(u)) {
          seen[u] = 1;
          open.push(u);
        }
    }
  }
  // Hull in the plane, with (u, v, n0) right-handed: counter-clockwise seen from outside,
  // the side the triangle's winding makes its normal point to.
  const Vector3 u = orthogonal(n0), v = n0.cross(u);
  std::vector<Vector3> members(region.size());
  std::vector<Eigen::Vector2d> flat;
  std::size_t k = 0;
  for (int index : region) {
    members[k++] = vertices[std::size_t(index)];
    flat.emplace_back(u.dot(members[k - 1]), v.dot(members[k - 1]));
  }
  const std::vector<std::size_t> hull = convexHull(flat, 1e-12 * extent * extent);
  std::vector<Vector3> points;
  for (std::size_t h : hull)  // projected onto the plane: the contact is exactly planar
    points.push_back(members[h] - (n0.dot(members[h]) - d0) * n0);
  return polygonContact(name, link, origin, points);
}

}  // namespace

ContactAnnotation contactFromFace(const CellPart& part, const std::string& link, int geometry,
                                  int face, const std::string& name,
                                  const FaceContactOptions& options) {
  if (name.empty()) throw std::invalid_argument("contact name '' (empty)");
  const RobotDescription robot = robotOf(part);
  const GeometryDescription& g = collisionOf(linkOf(robot, link), geometry);
  if (const auto* box = std::get_if<Box>(&g.shape))
    return boxFace(*box, face, name, link, g.origin);
  if (const auto* cylinder = std::get_if<Cylinder>(&g.shape))
    return cylinderCap(*cylinder, face, name, link, g.origin);
  if (const auto* mesh = std::get_if<MeshShape>(&g.shape)) {
    if (!mesh->mesh)
      throw std::invalid_argument("mesh '" + mesh->uri + "' of link '" + link + "' is not loaded");
    return meshFace(*mesh->mesh, face, name, link, g.origin, options);
  }
  throw std::invalid_argument("collision geometry " + std::to_string(geometry) + " of link '" +
                              link + "' is a sphere: it has no flat face");
}

double polygonArea(const ContactAnnotation& contact, Vector3* normal) {
  if (contact.polygons.empty())
    throw std::invalid_argument("contact '" + contact.name + "' has no polygon");
  Vector3 sum = Vector3::Zero();
  const auto& polygon = contact.polygons[0];
  for (std::size_t k = 0; k < polygon.size(); ++k)
    sum += contact.points.at(std::size_t(polygon[k]))
               .cross(contact.points.at(std::size_t(polygon[(k + 1) % polygon.size()])));
  if (normal) *normal = sum.norm() > 0 ? Vector3(sum.normalized()) : Vector3::Zero();
  return sum.norm() / 2;
}

namespace {

const char* const kFaceNames[] = {"px", "nx", "py", "ny", "pz", "nz"};
const char* const kAxisNames[] = {"x", "y", "z"};

HandleProposal proposal(const std::string& name, const std::string& link, const SE3& pose,
                        const DofMask& mask, const HandleSuggestionOptions& o,
                        std::string description) {
  HandleProposal p;
  p.handle.name = name;
  p.handle.link = link;
  p.handle.position = pose;
  p.handle.clearance = o.clearance;
  p.handle.mask = mask;
  p.description = std::move(description);
  return p;
}

/// x into the shape, y the closing direction, z = x × y.
Matrix3 frame(const Vector3& x, const Vector3& y) {
  Matrix3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = x.cross(y);
  return R;
}

void boxHandles(const Vector3& size, const SE3& geometry_M_box, const std::string& base,
                const std::string& link, const HandleSuggestionOptions& o,
                std::vector<HandleProposal>& out) {
  for (int face = 0; face < 6; ++face) {
    const int a = face / 2;
    const double sign = face % 2 == 0 ? 1.0 : -1.0;
    const double depth = std::min(o.depth, size[a] / 2);
    for (int b = 0; b < 3; ++b) {
      if (b == a || size[b] > o.maxOpening) continue;
      const Vector3 x = -sign * Vector3::Unit(a);
      const SE3 pose(frame(x, Vector3::Unit(b)), sign * (size[a] / 2 - depth) * Vector3::Unit(a));
      out.push_back(proposal(base + "_" + kFaceNames[face] + "_" + kAxisNames[b], link,
                             geometry_M_box * pose, {true, true, true, true, true, true}, o,
                             std::string("box face ") + (sign > 0 ? "+" : "-") + kAxisNames[a] +
                                 ", fingers across " + kAxisNames[b]));
    }
  }
}

}  // namespace

std::vector<HandleProposal> suggestHandles(const CellPart& part, const std::string& link,
                                           const HandleSuggestionOptions& o) {
  const RobotDescription robot = robotOf(part);
  const LinkDescription& l = linkOf(robot, link);
  std::vector<HandleProposal> out;
  for (std::size_t k = 0; k < l.collisions.size(); ++k) {
    const GeometryDescription& g = l.collisions[k];
    const std::string base = link + "_" + std::to_string(k);
    if (const auto* box = std::get_if<Box>(&g.shape)) {
      boxHandles(box->size, g.origin, base, link, o, out);
    } else if (const auto* mesh = std::get_if<MeshShape>(&g.shape)) {
      if (!mesh->mesh || mesh->mesh->vertices.empty()) continue;
      // A simple mesh is grasped like its bounding box.
      Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (const Vector3& p : mesh->mesh->vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      boxHandles(hi - lo, g.origin * SE3::translation((lo + hi) / 2), base, link, o, out);
    } else if (const auto* cylinder = std::get_if<Cylinder>(&g.shape)) {
      if (2 * cylinder->radius > o.maxOpening) continue;
      // Side: on the axis, so that the free rotation about it is a symmetry of the shape.
      out.push_back(proposal(
          base + "_side", link,
          g.origin * SE3(frame(-Vector3::UnitX(), Vector3::UnitY()), Vector3::Zero()),
          {true, true, true, true, true, false}, o, "cylinder side, free rotation about its axis"));
      for (const double sign : {1.0, -1.0}) {
        const double depth = std::min(o.depth, cylinder->length / 2);
        const SE3 pose(frame(-sign * Vector3::UnitZ(), Vector3::UnitX()),
                       sign * (cylinder->length / 2 - depth) * Vector3::UnitZ());
        out.push_back(proposal(base + (sign > 0 ? "_cap_pz" : "_cap_nz"), link, g.origin * pose,
                               {true, true, true, false, true, true}, o,
                               std::string("cylinder cap ") + (sign > 0 ? "+z" : "-z") +
                                   ", free rotation about the approach"));
      }
    } else if (const auto* sphere = std::get_if<Sphere>(&g.shape)) {
      if (2 * sphere->radius > o.maxOpening) continue;
      out.push_back(proposal(base + "_sphere", link, g.origin,
                             {true, true, true, false, false, false}, o,
                             "sphere centre, every rotation free"));
    }
  }
  return out;
}

std::vector<FingerJoint> suggestFingers(const CellPart& part, const std::string& link) {
  const RobotDescription robot = robotOf(part);
  checkLink(robot, link, "part '" + part.prefix + "'");
  const SemanticDescription semantics =
      part.source.srdf.empty() ? SemanticDescription()
                               : parseSrdfString(part.source.srdf, part.source.srdfName);
  return fingerJointsOf(robot, semantics, link);
}

}  // namespace afford::editor
