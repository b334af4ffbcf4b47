// render/picking.hpp: rays through pixels (against OSG's own projection and against what the
// OSMesa renderer draws) and exact ray casts on collision geometry, down to the indices that
// editor::contactFromFace takes.
#include <gtest/gtest.h>

#include <osg/Geode>
#include <osg/MatrixTransform>
#include <osg/Matrixd>
#include <osg/Shape>
#include <osg/ShapeDrawable>

#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "afford/cell/examples.hpp"
#include "afford/editor/geometry.hpp"
#include "afford/editor/import.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/builder.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/render/camera.hpp"
#include "afford/render/offscreen_renderer.hpp"
#include "afford/render/picking.hpp"
#include "afford/render/scene.hpp"
#include "test_support.hpp"

namespace afford::render {
namespace {

/// One part "<prefix>" with a single link "base_link" carrying these collision (and visual)
/// geometries, attached by `root` at `basePose`.
std::shared_ptr<const Model> shapesModel(const std::vector<GeometryDescription>& shapes,
                                         const SE3& basePose = SE3(),
                                         JointType root = JointType::Fixed) {
  RobotDescription robot;
  robot.name = "shapes";
  robot.rootLink = "base_link";
  LinkDescription link;
  link.name = "base_link";
  link.collisions = shapes;
  link.visuals = shapes;
  robot.links.push_back(link);
  PartOptions options;
  options.kind = PartKind::Object;
  options.rootJoint = root;
  options.basePose = basePose;
  return ModelBuilder().add("shapes", robot, nullptr, options).build();
}

GeometryDescription geometry(const Shape& shape, const SE3& origin = SE3()) {
  GeometryDescription g;
  g.shape = shape;
  g.origin = origin;
  return g;
}

Ray ray(const Vector3& origin, const Vector3& direction) {
  return Ray{origin, direction.normalized()};
}

std::optional<PickHit> pickAt(const Model& model, const Vector& q, const Ray& r,
                              double maxDistance = std::numeric_limits<double>::infinity(),
                              const PartFilter& accept = {}) {
  Data data(model);
  framesForwardKinematics(model, data, q);
  return pickCollision(model, data, r, maxDistance, accept);
}

osg::Vec3d toOsg(const Vector3& v) {
  return osg::Vec3d(v.x(), v.y(), v.z());
}

/// The pixel where OSG puts `world` with the matrices the renderer sets (offscreen_renderer.cpp).
Vector2 osgPixel(const Camera& c, int width, int height, const Vector3& world) {
  const double aspect = double(width) / height;
  const double distance = (c.target - c.eye).norm();
  const osg::Matrixd view = osg::Matrixd::lookAt(toOsg(c.eye), toOsg(c.target), toOsg(c.up));
  const osg::Matrixd projection =
      c.projection == Projection::Perspective
          ? osg::Matrixd::perspective(c.verticalFovDegrees, aspect, 0.01 * distance,
                                      100.0 * distance)
          : osg::Matrixd::ortho(-c.orthoHalfHeight * aspect, c.orthoHalfHeight * aspect,
                                -c.orthoHalfHeight, c.orthoHalfHeight, 0.0, 2.0 * distance + 1.0);
  const osg::Vec3d ndc = toOsg(world) * view * projection;  // divides by w
  return Vector2(0.5 * (ndc.x() + 1.0) * width, 0.5 * (1.0 - ndc.y()) * height);
}

double rayPointDistance(const Ray& r, const Vector3& p) {
  const double s = (p - r.origin).dot(r.direction);
  return (r.at(s) - p).norm();
}

std::vector<Camera> testCameras() {
  Camera perspective;
  perspective.eye = Vector3(2.0, -1.5, 1.2);
  perspective.target = Vector3(0.1, 0.2, 0.3);
  perspective.up = Vector3(0.1, 0.0, 1.0);  // not orthogonal to the view direction
  perspective.verticalFovDegrees = 40.0;
  Camera orthographic = perspective;
  orthographic.projection = Projection::Orthographic;
  orthographic.orthoHalfHeight = 0.7;
  return {perspective, orthographic};
}

TEST(Picking, RayThroughTheProjectedPixelPassesThroughThePoint) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (const Camera& camera : testCameras()) {
    SCOPED_TRACE(camera.projection == Projection::Perspective ? "perspective" : "orthographic");
    for (int k = 0; k < 20; ++k) {
      const Vector3 p = camera.target + Vector3(u(rng), u(rng), u(rng));
      const Vector2 pixel = osgPixel(camera, 320, 200, p);
      const Ray r = rayThroughPixel(camera, 320, 200, pixel.x(), pixel.y());
      EXPECT_NEAR(r.direction.norm(), 1.0, 1e-12);
      EXPECT_LT(rayPointDistance(r, p), 1e-9);
      EXPECT_GT((p - r.origin).dot(r.direction), 0.0);  // in front
      const auto projected = projectToPixel(camera, 320, 200, p);
      ASSERT_TRUE(projected);
      EXPECT_LT((*projected - pixel).norm(), 1e-7);
    }
    // The image centre looks at the target; y grows downwards.
    const Ray centre = rayThroughPixel(camera, 320, 200, 160.0, 100.0);
    EXPECT_LT(rayPointDistance(centre, camera.target), 1e-12);
    const Vector2 above = *projectToPixel(camera, 320, 200, camera.target + 0.1 * camera.up);
    EXPECT_LT(above.y(), 100.0);
  }
  // Behind the eye: no pixel.
  const Camera camera = testCameras()[0];
  EXPECT_FALSE(projectToPixel(camera, 320, 200, camera.eye - (camera.target - camera.eye)));
}

TEST(Picking, RayThroughTheCentreOfADrawnSphereHitsIt) {
  // A small sphere off the image centre, drawn by OSMesa: the ray through the centroid of its
  // pixels passes through its centre (within a pixel's width there).
  const Vector3 centre(0.25, -0.1, 0.15);
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  osg::ref_ptr<osg::ShapeDrawable> ball =
      new osg::ShapeDrawable(new osg::Sphere(osg::Vec3(0.25f, -0.1f, 0.15f), 0.06f));
  ball->setColor(osg::Vec4(0, 0, 0, 1));
  geode->addDrawable(ball.get());
  RenderOptions options{240, 160};
  OffscreenRenderer renderer(options);
  for (Camera camera : testCameras()) {
    SCOPED_TRACE(camera.projection == Projection::Perspective ? "perspective" : "orthographic");
    camera.target = Vector3::Zero();
    const Image image = renderer.render(*geode, camera);
    double sx = 0.0, sy = 0.0;
    long n = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        if (image.pixel(x, y)[0] < 128) sx += x + 0.5, sy += y + 0.5, ++n;
    ASSERT_GT(n, 20);
    const Ray r = rayThroughPixel(camera, image.width, image.height, sx / n, sy / n);
    EXPECT_LT(rayPointDistance(r, centre), worldPerPixel(camera, image.height, centre));
  }
}

TEST(Picking, EachBoxFaceFromItsSideGivesItsIndexPointAndDistance) {
  // A 0.4 x 0.2 x 0.1 box centred at c, turned about z by 90 degrees: its +x face looks
  // towards world +y.
  const Vector3 c(0.3, -0.2, 0.5);
  const SE3 pose(exp3(Vector3(0, 0, M_PI / 2)), c);
  const auto model = shapesModel({geometry(Box{Vector3(0.4, 0.2, 0.1)})}, pose);
  const Vector3 half(0.2, 0.1, 0.05);
  for (int face = 0; face < 6; ++face) {
    SCOPED_TRACE(face);
    const int axis = face / 2;
    const double sign = face % 2 == 0 ? 1.0 : -1.0;
    const Vector3 normal = pose.R * (sign * Vector3::Unit(axis));
    // From 2 m out along the face normal, slightly off the face centre, towards the box.
    const Vector3 offset = pose.R * (0.3 * half.cwiseProduct(Vector3::Unit((axis + 1) % 3)));
    const Vector3 surface = c + half[axis] * normal + offset;
    const auto hit =
        pickAt(*model, model->neutralConfiguration(), ray(surface + 2.0 * normal, -normal));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->face, face);
    EXPECT_EQ(hit->part, "shapes");
    EXPECT_EQ(hit->link, "base_link");
    EXPECT_EQ(hit->geometry, 0);
    EXPECT_EQ(hit->modelGeometry, 0);
    EXPECT_EQ(hit->frame, model->frameIndex("shapes/base_link"));
    EXPECT_NEAR(hit->distance, 2.0, 1e-12);
    EXPECT_LT((hit->point - surface).norm(), 1e-12);
    EXPECT_LT((hit->normal - normal).norm(), 1e-12);
    // Obliquely, through the same point: the same face.
    const Vector3 oblique = (normal + 0.4 * pose.R * Vector3::Unit((axis + 1) % 3)).normalized();
    const auto tilted =
        pickAt(*model, model->neutralConfiguration(), ray(surface + oblique, -oblique));
    ASSERT_TRUE(tilted);
    EXPECT_EQ(tilted->face, face);
    EXPECT_NEAR(tilted->distance, 1.0, 1e-12);
  }
  // From inside: no hit (primitives are hit from outside only).
  EXPECT_FALSE(pickAt(*model, model->neutralConfiguration(), ray(c, Vector3::UnitX())));
}

TEST(Picking, CylinderSideAndCapsAndSphere) {
  // Cylinder r = 0.1, length 0.4 along world x (turned about y), centre (0, 0, 1); a sphere
  // r = 0.05 at (0, 1, 1). Two geometries of one link: geometry 0 and 1.
  const SE3 cylinderOrigin(exp3(Vector3(0, M_PI / 2, 0)), Vector3(0, 0, 1));
  const auto model = shapesModel({geometry(Cylinder{0.1, 0.4}, cylinderOrigin),
                                  geometry(Sphere{0.05}, SE3::translation(Vector3(0, 1, 1)))});
  const Vector q = model->neutralConfiguration();
  // Side, from above at x = 0.15: face -1, normal +z.
  auto hit = pickAt(*model, q, ray(Vector3(0.15, 0, 3), -Vector3::UnitZ()));
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->geometry, 0);
  EXPECT_EQ(hit->face, -1);
  EXPECT_NEAR(hit->distance, 3 - 1.1, 1e-12);
  EXPECT_LT((hit->normal - Vector3::UnitZ()).norm(), 1e-12);
  // Side, obliquely in the y-z plane: the circle's entry point.
  const Vector3 dir = Vector3(0, 1, -1).normalized();
  hit = pickAt(*model, q, ray(Vector3(0.05, -1, 2), dir));
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->face, -1);
  EXPECT_NEAR(std::hypot(hit->point.y(), hit->point.z() - 1.0), 0.1, 1e-12);
  EXPECT_LT((hit->normal - Vector3(0, hit->point.y(), hit->point.z() - 1.0) / 0.1).norm(), 1e-9);
  EXPECT_LT(hit->normal.dot(dir), 0.0);
  // Cylinder +z cap (local) is at world +x: face 0 from +x, face 1 from -x.
  hit = pickAt(*model, q, ray(Vector3(2, 0.05, 1.02), -Vector3::UnitX()));
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->face, 0);
  EXPECT_NEAR(hit->distance, 1.8, 1e-12);
  EXPECT_LT((hit->normal - Vector3::UnitX()).norm(), 1e-12);
  hit = pickAt(*model, q, ray(Vector3(-2, -0.05, 0.95), Vector3::UnitX()));
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->face, 1);
  EXPECT_NEAR(hit->point.x(), -0.2, 1e-12);
  // Just outside the cap's rim: a miss.
  EXPECT_FALSE(pickAt(*model, q, ray(Vector3(2, 0.0, 1.101), -Vector3::UnitX())));
  // Sphere, from -y through its centre, then off-centre by 0.03: distance 1 - sqrt(r^2 - 0.03^2).
  hit = pickAt(*model, q, ray(Vector3(0, 0.5, 1), Vector3::UnitY()));
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->geometry, 1);
  EXPECT_EQ(hit->face, -1);
  EXPECT_NEAR(hit->distance, 0.45, 1e-12);
  hit = pickAt(*model, q, ray(Vector3(0.03, 0.0, 1), Vector3::UnitY()));
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->geometry, 1);
  EXPECT_NEAR(hit->distance, 1.0 - std::sqrt(0.05 * 0.05 - 0.03 * 0.03), 1e-12);
  EXPECT_NEAR((hit->point - Vector3(0, 1, 1)).norm(), 0.05, 1e-12);
  EXPECT_NEAR(hit->normal.norm(), 1.0, 1e-12);
}

/// A closed octahedron of "radius" 0.1 (8 triangles, wound counter-clockwise from outside),
/// its vertices scaled by `scale` as the loader does with URDF <mesh scale>.
std::shared_ptr<const Mesh> octahedron(const Vector3& scale) {
  auto mesh = std::make_shared<Mesh>();
  for (int axis = 0; axis < 3; ++axis)
    for (double s : {1.0, -1.0})
      mesh->vertices.push_back(Vector3(0.1 * s * Vector3::Unit(axis)).cwiseProduct(scale));
  // Vertices: 0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z.
  for (int ix : {0, 1})
    for (int iy : {2, 3})
      for (int iz : {4, 5}) {
        Eigen::Vector3i t(ix, iy, iz);
        const Vector3 n = (mesh->vertices[iy] - mesh->vertices[ix])
                              .cross(mesh->vertices[iz] - mesh->vertices[ix]);
        if (n.dot(mesh->vertices[ix] + mesh->vertices[iy] + mesh->vertices[iz]) < 0)
          std::swap(t[1], t[2]);
        mesh->triangles.push_back(t);
      }
  // A degenerate triangle first would shift nothing: indices stay those of Mesh::triangles.
  mesh->triangles.insert(mesh->triangles.begin(), Eigen::Vector3i(0, 0, 1));
  return mesh;
}

TEST(Picking, MeshTriangleIndexIsThatOfThePlaneContainingTheHit) {
  MeshShape shape;
  shape.uri = "octahedron";
  shape.scale = Vector3(2.0, 1.0, 1.0);
  shape.mesh = octahedron(shape.scale);
  const SE3 origin(exp3(Vector3(0.3, -0.2, 0.5)), Vector3(0.1, 0.2, 0.3));
  const auto model =
      shapesModel({geometry(Box{Vector3(0.01, 0.01, 0.01)}, SE3::translation(Vector3(5, 5, 5))),
                   geometry(shape, origin)});
  const Mesh& mesh = *shape.mesh;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.05, 0.9);
  for (std::size_t k = 1; k < mesh.triangles.size(); ++k) {
    SCOPED_TRACE(k);
    const auto& t = mesh.triangles[k];
    const Vector3 a = origin.act(mesh.vertices[t[0]]), b = origin.act(mesh.vertices[t[1]]),
                  c = origin.act(mesh.vertices[t[2]]);
    const Vector3 n = (b - a).cross(c - a).normalized();
    // A random point inside the triangle, approached from outside along a tilted direction.
    double w1 = u(rng), w2 = u(rng);
    if (w1 + w2 > 0.95) w1 *= 0.5, w2 *= 0.5;
    const Vector3 p = a + w1 * (b - a) + w2 * (c - a);
    const Vector3 from = p + 0.5 * (n + 0.2 * (b - a).normalized());
    const auto hit = pickAt(*model, model->neutralConfiguration(), ray(from, p - from));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->geometry, 1);
    EXPECT_EQ(hit->face, int(k));
    EXPECT_LT((hit->point - p).norm(), 1e-12);
    EXPECT_NEAR((hit->point - a).dot(n), 0.0, 1e-12);  // in the triangle's plane
    EXPECT_LT((hit->normal - n).norm(), 1e-12);        // out of the body (winding)
  }
  // The scale is honoured: along x the octahedron reaches 0.2, not 0.1.
  const Vector3 xAxis = origin.R.col(0);
  const auto far =
      pickAt(*model, model->neutralConfiguration(), ray(origin.t + 1.0 * xAxis, -xAxis));
  ASSERT_TRUE(far);
  EXPECT_NEAR(far->distance, 0.8, 1e-12);
}

TEST(Picking, NearestOfTwoPartsAndFilters) {
  // Two objects on the x axis: "near" at x = 1, "far" at x = 2.
  RobotDescription cube;
  cube.name = "cube";
  cube.rootLink = "base_link";
  cube.links.push_back(test::boxLink("base_link", Vector3(0.2, 0.2, 0.2)));
  PartOptions at1, at2;
  at1.kind = at2.kind = PartKind::Object;
  at1.basePose = SE3::translation(Vector3(1, 0, 0));
  at2.basePose = SE3::translation(Vector3(2, 0, 0));
  // Added far first: the nearest hit wins whatever the geometry order.
  const auto model =
      ModelBuilder().add("far", cube, nullptr, at2).add("near", cube, nullptr, at1).build();
  const Vector q = model->neutralConfiguration();
  const Ray r = ray(Vector3::Zero(), Vector3::UnitX());
  auto hit = pickAt(*model, q, r);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->part, "near");
  EXPECT_EQ(hit->face, 1);  // -x
  EXPECT_NEAR(hit->distance, 0.9, 1e-12);
  // Skip the near part: the far one.
  const int nearPart = model->frames[model->frameIndex("near/base_link")].part;
  hit = pickAt(*model, q, r, std::numeric_limits<double>::infinity(),
               [&](int part) { return part != nearPart; });
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->part, "far");
  EXPECT_NEAR(hit->distance, 1.9, 1e-12);
  // maxDistance: short of the near cube, nothing.
  EXPECT_FALSE(pickAt(*model, q, r, 0.89));
  EXPECT_TRUE(pickAt(*model, q, r, 0.91));
  // A miss: above both.
  EXPECT_FALSE(pickAt(*model, q, ray(Vector3(0, 0, 0.2), Vector3::UnitX())));
  // Pointing away.
  EXPECT_FALSE(pickAt(*model, q, ray(Vector3::Zero(), -Vector3::UnitX())));
}

TEST(Picking, TheHitMovesWithTheBody) {
  // A floating cube: at q = neutral its centre is at the origin; moved to (0.5, 0.3, 0) and
  // turned a quarter turn about z, the ray from above hits it there.
  const auto model =
      shapesModel({geometry(Box{Vector3(0.1, 0.1, 0.1)})}, SE3(), JointType::Floating);
  Vector q = model->neutralConfiguration();
  ASSERT_EQ(q.size(), 7);
  const Ray down = ray(Vector3(0.5, 0.33, 2), -Vector3::UnitZ());
  EXPECT_FALSE(pickAt(*model, q, down));
  q.head<3>() = Vector3(0.5, 0.3, 0.0);
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(M_PI / 2, Vector3::UnitY()));
  q.tail<4>() << turn.x(), turn.y(), turn.z(), turn.w();
  const auto hit = pickAt(*model, q, down);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 1.95, 1e-12);
  EXPECT_LT((hit->point - Vector3(0.5, 0.33, 0.05)).norm(), 1e-12);
  // Turned about y by +90 degrees, the local -x face looks up (R * -x = +z).
  EXPECT_EQ(hit->face, 1);
  // Scene::pick uses the scene's configuration, not its ghost's.
  SceneOptions options;
  options.ghostConfiguration = model->neutralConfiguration();
  Scene scene(model, q, options);
  scene.setGhostConfiguration(model->neutralConfiguration());
  const auto sceneHit = scene.pick(down);
  ASSERT_TRUE(sceneHit);
  EXPECT_NEAR(sceneHit->distance, 1.95, 1e-12);
  scene.setConfiguration(model->neutralConfiguration());
  EXPECT_FALSE(scene.pick(down));
}

TEST(Picking, TheExampleTableTopFromAboveMakesAContactFacingUp) {
  const CellDescription description = exampleCell("pick-place");
  const Cell cell = buildCell(description, ImportOptions());
  Scene scene(cell.model, cell.initialConfiguration);
  // The table (0.6 x 0.8, top at z = 0.4) is centred at (0.55, 0); look down at a point of
  // the top away from the box (at (0.45, 0.2)) and the arm.
  Camera top;
  top.eye = Vector3(0.7, -0.25, 3.0);
  top.target = Vector3(0.7, -0.25, 0.0);
  top.up = Vector3::UnitY();
  const Ray r = rayThroughPixel(top, 200, 100, 100.0, 50.0);
  const auto hit = scene.pick(r);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->part, "table");
  EXPECT_EQ(hit->link, "table_link");
  EXPECT_EQ(hit->geometry, 0);  // the top; 1..4 are the legs
  EXPECT_EQ(hit->face, 4);      // +z
  EXPECT_NEAR(hit->point.z(), 0.4, 1e-12);
  const CellPart* table = nullptr;
  for (const CellPart& p : description.parts)
    if (p.prefix == hit->part) table = &p;
  ASSERT_NE(table, nullptr);
  const ContactAnnotation contact =
      editor::contactFromFace(*table, hit->link, hit->geometry, hit->face, "top");
  Vector3 normal;
  EXPECT_NEAR(editor::polygonArea(contact, &normal), 0.6 * 0.8, 1e-12);
  EXPECT_LT((normal - Vector3::UnitZ()).norm(), 1e-12);
  // A leg from the side: geometry 1..4, face +-x or +-y, still valid for contactFromFace.
  const Ray side = ray(Vector3(0.55 + 0.27, -2.0, 0.2), Vector3::UnitY());
  const auto leg = scene.pick(side);
  ASSERT_TRUE(leg);
  EXPECT_EQ(leg->part, "table");
  EXPECT_GE(leg->geometry, 1);
  EXPECT_EQ(leg->face, 3);  // -y
  Vector3 legNormal;
  editor::polygonArea(editor::contactFromFace(*table, leg->link, leg->geometry, leg->face, "leg"),
                      &legNormal);
  EXPECT_LT((legNormal + Vector3::UnitY()).norm(), 1e-12);
}

TEST(Picking, AMeshObjectFacePickMakesTheContactOfThatFace) {
  // An imported mesh object (editor::meshObjectPart), turned and moved: each face picked from
  // outside gives the triangle whose contactFromFace polygon is that face.
  const auto file = std::filesystem::temp_directory_path() /
                    ("afford-render-pick-" + std::to_string(::getpid()) + ".stl");
  const Vector3 size(0.04, 0.06, 0.08);
  test::writeBoxStl(file, size);
  CellDescription description;
  description.name = "mesh pick";
  description.parts.push_back(
      editor::meshObjectPart("part", file, Vector3::Constant(-1), Vector3::Constant(1)));
  std::filesystem::remove(file);  // the bytes are embedded in the part
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.6, Vector3(1, 2, 3).normalized()));
  const Vector3 centre(0.2, -0.1, 0.3);
  description.initialJointValues["part/root_joint"] = {centre.x(), centre.y(), centre.z(), turn.x(),
                                                       turn.y(),   turn.z(),   turn.w()};
  const Cell cell = buildCell(description, ImportOptions());
  Scene scene(cell.model, cell.initialConfiguration);
  const SE3 worldMlink = scene.data().oMf[cell.model->frameIndex("part/base_link")];
  for (int face = 0; face < 6; ++face) {
    SCOPED_TRACE(face);
    const Vector3 n = worldMlink.R * ((face % 2 == 0 ? 1.0 : -1.0) * Vector3::Unit(face / 2));
    const Vector3 u = worldMlink.R * Vector3::Unit((face / 2 + 1) % 3);
    const Vector3 target = centre + 0.5 * size[face / 2] * n + 0.005 * u;
    const auto hit = scene.pick(ray(target + 0.5 * (n + 0.3 * u), -(n + 0.3 * u)));
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->part, "part");
    EXPECT_EQ(hit->link, "base_link");
    EXPECT_EQ(hit->geometry, 0);
    EXPECT_TRUE(hit->face == 2 * face || hit->face == 2 * face + 1) << hit->face;
    EXPECT_LT((hit->point - target).norm(), 1e-6);  // float STL
    EXPECT_LT((hit->normal - n).norm(), 1e-6);
    const ContactAnnotation contact =
        editor::contactFromFace(description.parts[0], hit->link, hit->geometry, hit->face, "pad");
    Vector3 normal;
    EXPECT_NEAR(editor::polygonArea(contact, &normal), size.prod() / size[face / 2], 1e-9);
    EXPECT_LT((worldMlink.R * normal - hit->normal).norm(), 1e-6);
    // The picked point is on the contact's plane.
    EXPECT_NEAR((worldMlink.actInv(hit->point) - contact.points[0]).dot(normal), 0.0, 1e-6);
  }
}

TEST(Picking, BadInputThrowsNamingTheValue) {
  const auto model = shapesModel({geometry(Box{})});
  Data data(*model);
  framesForwardKinematics(*model, data, model->neutralConfiguration());
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no std::invalid_argument)");
  };
  EXPECT_NE(message([&] {
              pickCollision(*model, data, Ray{Vector3::Zero(), Vector3(2, 0, 0)});
            }).find("unit"),
            std::string::npos);
  EXPECT_NE(message([&] {
              pickCollision(*model, data, ray(Vector3::Zero(), Vector3::UnitX()), -1.0);
            }).find("-1"),
            std::string::npos);
  Camera camera;
  EXPECT_NE(message([&] { rayThroughPixel(camera, 0, 10, 1, 1); }).find("0x10"), std::string::npos);
  EXPECT_NE(message([&] { rayThroughPixel(camera, 10, 10, std::nan(""), 1); }).find("nan"),
            std::string::npos);
  camera.target = camera.eye;
  EXPECT_NE(message([&] { rayThroughPixel(camera, 10, 10, 1, 1); }).find("coincide"),
            std::string::npos);
}

}  // namespace
}  // namespace afford::render
