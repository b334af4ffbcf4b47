#include "convex_hull.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace afford::collision_detail {

namespace {

struct Face {
  int v[3];
  Vector3 normal;  // outward, unit
  double offset;   // normal · x = offset on the plane
  std::vector<int> outside;
  bool alive = true;
};

std::uint64_t edgeKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

class Quickhull {
 public:
  Quickhull(const std::vector<Vector3>& p, double eps) : p_(p), eps_(eps) {}

  // False when the points span no volume.
  bool run() {
    int t[4];
    if (!initialTetrahedron(t)) return false;
    const Vector3 inside = 0.25 * (p_[t[0]] + p_[t[1]] + p_[t[2]] + p_[t[3]]);
    const int faces[4][3] = {
        {t[0], t[1], t[2]}, {t[0], t[1], t[3]}, {t[0], t[2], t[3]}, {t[1], t[2], t[3]}};
    for (const auto& f : faces) {
      int a = f[0], b = f[1], c = f[2];
      if (((p_[b] - p_[a]).cross(p_[c] - p_[a])).dot(inside - p_[a]) > 0) std::swap(b, c);
      addFace(a, b, c);
    }
    std::vector<int> all;
    for (int i = 0; i < static_cast<int>(p_.size()); ++i)
      if (i != t[0] && i != t[1] && i != t[2] && i != t[3]) all.push_back(i);
    assign(all, 0);
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      if (!faces_[f].alive || faces_[f].outside.empty()) continue;
      addPoint(static_cast<int>(f));  // replaces face f; the new faces come after it
    }
    return true;
  }

  std::vector<int> vertices() const {
    std::vector<int> v;
    for (const Face& f : faces_)
      if (f.alive) v.insert(v.end(), f.v, f.v + 3);
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  }

  // A closed surface (every edge has its twin) with every point on the inner side of every
  // face plane, up to eps: then the faces' planes bound exactly the hull of the vertices.
  bool closedAndConvex(double& maxAbove) const {
    maxAbove = 0.0;
    for (const Face& f : faces_) {
      if (!f.alive) continue;
      for (int k = 0; k < 3; ++k) {
        const auto it = edges_.find(edgeKey(f.v[(k + 1) % 3], f.v[k]));
        if (it == edges_.end() || !faces_[it->second].alive) return false;
      }
      for (const Vector3& x : p_) maxAbove = std::max(maxAbove, f.normal.dot(x) - f.offset);
    }
    return maxAbove <= 10 * eps_;
  }

 private:
  double above(const Face& f, int i) const { return f.normal.dot(p_[i]) - f.offset; }

  bool initialTetrahedron(int t[4]) {
    const int n = static_cast<int>(p_.size());
    if (n < 4) return false;
    // Two extreme points on the widest axis, the farthest from their line, the farthest
    // from their plane.
    int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) {
        if (p_[i][a] < p_[lo[a]][a]) lo[a] = i;
        if (p_[i][a] > p_[hi[a]][a]) hi[a] = i;
      }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (p_[hi[a]][a] - p_[lo[a]][a] > p_[hi[axis]][axis] - p_[lo[axis]][axis]) axis = a;
    t[0] = lo[axis];
    t[1] = hi[axis];
    const Vector3 dir = p_[t[1]] - p_[t[0]];
    if (dir.norm() <= eps_) return false;
    double best = 0;
    t[2] = -1;
    for (int i = 0; i < n; ++i) {
      const double d = dir.cross(p_[i] - p_[t[0]]).norm() / dir.norm();
      if (d > best) best = d, t[2] = i;
    }
    if (t[2] < 0 || best <= eps_) return false;
    const Vector3 normal = dir.cross(p_[t[2]] - p_[t[0]]).normalized();
    best = 0;
    t[3] = -1;
    for (int i = 0; i < n; ++i) {
      const double d = std::abs(normal.dot(p_[i] - p_[t[0]]));
      if (d > best) best = d, t[3] = i;
    }
    return t[3] >= 0 && best > eps_;
  }

  int addFace(int a, int b, int c) {
    Face f;
    f.v[0] = a, f.v[1] = b, f.v[2] = c;
    f.normal = (p_[b] - p_[a]).cross(p_[c] - p_[a]).normalized();
    f.offset = f.normal.dot(p_[a]);
    const int id = static_cast<int>(faces_.size());
    faces_.push_back(std::move(f));
    for (int k = 0; k < 3; ++k) edges_[edgeKey(faces_[id].v[k], faces_[id].v[(k + 1) % 3])] = id;
    return id;
  }

  // Gives each point to the first face from `from` on that it lies above; drops the others
  // (inside the hull built so far).
  void assign(const std::vector<int>& points, std::size_t from) {
    for (int i : points)
      for (std::size_t f = from; f < faces_.size(); ++f)
        if (faces_[f].alive && above(faces_[f], i) > eps_) {
          faces_[f].outside.push_back(i);
          break;
        }
  }

  void addPoint(int start) {
    const Face& s = faces_[start];
    int apex = s.outside.front();
    for (int i : s.outside)
      if (above(s, i) > above(s, apex)) apex = i;
    // The faces the apex sees, grown from `start` across edges; the horizon is where a seen
    // face meets an unseen one.
    std::vector<int> seen{start}, stack{start};
    std::vector<char> visited(faces_.size(), 0);
    visited[start] = 1;
    std::vector<std::pair<int, int>> horizon;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int a = faces_[f].v[k], b = faces_[f].v[(k + 1) % 3];
        const int g = edges_.at(edgeKey(b, a));
        if (visited[g]) continue;
        if (above(faces_[g], apex) > eps_) {
          visited[g] = 1;
          seen.push_back(g);
          stack.push_back(g);
        }
      }
    }
    for (int f : seen)
      for (int k = 0; k < 3; ++k) {
        const int a = faces_[f].v[k], b = faces_[f].v[(k + 1) % 3];
        if (!visited[edges_.at(edgeKey(b, a))]) horizon.emplace_back(a, b);
      }
    std::vector<int> orphans;
    for (int f : seen) {
      faces_[f].alive = false;
      for (int i : faces_[f].outside)
        if (i != apex) orphans.push_back(i);
      faces_[f].outside.clear();
      faces_[f].outside.shrink_to_fit();
    }
    const std::size_t first = faces_.size();
    for (const auto& [a, b] : horizon) addFace(a, b, apex);
    assign(orphans, first);
  }

  const std::vector<Vector3>& p_;
  const double eps_;
  std::vector<Face> faces_;
  std::unordered_map<std::uint64_t, int> edges_;  // directed edge → the face it bounds
};

}  // namespace

HullPoints convexHull(const std::vector<Vector3>& points) {
  HullPoints out;
  double scale = 0.0;
  for (const Vector3& x : points) scale = std::max(scale, x.cwiseAbs().maxCoeff());
  const double eps = 1e-10 * std::max(scale, 1e-3);
  Quickhull hull(points, eps);
  double maxAbove = 0.0;
  if (!hull.run() || !hull.closedAndConvex(maxAbove)) {
    out.vertices = points;
    return out;
  }
  for (int i : hull.vertices()) out.vertices.push_back(points[i]);
  // A point at most maxAbove outside every face plane lies within maxAbove / sin(θ/2) of the
  // hull at an edge of dihedral angle θ; bounding that by a multiple keeps the bound valid for
  // the slivers quickhull can leave (eps is 1e-10 of the size: the inflation is negligible).
  out.inflation = 1e3 * maxAbove;
  return out;
}

Vector3 ConvexShape::support(const Vector3& d) const {
  switch (kind) {
    case Kind::Box:
      return {d.x() >= 0 ? half.x() : -half.x(), d.y() >= 0 ? half.y() : -half.y(),
              d.z() >= 0 ? half.z() : -half.z()};
    case Kind::Sphere: {
      const double n = d.norm();
      return n > 0 ? Vector3(radius / n * d) : Vector3(radius, 0, 0);
    }
    case Kind::Cylinder: {
      const double r = std::hypot(d.x(), d.y());
      const double z = d.z() >= 0 ? halfLength : -halfLength;
      return r > 0 ? Vector3(radius / r * d.x(), radius / r * d.y(), z) : Vector3(0, 0, z);
    }
    case Kind::Points: {
      const std::vector<Vector3>& v = points->vertices;
      std::size_t best = 0;
      double bestDot = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < v.size(); ++i) {
        const double s = v[i].dot(d);
        if (s > bestDot) bestDot = s, best = i;
      }
      return v[best];
    }
  }
  return Vector3::Zero();
}

namespace {

// A GJK simplex: up to four points of the Minkowski difference.
struct Simplex {
  Vector3 p[4];
  int n = 0;
};

// The point of conv(simplex) nearest the origin; the simplex is reduced to the vertices whose
// face holds it. Brute force over the (at most 15) faces of the simplex: the nearest point is
// the projection onto the affine hull of the face in whose relative interior it lies, and it is
// the nearest of those projections that lie inside their face (barycentric coordinates >= 0).
// Returns false when the origin is inside a full tetrahedron. No heap: GJK calls this for every
// pair of every configuration of a path.
bool nearestToOrigin(Simplex& s, Vector3& nearest) {
  double best = std::numeric_limits<double>::infinity();
  int bestMask = 0;
  Vector3 bestPoint = Vector3::Zero();
  for (int mask = 1; mask < (1 << s.n); ++mask) {
    int idx[4] = {0, 0, 0, 0}, k = 0;
    for (int i = 0; i < s.n; ++i)
      if (mask & (1 << i)) idx[k++] = i;
    const Vector3& p0 = s.p[idx[0]];
    Vector3 x = p0;
    if (k == 2) {
      const Vector3 e = s.p[idx[1]] - p0;
      const double ee = e.squaredNorm();
      if (!(ee > 0.0)) continue;
      const double t = -p0.dot(e) / ee;
      if (t < 0.0 || t > 1.0) continue;
      x = p0 + t * e;
    } else if (k == 3) {
      const Vector3 e1 = s.p[idx[1]] - p0, e2 = s.p[idx[2]] - p0;
      const double a = e1.squaredNorm(), b = e1.dot(e2), c = e2.squaredNorm();
      const double det = a * c - b * b;
      if (!(det > 1e-24 * (a + c) * (a + c))) continue;  // a degenerate triangle
      const double r1 = -p0.dot(e1), r2 = -p0.dot(e2);
      const double mu1 = (r1 * c - r2 * b) / det, mu2 = (a * r2 - b * r1) / det;
      if (mu1 < 0.0 || mu2 < 0.0 || mu1 + mu2 > 1.0) continue;
      x = p0 + mu1 * e1 + mu2 * e2;
    } else if (k == 4) {
      const Vector3 e1 = s.p[idx[1]] - p0, e2 = s.p[idx[2]] - p0, e3 = s.p[idx[3]] - p0;
      const double det = e1.dot(e2.cross(e3));
      const double scale = e1.squaredNorm() + e2.squaredNorm() + e3.squaredNorm();
      if (!(det * det > 1e-24 * scale * scale * scale)) continue;  // a flat tetrahedron
      // Cramer: e1 mu1 + e2 mu2 + e3 mu3 = -p0.
      const Vector3 r = -p0;
      const double mu1 = r.dot(e2.cross(e3)) / det, mu2 = e1.dot(r.cross(e3)) / det,
                   mu3 = e1.dot(e2.cross(r)) / det;
      if (mu1 < 0.0 || mu2 < 0.0 || mu3 < 0.0 || mu1 + mu2 + mu3 > 1.0) continue;
      return false;  // the origin is inside the tetrahedron
    }
    const double d = x.squaredNorm();
    if (d < best) best = d, bestMask = mask, bestPoint = x;
  }
  int kept = 0;
  for (int i = 0; i < s.n; ++i)
    if (bestMask & (1 << i)) s.p[kept++] = s.p[i];
  s.n = kept;
  nearest = bestPoint;
  return true;
}

}  // namespace

double distanceLowerBound(const ConvexShape& a, const Matrix3& Ra, const Vector3& ta,
                          const ConvexShape& b, const Matrix3& Rb, const Vector3& tb,
                          double absolute, double relative, int maxIterations) {
  // Support of the Minkowski difference A - B along d.
  const auto support = [&](const Vector3& d) -> Vector3 {
    return (Ra * a.support(Ra.transpose() * d) + ta) - (Rb * b.support(-(Rb.transpose() * d)) + tb);
  };
  const double shrink = a.inflation() + b.inflation();
  Simplex simplex;
  simplex.p[simplex.n++] = support(tb - ta);
  Vector3 v = simplex.p[0];
  double lower = 0.0;
  for (int it = 0; it < maxIterations; ++it) {
    const double upper = v.norm();
    if (upper <= absolute) return 0.0;  // the sets meet, or nearly
    const Vector3 w = support(-v);
    // Every point x of A - B has v·x ≥ v·w: |x| ≥ v·w / |v|.
    lower = std::max(lower, v.dot(w) / upper);
    if (upper - lower <= std::max(absolute, relative * upper)) break;
    if (simplex.n == 4) break;  // cannot happen: a full simplex holds the origin or shrinks
    simplex.p[simplex.n++] = w;
    if (!nearestToOrigin(simplex, v)) return 0.0;
    if (v.norm() >= upper) break;  // no progress (rounding): the bound so far stands
  }
  return std::max(0.0, lower - shrink);
}

}  // namespace afford::collision_detail
