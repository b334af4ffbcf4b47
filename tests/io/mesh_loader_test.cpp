#include "afford/io/mesh_loader.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <cstring>
#include <sstream>

#include "afford/cell/cell.hpp"
#include "afford/io/urdf.hpp"
#include "io_test_util.hpp"

namespace afford {
namespace {

using test::TempDir;

// Box [0,sx] x [0,sy] x [0,sz]: 8 corners, 12 triangles, outward normals.
const int kCubeFaces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                               {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
std::vector<Vector3> boxCorners(double sx, double sy, double sz) {
  return {{0, 0, 0},  {sx, 0, 0},  {sx, sy, 0},  {0, sy, 0},
          {0, 0, sz}, {sx, 0, sz}, {sx, sy, sz}, {0, sy, sz}};
}

std::string asciiStl(double sx, double sy, double sz) {
  const auto v = boxCorners(sx, sy, sz);
  std::ostringstream s;
  s << "solid cube\n";
  for (const auto& f : kCubeFaces) {
    s << " facet normal 0 0 0\n  outer loop\n";
    for (int i : f) s << "   vertex " << v[i].x() << " " << v[i].y() << " " << v[i].z() << "\n";
    s << "  endloop\n endfacet\n";
  }
  s << "endsolid cube\n";
  return s.str();
}

std::string binaryStl(double sx, double sy, double sz) {
  const auto v = boxCorners(sx, sy, sz);
  std::string out(80, ' ');
  auto put = [&](const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); };
  const std::uint32_t n = 12;
  put(&n, 4);
  for (const auto& f : kCubeFaces) {
    float normal[3] = {0, 0, 0};
    put(normal, sizeof normal);
    for (int i : f) {
      float p[3] = {float(v[i].x()), float(v[i].y()), float(v[i].z())};
      put(p, sizeof p);
    }
    const std::uint16_t attr = 0;
    put(&attr, 2);
  }
  return out;
}

std::string obj(double sx, double sy, double sz) {
  // Quads, so that triangulation is exercised: 6 faces -> 12 triangles.
  const auto v = boxCorners(sx, sy, sz);
  std::ostringstream s;
  for (const auto& p : v) s << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
  s << "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  return s.str();
}

std::string dae(double sx, double sy, double sz, const std::string& unit, const std::string& up) {
  const auto v = boxCorners(sx, sy, sz);
  std::ostringstream pos, idx;
  for (const auto& p : v) pos << p.x() << " " << p.y() << " " << p.z() << " ";
  for (const auto& f : kCubeFaces) idx << f[0] << " " << f[1] << " " << f[2] << " ";
  std::ostringstream s;
  s << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>)"
    << (unit.empty() ? "" : "<unit name=\"u\" meter=\"" + unit + "\"/>")
    << (up.empty() ? "" : "<up_axis>" + up + "</up_axis>") << R"(</asset>
  <library_geometries>
    <geometry id="box" name="box"><mesh>
      <source id="box-pos">
        <float_array id="box-pos-array" count="24">)"
    << pos.str() << R"(</float_array>
        <technique_common><accessor source="#box-pos-array" count="8" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="box-vtx"><input semantic="POSITION" source="#box-pos"/></vertices>
      <triangles count="12"><input semantic="VERTEX" source="#box-vtx" offset="0"/><p>)"
    << idx.str() << R"(</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene"><node id="n" name="n"><instance_geometry url="#box"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
  return s.str();
}

void expectBounds(const Mesh& m, const Vector3& lo, const Vector3& hi, double tol = 1e-6) {
  Vector3 mn = Vector3::Constant(1e300), mx = Vector3::Constant(-1e300);
  for (const auto& v : m.vertices) {
    mn = mn.cwiseMin(v);
    mx = mx.cwiseMax(v);
  }
  EXPECT_LT((mn - lo).norm(), tol) << "min " << mn.transpose() << " expected " << lo.transpose();
  EXPECT_LT((mx - hi).norm(), tol) << "max " << mx.transpose() << " expected " << hi.transpose();
}

// Signed volume (positive when the triangles face outward).
double volume(const Mesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  return v;
}

TEST(MeshLoader, AsciiAndBinaryStlUnitCube) {
  TempDir dir;
  for (const auto& [name, text] :
       {std::pair{"ascii.stl", asciiStl(1, 1, 1)}, std::pair{"binary.stl", binaryStl(1, 1, 1)}}) {
    const auto mesh = loadMesh(dir.write(name, text));
    EXPECT_EQ(mesh->triangles.size(), 12u) << name;
    expectBounds(*mesh, Vector3::Zero(), Vector3::Ones());
    EXPECT_NEAR(volume(*mesh), 1.0, 1e-9) << name;
    EXPECT_EQ(mesh->source, (dir.path() / name).string());
  }
}

TEST(MeshLoader, ObjQuadsAreTriangulated) {
  TempDir dir;
  const auto mesh = loadMesh(dir.write("cube.obj", obj(1, 1, 1)));
  EXPECT_EQ(mesh->triangles.size(), 12u);
  expectBounds(*mesh, Vector3::Zero(), Vector3::Ones());
  EXPECT_NEAR(volume(*mesh), 1.0, 1e-9);
}

TEST(MeshLoader, ScaleIsAppliedPerAxisAndMirroringKeepsNormalsOutward) {
  TempDir dir;
  const auto p = dir.write("cube.stl", binaryStl(1, 1, 1));
  const auto mesh = loadMesh(p, Vector3(2, 3, 0.5));
  expectBounds(*mesh, Vector3::Zero(), Vector3(2, 3, 0.5));
  EXPECT_NEAR(volume(*mesh), 3.0, 1e-9);
  const auto mirrored = loadMesh(p, Vector3(-1, 1, 1));
  expectBounds(*mirrored, Vector3(-1, 0, 0), Vector3(0, 1, 1));
  EXPECT_NEAR(volume(*mirrored), 1.0, 1e-9);
}

TEST(MeshLoader, DegenerateFacesAreDropped) {
  TempDir dir;
  std::string text = obj(1, 1, 1) + "f 1 1 2\nf 1 2 2\n";  // two degenerate triangles
  const auto mesh = loadMesh(dir.write("cube.obj", text));
  EXPECT_EQ(mesh->triangles.size(), 12u);
}

// assimp 5.2 applies <unit meter> and, unless told otherwise, rotates every COLLADA scene to
// Y-up. Afford keeps the unit and, by default, ignores <up_axis> (ROS convention).
TEST(MeshLoader, ColladaUnitIsHonoured) {
  TempDir dir;
  const auto mesh = loadMesh(dir.write("cm.dae", dae(1, 2, 3, "0.01", "Z_UP")));
  EXPECT_EQ(mesh->triangles.size(), 12u);
  expectBounds(*mesh, Vector3::Zero(), Vector3(0.01, 0.02, 0.03), 1e-9);
  const auto noUnit = loadMesh(dir.write("m.dae", dae(1, 2, 3, "", "")));
  expectBounds(*noUnit, Vector3::Zero(), Vector3(1, 2, 3), 1e-9);
}

// A letter inside a COLLADA number list made assimp push indices until memory ran out
// (afford_fuzz_mesh): such a list is refused with its line before assimp reads the file.
TEST(MeshLoader, ColladaNumberListsHoldingOtherCharactersAreRefusedWithTheirLine) {
  const std::string good = dae(1, 2, 3, "", "Z_UP");
  EXPECT_EQ(loadMeshFromMemory(good, "box.dae")->triangles.size(), 12u);
  // The list's start tag, not a longer tag that begins with its name (<p> against <param>).
  const auto listAt = [](const std::string& text, const std::string& list) {
    return std::min(text.find("<" + list + ">"), text.find("<" + list + " "));
  };
  for (const auto& [list, junk] : std::vector<std::pair<std::string, std::string>>{
           {"p", "a"}, {"p", "#"}, {"float_array", "x"}, {"float_array", "/"}}) {
    SCOPED_TRACE(list + " " + junk);
    std::string bad = good;
    const std::size_t at = bad.find(' ', bad.find('>', listAt(bad, list)) + 1);
    bad.insert(at, junk);
    const int line = 1 + static_cast<int>(std::count(bad.begin(), bad.begin() + at, '\n'));
    const ImportError e = test::expectImportError([&] { loadMeshFromMemory(bad, "bad.dae"); });
    EXPECT_NE(std::string(e.what()).find("line " + std::to_string(line) + ": the COLLADA list <" +
                                         list + "> holds '" + junk + "'"),
              std::string::npos)
        << e.what();
  }
  // assimp falls back on any importer whose signature it finds (the COLLADA token in the first
  // 200 bytes): the same list behind a control byte, named .glb or .stl, is refused too (the
  // mesh fuzz target's mutated Blender export made assimp 5.2 allocate 3 GB).
  std::string hidden = good;
  hidden.insert(hidden.find(' ', hidden.find('>', listAt(hidden, "p")) + 1), "!");
  for (const char* name : {"bad.glb", "bad.stl", "bad.obj"}) {
    const ImportError e =
        test::expectImportError([&] { loadMeshFromMemory("\x01" + hidden, name); });
    EXPECT_NE(std::string(e.what()).find("the COLLADA list <p> holds '!'"), std::string::npos)
        << name << ": " << e.what();
  }
  // Numbers in every form COLLADA writes them are accepted.
  std::string forms = good;
  const std::size_t text = forms.find('>', forms.find("<float_array")) + 1;
  forms.insert(text, "+0.5e-1 -1E+2 ");
  forms.replace(forms.find("count=\"24\""), 10, "count=\"26\"");
  EXPECT_NO_THROW(loadMeshFromMemory(forms, "forms.dae"));
}

TEST(MeshLoader, ColladaUpAxisIgnoredByDefault) {
  TempDir dir;
  for (const char* up : {"Z_UP", "Y_UP"}) {
    const auto mesh = loadMesh(dir.write(std::string(up) + ".dae", dae(1, 2, 3, "0.01", up)));
    expectBounds(*mesh, Vector3::Zero(), Vector3(0.01, 0.02, 0.03), 1e-9);
  }
}

TEST(MeshLoader, ColladaUpAxisHonouredOnRequest) {
  TempDir dir;
  MeshLoadOptions opt;
  opt.honourColladaUpAxis = true;
  const auto z = loadMesh(dir.write("z.dae", dae(1, 2, 3, "0.01", "Z_UP")), Vector3::Ones(), opt);
  expectBounds(*z, Vector3::Zero(), Vector3(0.01, 0.02, 0.03), 1e-9);
  // Y up becomes Z up: (x, y, z) -> (x, -z, y).
  const auto y = loadMesh(dir.write("y.dae", dae(1, 2, 3, "0.01", "Y_UP")), Vector3::Ones(), opt);
  expectBounds(*y, Vector3(0, -0.03, 0), Vector3(0.01, 0, 0.02), 1e-9);
  EXPECT_NEAR(volume(*y), 6e-6, 1e-12);
  // The URDF scale applies after the unit and the axis change, in the link frame.
  const auto ys = loadMesh(dir.path() / "y.dae", Vector3(1, 1, 10), opt);
  expectBounds(*ys, Vector3(0, -0.03, 0), Vector3(0.01, 0, 0.2), 1e-7);  // float vertices
}

TEST(MeshLoader, CacheReturnsTheSamePointerPerPathAndScale) {
  TempDir dir;
  const auto p = dir.write("cube.stl", binaryStl(1, 1, 1));
  MeshCache cache;
  const auto a = cache.load(p);
  const auto b = cache.load(dir.path() / "." / "cube.stl");
  EXPECT_EQ(a.get(), b.get());
  const auto c = cache.load(p, Vector3(2, 2, 2));
  EXPECT_NE(a.get(), c.get());
  EXPECT_EQ(cache.load(p, Vector3(2, 2, 2)).get(), c.get());
  EXPECT_EQ(cache.size(), 2u);
}

TEST(MeshLoader, MissingUnreadableOrEmptyMeshNamesTheFile) {
  TempDir dir;
  const auto missing = dir.path() / "nope.stl";
  auto e = test::expectImportError([&] { loadMesh(missing); });
  EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();

  const auto garbage = dir.write("garbage.stl", "this is not a mesh at all");
  e = test::expectImportError([&] { loadMesh(garbage); });
  EXPECT_NE(std::string(e.what()).find(garbage.string()), std::string::npos) << e.what();

  const auto empty = dir.write("empty.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  e = test::expectImportError([&] { loadMesh(empty); });
  EXPECT_NE(std::string(e.what()).find(empty.string()), std::string::npos) << e.what();
}

TEST(MeshLoader, MemoryBytesGiveTheSameMeshAsTheFile) {
  TempDir dir;
  for (const auto& [name, text] :
       {std::pair{"ascii.stl", asciiStl(1, 2, 3)}, std::pair{"binary.stl", binaryStl(1, 2, 3)}}) {
    const auto fromFile = loadMesh(dir.write(name, text), Vector3(1, 1, 2));
    const auto fromMemory = loadMeshFromMemory(text, name, Vector3(1, 1, 2));
    ASSERT_EQ(fromMemory->vertices.size(), fromFile->vertices.size()) << name;
    ASSERT_EQ(fromMemory->triangles.size(), fromFile->triangles.size()) << name;
    for (std::size_t i = 0; i < fromFile->vertices.size(); ++i)
      EXPECT_TRUE(fromMemory->vertices[i].isApprox(fromFile->vertices[i])) << name << " " << i;
    EXPECT_EQ(fromMemory->source, name);
    EXPECT_NEAR(volume(*fromMemory), 12.0, 1e-9);
  }
  auto e = test::expectImportError([&] { loadMeshFromMemory("", "part.stl"); });
  EXPECT_NE(std::string(e.what()).find("part.stl"), std::string::npos) << e.what();
  e = test::expectImportError([&] { loadMeshFromMemory("not a mesh", "junk.stl"); });
  EXPECT_NE(std::string(e.what()).find("junk.stl"), std::string::npos) << e.what();
}

// A one-link object whose collision and visual are the same STL file, by relative path.
std::string meshObjectUrdf(const std::string& uri) {
  return "<robot name=\"part\"><link name=\"base\">"
         "<visual><geometry><mesh filename=\"" +
         uri +
         "\"/></geometry></visual>"
         "<collision><geometry><mesh filename=\"" +
         uri +
         "\" scale=\"2 2 2\"/></geometry>"
         "</collision></link></robot>";
}

TEST(EmbeddedMeshes, ACellLoadsItsStoredMeshesWithoutTheFiles) {
  TempDir dir;
  const std::string stl = binaryStl(1, 1, 1);
  dir.write("meshes/cube.stl", stl);
  CellDescription cell;
  cell.name = "embedded";
  CellPart part;
  part.prefix = "part";
  part.kind = PartKind::Environment;
  part.source.urdfName = (dir.path() / "part.urdf").string();
  part.source.urdf = meshObjectUrdf("meshes/cube.stl");
  part.source.baseDirectory = dir.path().string();
  std::vector<std::string> warnings;
  embedMeshes(part.source, ImportOptions(), &warnings);
  EXPECT_TRUE(warnings.empty());
  ASSERT_EQ(part.source.meshes.size(), 1u);
  EXPECT_EQ(part.source.meshes.at("meshes/cube.stl"), stl);

  // The files are gone and the base directory points nowhere: the bytes suffice.
  std::filesystem::remove_all(dir.path() / "meshes");
  part.source.baseDirectory = "/nonexistent";
  cell.parts.push_back(part);
  const Cell built = buildCell(cell, ImportOptions());
  ASSERT_FALSE(built.model->collisionGeometries.empty());
  double collisionVolume = 0.0;
  for (const auto& g : built.model->collisionGeometries)
    if (const auto* m = std::get_if<MeshShape>(&g.shape)) collisionVolume += volume(*m->mesh);
  EXPECT_NEAR(collisionVolume, 8.0, 1e-9);  // scale 2 on a unit cube

  // A URI that is not stored is named, and the model is not half-loaded from disk.
  cell.parts[0].source.meshes.clear();
  cell.parts[0].source.meshes["other.stl"] = stl;
  const auto e = test::expectImportError([&] { buildCell(cell, ImportOptions()); });
  EXPECT_NE(std::string(e.what()).find("meshes/cube.stl"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("not stored"), std::string::npos) << e.what();
}

TEST(EmbeddedMeshes, AMissingCollisionMeshCannotBeEmbedded) {
  TempDir dir;
  ModelSource source;
  source.urdfName = "part.urdf";
  source.urdf = meshObjectUrdf("absent.stl");
  source.baseDirectory = dir.path().string();
  const auto e = test::expectImportError([&] { embedMeshes(source, ImportOptions()); });
  EXPECT_NE(std::string(e.what()).find("absent.stl"), std::string::npos) << e.what();
  EXPECT_TRUE(source.meshes.empty());
}

}  // namespace
}  // namespace afford
