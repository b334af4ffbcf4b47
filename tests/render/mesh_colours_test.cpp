// Mesh material colours: a COLLADA file and an OBJ with its MTL, each with two sub-meshes of
// different colours, drawn by the offscreen renderer in those colours (pixel checks); the
// URDF colour for what the file does not colour; STL meshes take the URDF or part colour.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "afford/io/mesh_loader.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/builder.hpp"
#include "afford/render/camera.hpp"
#include "afford/render/offscreen_renderer.hpp"
#include "afford/render/picking.hpp"
#include "afford/render/scene.hpp"
#include "test_support.hpp"

namespace afford::render {
namespace {

namespace fs = std::filesystem;

class TempFolder {
 public:
  TempFolder()
      : path_(fs::path(testing::TempDir()) / ("mesh-colours-" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempFolder() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name, std::ios::binary) << text;
    return path_ / name;
  }

 private:
  fs::path path_;
};

// Two unit-wide squares in the z = 0 plane facing +z: the left one (x < 0) red, the right one
// (x > 0) blue, as two COLLADA geometries with their own materials.
std::string twoSquaresDae() {
  auto geometry = [](const std::string& id, double x0, const std::string& material) {
    const std::string a = std::to_string(x0), b = std::to_string(x0 + 0.5);
    return "<geometry id=\"" + id + "\"><mesh><source id=\"" + id + "-p\"><float_array id=\"" + id +
           "-a\" count=\"12\">" + a + " -0.25 0 " + b + " -0.25 0 " + b + " 0.25 0 " + a +
           " 0.25 0</float_array><technique_common><accessor source=\"#" + id +
           "-a\" count=\"4\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" "
           "type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor></technique_common>"
           "</source><vertices id=\"" +
           id + "-v\"><input semantic=\"POSITION\" source=\"#" + id +
           "-p\"/></vertices><triangles material=\"" + material +
           "\" count=\"2\"><input semantic=\"VERTEX\" source=\"#" + id +
           "-v\" offset=\"0\"/><p>0 1 2 0 2 3</p></triangles></mesh></geometry>";
  };
  auto effect = [](const std::string& id, const std::string& rgb) {
    return "<effect id=\"" + id +
           "\"><profile_COMMON><technique sid=\"t\"><lambert><diffuse>"
           "<color>" +
           rgb +
           " 1</color></diffuse></lambert></technique></profile_COMMON>"
           "</effect>";
  };
  auto node = [](const std::string& geometry, const std::string& material) {
    return "<node><instance_geometry url=\"#" + geometry +
           "\"><bind_material><technique_common><instance_material symbol=\"" + material +
           "\" target=\"#" + material +
           "\"/></technique_common></bind_material>"
           "</instance_geometry></node>";
  };
  return R"(<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><unit meter="1"/><up_axis>Z_UP</up_axis></asset>
<library_effects>)" +
         effect("red-fx", "0.9 0.1 0.1") + effect("blue-fx", "0.1 0.1 0.9") +
         R"(</library_effects><library_materials>
<material id="red"><instance_effect url="#red-fx"/></material>
<material id="blue"><instance_effect url="#blue-fx"/></material>
</library_materials><library_geometries>)" +
         geometry("left", -0.5, "red") + geometry("right", 0.0, "blue") +
         R"(</library_geometries><library_visual_scenes><visual_scene id="s">)" +
         node("left", "red") + node("right", "blue") +
         R"(</visual_scene></library_visual_scenes><scene><instance_visual_scene url="#s"/>
</scene></COLLADA>)";
}

// The same two squares as an OBJ with its MTL beside it.
void writeTwoSquaresObj(const TempFolder& dir) {
  dir.write("squares.mtl", "newmtl red\nKd 0.9 0.1 0.1\nnewmtl blue\nKd 0.1 0.1 0.9\n");
  dir.write("squares.obj",
            "mtllib squares.mtl\n"
            "v -0.5 -0.25 0\nv 0 -0.25 0\nv 0 0.25 0\nv -0.5 0.25 0\n"
            "v 0 -0.25 0\nv 0.5 -0.25 0\nv 0.5 0.25 0\nv 0 0.25 0\n"
            "o left\nusemtl red\nf 1 2 3\nf 1 3 4\n"
            "o right\nusemtl blue\nf 5 6 7\nf 5 7 8\n");
}

// A robot of one link whose visual is `mesh` (URDF colour `rgba` when not empty).
std::shared_ptr<const Model> modelWith(const fs::path& mesh, const std::string& rgba = "") {
  const std::string material =
      rgba.empty() ? "" : "<material name=\"m\"><color rgba=\"" + rgba + "\"/></material>";
  const std::string urdf =
      "<robot name=\"r\"><link name=\"base\"><visual><geometry><mesh "
      "filename=\"" +
      mesh.string() + "\"/></geometry>" + material + "</visual></link></robot>";
  ModelBuilder b;
  b.add("r", parseUrdfString(urdf, "r.urdf", mesh.parent_path()));
  return b.build();
}

struct Pixels {
  std::array<int, 3> left, right;
};

// The colour at the centre of each square, seen from above.
Pixels render(const std::shared_ptr<const Model>& model) {
  Scene scene(model, model->neutralConfiguration());
  OffscreenRenderer renderer(RenderOptions{200, 120});
  CameraFit fit;
  fit.view = View::Top;
  const Camera camera = fitCamera(scene.bounds(), 200.0 / 120.0, fit);
  const Image image = renderer.render(*scene.root(), camera);
  auto at = [&](const Vector3& p) {
    const auto px = projectToPixel(camera, 200, 120, p);
    EXPECT_TRUE(px.has_value());
    const std::uint8_t* c = image.pixel(int(px->x()), int(px->y()));
    return std::array<int, 3>{c[0], c[1], c[2]};
  };
  return {at(Vector3(-0.25, 0, 0)), at(Vector3(0.25, 0, 0))};
}

bool reddish(const std::array<int, 3>& c) {
  return c[0] > 2 * c[2] + 40 && c[0] > 2 * c[1] + 40;
}
bool bluish(const std::array<int, 3>& c) {
  return c[2] > 2 * c[0] + 40 && c[2] > 2 * c[1] + 40;
}

TEST(MeshColours, ColladaMaterialsAreKeptPerSubMeshAndDrawn) {
  TempFolder dir;
  const fs::path dae = dir.write("squares.dae", twoSquaresDae());
  const auto mesh = loadMesh(dae);
  ASSERT_EQ(mesh->triangles.size(), 4u);
  ASSERT_EQ(mesh->colours.size(), 2u);
  EXPECT_EQ(mesh->colours[0].firstTriangle, 0);
  EXPECT_EQ(mesh->colours[0].triangleCount, 2);
  EXPECT_TRUE(mesh->colours[0].rgba.isApprox(Eigen::Vector4d(0.9, 0.1, 0.1, 1), 1e-6))
      << mesh->colours[0].rgba.transpose();
  EXPECT_TRUE(mesh->colours[1].rgba.isApprox(Eigen::Vector4d(0.1, 0.1, 0.9, 1), 1e-6));
  // The file's colours win over the URDF's; without them the part is orange.
  for (const std::string urdfColour : {"", "0 1 0 1"}) {
    SCOPED_TRACE(urdfColour);
    const Pixels p = render(modelWith(dae, urdfColour));
    EXPECT_TRUE(reddish(p.left)) << p.left[0] << " " << p.left[1] << " " << p.left[2];
    EXPECT_TRUE(bluish(p.right)) << p.right[0] << " " << p.right[1] << " " << p.right[2];
  }
}

TEST(MeshColours, ObjWithItsMtlIsDrawnInItsColours) {
  TempFolder dir;
  writeTwoSquaresObj(dir);
  const Pixels p = render(modelWith(dir.path() / "squares.obj"));
  EXPECT_TRUE(reddish(p.left)) << p.left[0] << " " << p.left[1] << " " << p.left[2];
  EXPECT_TRUE(bluish(p.right)) << p.right[0] << " " << p.right[1] << " " << p.right[2];
}

TEST(MeshColours, MeshesWithoutMaterialsTakeTheUrdfColour) {
  TempFolder dir;
  const fs::path stl = dir.path() / "cube.stl";
  test::writeBoxStl(stl, Vector3(1, 1, 1));
  EXPECT_TRUE(loadMesh(stl)->colours.empty());
  const Pixels green = render(modelWith(stl, "0.1 0.8 0.1 1"));
  EXPECT_GT(green.left[1], 2 * green.left[0]) << green.left[0] << " " << green.left[1];
}

}  // namespace
}  // namespace afford::render
