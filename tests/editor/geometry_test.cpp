// Contact surfaces from a picked face (box primitive, generated mesh, a ../shared/data mesh)
// with area and normal checked analytically, and handle proposals on a box and a cylinder.
#include <gtest/gtest.h>

#include <cmath>

#include "afford/cell/examples.hpp"
#include "afford/editor/geometry.hpp"
#include "afford/editor/import.hpp"
#include "afford/io/mesh_loader.hpp"
#include "afford/io/urdf.hpp"
#include "editor_test_support.hpp"
#include "test_support.hpp"

namespace afford::editor {
namespace {

constexpr double kPi = 3.141592653589793;

/// Every point of the contact on the plane through its first point with `normal`, and the
/// polygon counter-clockwise about it (positive area along it).
void expectPlanarCounterClockwise(const ContactAnnotation& c, const Vector3& normal) {
  Vector3 n;
  const double area = polygonArea(c, &n);
  EXPECT_GT(area, 0.0);
  EXPECT_NEAR((n - normal).norm(), 0.0, 1e-9) << n.transpose();
  for (const Vector3& p : c.points) EXPECT_NEAR(normal.dot(p - c.points[0]), 0.0, 1e-9);
}

TEST(ContactFromFace, TheExampleTableTopFromItsBox) {
  const CellPart table = exampleCell("pick-place").parts[1];
  const ContactAnnotation top = contactFromFace(table, "table_link", 0, 4, "top");
  EXPECT_EQ(top.link, "table_link");
  ASSERT_EQ(top.polygons.size(), 1u);
  EXPECT_EQ(top.polygons[0].size(), 4u);
  EXPECT_NEAR(polygonArea(top), 0.6 * 0.8, 1e-12);
  expectPlanarCounterClockwise(top, Vector3::UnitZ());
  EXPECT_NEAR(top.points[0].z(), 0.4, 1e-12);  // box centre 0.39, half height 0.01
  // The bottom of a leg: normal down, 4 x 4 cm.
  const ContactAnnotation foot = contactFromFace(table, "table_link", 1, 5, "foot");
  EXPECT_NEAR(polygonArea(foot), 0.04 * 0.04, 1e-12);
  expectPlanarCounterClockwise(foot, -Vector3::UnitZ());
  EXPECT_NEAR(foot.points[0].z(), 0.0, 1e-12);
  // A side face.
  const ContactAnnotation side = contactFromFace(table, "table_link", 0, 1, "side");
  EXPECT_NEAR(polygonArea(side), 0.8 * 0.02, 1e-12);
  expectPlanarCounterClockwise(side, -Vector3::UnitX());
  EXPECT_THROW(contactFromFace(table, "table_link", 0, 6, "x"), std::invalid_argument);
  EXPECT_THROW(contactFromFace(table, "table_link", 9, 0, "x"), std::invalid_argument);
  EXPECT_THROW(contactFromFace(table, "no_link", 0, 0, "x"), std::invalid_argument);
}

TEST(ContactFromFace, AMeshFaceJoinsItsCoplanarNeighbours) {
  test::TempFolder dir;
  const Vector3 size(0.04, 0.06, 0.08);
  test::writeBoxStl(dir / "part.stl", size);
  const CellPart part =
      meshObjectPart("part", dir / "part.stl", Vector3::Constant(-1), Vector3::Constant(1));
  // writeBoxStl writes two triangles per face in the order +x, -x, +y, -y, +z, -z.
  for (int face = 0; face < 6; ++face) {
    SCOPED_TRACE(face);
    const int axis = face / 2;
    const Vector3 normal = (face % 2 == 0 ? 1.0 : -1.0) * Vector3::Unit(axis);
    for (int triangle : {2 * face, 2 * face + 1}) {
      const ContactAnnotation c = contactFromFace(part, "base_link", 0, triangle, "face");
      EXPECT_EQ(c.points.size(), 4u);  // both triangles, the diagonal's points not repeated
      EXPECT_NEAR(polygonArea(c), size.prod() / size[axis], 1e-9);  // float STL: 1e-9 m2
      expectPlanarCounterClockwise(c, normal);
    }
  }
}

TEST(ContactFromFace, ASharedDataMesh) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const auto file = data / "hpp_tutorial" / "meshes" / "box.dae";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is absent";
  const CellPart part = meshObjectPart("box", file, Vector3::Constant(-1), Vector3::Constant(1));
  const auto mesh = loadMeshFromMemory(part.source.meshes.begin()->second, "box.dae");
  Vector3 lo = Vector3::Constant(1e9), hi = -lo;
  for (const Vector3& p : mesh->vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vector3 extent = hi - lo;
  // Every triangle of this box mesh lies on one of its six faces: the contact is the whole
  // face, its area the product of the other two extents, its normal the face's axis.
  int checked = 0;
  for (int t = 0; t < int(mesh->triangles.size()); ++t) {
    const auto& tri = mesh->triangles[std::size_t(t)];
    const Vector3 n = (mesh->vertices[tri[1]] - mesh->vertices[tri[0]])
                          .cross(mesh->vertices[tri[2]] - mesh->vertices[tri[0]])
                          .normalized();
    int axis = 0;
    n.cwiseAbs().maxCoeff(&axis);
    if (std::abs(std::abs(n[axis]) - 1.0) > 1e-6) continue;  // not an axis-aligned face
    const ContactAnnotation c = contactFromFace(part, "base_link", 0, t, "face");
    // The file's coordinates have six significant digits: its faces are flat to about 1e-6.
    EXPECT_NEAR(polygonArea(c), extent.prod() / extent[axis], 1e-5 * extent.prod() / extent[axis]);
    Vector3 normal;
    polygonArea(c, &normal);
    EXPECT_NEAR(normal.dot(n), 1.0, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

bool hasAxis(const Matrix3& R, int column, const Vector3& axis) {
  return (R.col(column) - axis).norm() < 1e-12;
}

TEST(HandleSuggestions, ABoxGetsAHandlePerFaceAndClosingAxisThatFits) {
  const CellPart box = exampleCell("pick-place").parts[2];  // 5 x 5 x 10 cm
  HandleSuggestionOptions o;
  o.maxOpening = 0.08;  // the 10 cm side does not fit between the fingers
  const std::vector<HandleProposal> proposals = suggestHandles(box, "base_link", o);
  // +-x: across y; +-y: across x; +-z: across x and y.
  ASSERT_EQ(proposals.size(), 8u);
  for (const HandleProposal& p : proposals) {
    SCOPED_TRACE(p.handle.name);
    const Matrix3& R = p.handle.position.R;
    EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    // x points into the box, towards its centre, from the handle position.
    const Vector3 toCentre = -p.handle.position.t;
    if (toCentre.norm() > 1e-12) {
      EXPECT_GT(R.col(0).dot(toCentre), 0.0);
    }
    // The closing direction is along an axis at most 8 cm wide.
    int axis = 0;
    R.col(1).cwiseAbs().maxCoeff(&axis);
    EXPECT_LE(Vector3(0.05, 0.05, 0.1)[axis], 0.08);
    EXPECT_EQ(p.handle.mask, (DofMask{true, true, true, true, true, true}));
  }
  // The top: approached from above (x down), 3.5 cm inside the top face.
  const auto top = std::find_if(proposals.begin(), proposals.end(), [](const HandleProposal& p) {
    return p.handle.name == "base_link_0_pz_x";
  });
  ASSERT_NE(top, proposals.end());
  EXPECT_TRUE(hasAxis(top->handle.position.R, 0, -Vector3::UnitZ()));
  EXPECT_NEAR(top->handle.position.t.z(), 0.05 - 0.035, 1e-12);
  o.maxOpening = 0.2;
  EXPECT_EQ(suggestHandles(box, "base_link", o).size(), 12u);
  EXPECT_THROW(suggestHandles(box, "nothing", o), std::invalid_argument);
}

TEST(HandleSuggestions, ACylinderGetsASideHandleFreeAboutItsAxisAndCapHandles) {
  CellPart can;
  can.prefix = "can";
  can.kind = PartKind::Object;
  can.rootJoint = JointType::Floating;
  can.source.urdfName = "can.urdf";
  can.source.urdf = R"(<robot name="can"><link name="body">
      <collision><origin xyz="0 0 0.1" rpy="1.5707963267948966 0 0"/>
        <geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
    </link></robot>)";
  const auto proposals = suggestHandles(can, "body");
  ASSERT_EQ(proposals.size(), 3u);
  const SE3 origin = SE3::fromRpy(Vector3(0, 0, 0.1), Vector3(kPi / 2, 0, 0));
  const Vector3 cylinderAxis = origin.R * Vector3::UnitZ();
  const HandleProposal& side = proposals[0];
  EXPECT_EQ(side.handle.mask, (DofMask{true, true, true, true, true, false}));
  EXPECT_NEAR(std::abs(side.handle.position.R.col(2).dot(cylinderAxis)), 1.0, 1e-12);
  EXPECT_NEAR((side.handle.position.t - origin.t).norm(), 0.0, 1e-12);  // on the axis
  for (int k : {1, 2}) {
    const HandleProposal& cap = proposals[std::size_t(k)];
    EXPECT_EQ(cap.handle.mask, (DofMask{true, true, true, false, true, true}));
    // Approached along the axis, into the cylinder.
    EXPECT_NEAR(std::abs(cap.handle.position.R.col(0).dot(cylinderAxis)), 1.0, 1e-12);
    EXPECT_GT(cap.handle.position.R.col(0).dot(origin.t - cap.handle.position.t), 0.0);
  }
  // Too wide for the gripper: no proposal.
  HandleSuggestionOptions narrow;
  narrow.maxOpening = 0.05;
  EXPECT_TRUE(suggestHandles(can, "body", narrow).empty());
}

}  // namespace
}  // namespace afford::editor
