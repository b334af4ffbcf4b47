// The convex hulls of collision meshes and the GJK lower bound on distances between convex
// geometries (core/src/collision/convex_hull.hpp, internal): against analytic distances, against
// FCL's exact mesh distances, and against the definition of a hull.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "afford/collision/pair_distance.hpp"
#include "afford/model/configuration.hpp"
#include "collision_cells.hpp"
#include "convex_hull.hpp"

namespace afford {
namespace {

using collision_detail::convexHull;
using collision_detail::ConvexShape;
using collision_detail::distanceLowerBound;
using collision_detail::HullPoints;

Matrix3 randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

Vector3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Vector3(n(rng), n(rng), n(rng)).normalized();
}

// p lies in conv(hull) (to within tol) as far as `directions` can tell: along none of them
// does it reach beyond the hull's support.
bool supportedAlongEvery(const HullPoints& hull, const Vector3& p,
                         const std::vector<Vector3>& directions, double tol) {
  ConvexShape s;
  s.kind = ConvexShape::Kind::Points;
  s.points = &hull;
  for (const Vector3& u : directions)
    if (u.dot(p) > u.dot(s.support(u)) + tol) return false;
  return true;
}

TEST(ConvexHull, TheCubeOfPointsInsideAndOnItsFacesHasItsEightCorners) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3> points;
  for (int i = 0; i < 500; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  for (int i = 0; i < 200; ++i) {  // on the faces, and duplicates of the corners
    Vector3 p(u(rng), u(rng), u(rng));
    p[i % 3] = i % 2 ? 1.0 : -1.0;
    points.push_back(p);
  }
  for (int k = 0; k < 16; ++k) points.emplace_back(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
  const HullPoints hull = convexHull(points);
  // The corners, and perhaps a few points of the faces that quickhull began with: all on the
  // surface, the corners among them.
  EXPECT_LE(hull.vertices.size(), 16u);
  for (const Vector3& v : hull.vertices) EXPECT_NEAR(v.cwiseAbs().maxCoeff(), 1.0, 1e-15);
  int corners = 0;
  for (const Vector3& v : hull.vertices) corners += v.cwiseAbs().minCoeff() == 1.0;
  EXPECT_EQ(corners, 8);
  EXPECT_LT(hull.inflation, 1e-6);
}

TEST(ConvexHull, EveryPointOfARandomCloudIsInsideAndEveryPointOnASphereIsAVertex) {
  std::mt19937_64 rng(11);
  std::vector<Vector3> directions;
  for (int i = 0; i < 100; ++i) directions.push_back(randomUnit(rng));
  for (int trial = 0; trial < 4; ++trial) {
    // An ellipsoidal cloud, placed and turned anywhere, with a point on the surface every 10.
    const Matrix3 R = randomRotation(rng);
    const Vector3 t = 3.0 * randomUnit(rng), axes(0.3, 0.05, 0.12);
    std::uniform_real_distribution<double> radius(0.0, 1.0);
    std::vector<Vector3> cloud;
    for (int i = 0; i < 1500; ++i) {
      const double r = i % 10 ? std::cbrt(radius(rng)) : 1.0;
      cloud.push_back(R * (r * randomUnit(rng)).cwiseProduct(axes) + t);
    }
    const HullPoints hull = convexHull(cloud);
    EXPECT_LT(hull.vertices.size(), cloud.size());
    EXPECT_GE(hull.vertices.size(), 150u / 2);  // most surface points are vertices
    for (const Vector3& v : hull.vertices)
      EXPECT_NE(std::find(cloud.begin(), cloud.end(), v), cloud.end());
    for (const Vector3& p : cloud)
      ASSERT_TRUE(supportedAlongEvery(hull, p, directions, hull.inflation + 1e-12));
    // All points on a sphere are extreme: each is a vertex.
    std::vector<Vector3> sphere;
    for (int i = 0; i < 400; ++i) sphere.push_back(R * randomUnit(rng) + t);
    EXPECT_EQ(convexHull(sphere).vertices.size(), sphere.size());
  }
}

TEST(ConvexHull, PointsSpanningNoVolumeAreAllKept) {
  std::vector<Vector3> flat, line;
  for (int i = 0; i < 50; ++i) {
    flat.emplace_back(std::cos(i), std::sin(i * 0.7), 0.0);
    line.emplace_back(0.1 * i, 0.2 * i, -0.1 * i);
  }
  for (const auto& points : {flat, line, std::vector<Vector3>{Vector3::Zero(), Vector3::UnitX()}}) {
    const HullPoints hull = convexHull(points);
    EXPECT_EQ(hull.vertices, points);
    EXPECT_EQ(hull.inflation, 0.0);
  }
}

// Distance from p to the cylinder of radius r and half length h along z, centred at 0.
double cylinderDistance(const Vector3& p, double r, double h) {
  const double radial = std::max(0.0, std::hypot(p.x(), p.y()) - r);
  const double axial = std::max(0.0, std::abs(p.z()) - h);
  return std::hypot(radial, axial);
}

TEST(DistanceLowerBound, MatchesAnalyticDistancesBetweenPrimitives) {
  std::mt19937_64 rng(5);
  ConvexShape sphere, box, cylinder;
  sphere.kind = ConvexShape::Kind::Sphere;
  sphere.radius = 0.1;
  box.kind = ConvexShape::Kind::Box;
  box.half = Vector3(0.2, 0.1, 0.05);
  cylinder.kind = ConvexShape::Kind::Cylinder;
  cylinder.radius = 0.15;
  cylinder.halfLength = 0.3;
  int separated = 0;
  for (int i = 0; i < 300; ++i) {
    const Matrix3 R = randomRotation(rng);
    const Vector3 t = (0.2 + i * 0.004) * randomUnit(rng);
    const Vector3 c = R.transpose() * t;  // the sphere's centre in the other shape's frame
    const Vector3 outside = (c.cwiseAbs() - box.half).cwiseMax(0.0);
    const double boxSphere = std::max(0.0, outside.norm() - sphere.radius);
    const double cylinderSphere = std::max(0.0, cylinderDistance(c, 0.15, 0.3) - sphere.radius);
    for (const auto& [shape, exact] :
         {std::pair{&box, boxSphere}, std::pair{&cylinder, cylinderSphere}}) {
      const double lb =
          distanceLowerBound(*shape, R, Vector3::Zero(), sphere, randomRotation(rng), t);
      EXPECT_LE(lb, exact + 1e-12);
      EXPECT_GE(lb, exact - std::max(1e-6, 1e-3 * exact)) << "i = " << i;
      separated += exact > 0;
    }
    const Vector3 t2 = t + 0.3 * randomUnit(rng);
    EXPECT_NEAR(distanceLowerBound(sphere, R, t, sphere, R, t2),
                std::max(0.0, (t2 - t).norm() - 0.2), std::max(1e-6, 1e-3 * (t2 - t).norm()));
  }
  EXPECT_GT(separated, 400);  // most placements are apart: the bound was tested, not just 0
}

TEST(HullClearance, BoundsTheExactClearanceAndIsTightForConvexMeshes) {
  // The mesh arm's links are cylinders (convex): their hulls are the meshes.
  const auto model = test::meshArmCell(16, 8);
  const CollisionModel cm(model);
  CollisionData cd(cm);
  Data data(*model);
  std::mt19937_64 rng(21);
  PairDistance exact;
  int apart = 0;
  for (int i = 0; i < 20; ++i) {
    placeCollisionGeometries(cm, cd, *model, data, randomConfiguration(*model, rng));
    for (int k = 0; k < static_cast<int>(cm.activePairs().size()); ++k) {
      computePairDistance(cm, cd, k, false, exact);
      const double hull = hullClearance(cm, cd, k);
      // FCL's mesh distance is within 1 % (PathValidationRequest::relativeDistanceError).
      EXPECT_LE(hull, exact.clearance + 0.01 * std::max(exact.distance, 0.0) + 1e-9);
      if (exact.distance > 0) {
        ++apart;
        EXPECT_GE(hull, exact.clearance - 0.01 * exact.distance - 1e-6);
      }
    }
  }
  EXPECT_GT(apart, 20);
  EXPECT_THROW(hullClearance(cm, cd, -1), std::out_of_range);
}

TEST(HullClearance, IsBelowTheExactDistanceOfAConcaveMesh) {
  // An L of two cubes (concave): a sphere in the notch is far from the mesh, not from its hull.
  auto l = std::make_shared<Mesh>();
  for (const Vector3& offset : {Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0)}) {
    const auto cube = test::cubeMesh(1.0);
    const int base = static_cast<int>(l->vertices.size());
    for (const Vector3& v : cube->vertices) l->vertices.push_back(v + offset);
    for (const auto& t : cube->triangles)
      l->triangles.emplace_back(t[0] + base, t[1] + base, t[2] + base);
  }
  l->source = "L (code)";
  ModelBuilder b;
  PartOptions env;
  env.kind = PartKind::Environment;
  b.add("l", test::environment("l", {test::geometry("l", test::meshShape(l, "l.stl"))}), nullptr,
        env);
  PartOptions ball;  // a free sphere, placed in the notch by its configuration
  ball.kind = PartKind::Object;
  ball.rootJoint = JointType::Floating;
  ball.rootLower = Vector3(-2, -2, -2);
  ball.rootUpper = Vector3(2, 2, 2);
  b.add("ball", test::environment("ball", {test::geometry("s", Sphere{0.05})}), nullptr, ball);
  const auto model = b.build();
  const CollisionModel cm(model);
  ASSERT_EQ(cm.activePairs().size(), 1u);
  CollisionData cd(cm);
  Data data(*model);
  Vector q = model->neutralConfiguration();
  q.head<3>() = Vector3(0.9, 0.9, 0.0);
  placeCollisionGeometries(cm, cd, *model, data, q);
  PairDistance exact;
  computePairDistance(cm, cd, 0, false, exact);
  EXPECT_NEAR(exact.distance, 0.4 - 0.05, 1e-6);  // to the faces of the notch
  EXPECT_LE(hullClearance(cm, cd, 0), 0.0);       // inside the hull
}

}  // namespace
}  // namespace afford
