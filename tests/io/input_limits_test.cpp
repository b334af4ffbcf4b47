// The loaders' defences against hostile files (afford/io/input_limits.hpp and the checks of
// docs/import-formats.md "Hostile input"), on the library: only regular files, size caps,
// mesh headers checked against the bytes, iterative walks, mimic cycles, values and names.
// The same classes run through the real executable in tests/hostile.
#include "afford/io/input_limits.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <cctype>
#include <tuple>

#include <cmath>

#include "afford/io/import.hpp"
#include "afford/io/package_resolver.hpp"
#include "afford/model/builder.hpp"
#include "afford/scene/scene_file.hpp"
#include "io_test_util.hpp"

namespace afford {
namespace {

using test::expectImportError;
using test::TempDir;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

ImportOptions noRos() {
  ImportOptions o;
  o.useRosPackagePath = false;
  return o;
}

TEST(ReadInputFile, ReadsARegularFileWhole) {
  TempDir dir;
  std::string bytes(200000, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 7919 % 251);
  EXPECT_EQ(readInputFile(dir.write("f.bin", bytes), "mesh"), bytes);
}

TEST(ReadInputFile, RefusesWhatIsNotARegularFileAtOnce) {
  TempDir dir;
  const auto fifo = dir.path() / "pipe.urdf";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::filesystem::create_directories(dir.path() / "folder.urdf");
  const std::vector<std::pair<std::filesystem::path, std::string>> cases = {
      {fifo, "a FIFO"},
      {dir.path() / "folder.urdf", "a directory"},
      {"/dev/zero", "a character device"},
      {dir.path() / "missing.urdf", "does not exist"}};
  for (const auto& [path, what] : cases) {
    // A FIFO without a writer would block a plain open forever: returning is the point.
    const ImportError e = expectImportError([&] { readInputFile(path, "URDF"); });
    EXPECT_EQ(e.file(), path.string());
    EXPECT_TRUE(contains(e.what(), what)) << e.what();
    EXPECT_TRUE(contains(e.what(), "URDF file '" + path.string() + "'")) << e.what();
  }
}

TEST(ReadInputFile, TheLoadersUseIt) {
  TempDir dir;
  const auto fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_TRUE(contains(expectImportError([&] { loadUrdfFile(fifo); }).what(), "FIFO"));
  EXPECT_TRUE(contains(expectImportError([&] { loadSrdfFile(fifo); }).what(), "FIFO"));
  EXPECT_TRUE(contains(expectImportError([&] { loadSceneFile(fifo); }).what(), "FIFO"));
  EXPECT_TRUE(contains(expectImportError([&] { loadMesh(fifo); }).what(), "FIFO"));
  EXPECT_TRUE(contains(expectImportError([&] { loadMesh("/dev/zero"); }).what(), "device"));
}

TEST(ReadInputFile, LimitTextNamesTheVariable) {
  EXPECT_EQ(limitText(10, "AFFORD_MAX_LINKS"), "10 (set AFFORD_MAX_LINKS to raise it)");
  EXPECT_GT(inputLimits().maxFileBytes, std::uint64_t{1} << 20);
}

// --- URDF --------------------------------------------------------------------------------------

std::string chainUrdf(std::size_t n, const std::string& jointType = "fixed",
                      const std::string& mimicOfFirst = "") {
  std::string s = "<robot name=\"c\">\n";
  for (std::size_t i = 0; i <= n; ++i) s += "<link name=\"l" + std::to_string(i) + "\"/>\n";
  for (std::size_t i = 0; i < n; ++i) {
    s += "<joint name=\"j" + std::to_string(i) + "\" type=\"" + jointType + "\"><parent link=\"l" +
         std::to_string(i) + "\"/><child link=\"l" + std::to_string(i + 1) + "\"/>";
    if (jointType == "revolute")
      s += "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
    if (i == 0 && !mimicOfFirst.empty()) s += "<mimic joint=\"" + mimicOfFirst + "\"/>";
    s += "</joint>\n";
  }
  return s + "</robot>\n";
}

TEST(HostileUrdf, ALongChainBuildsWithoutRecursion) {
  // 19,999 links: within the default limit; names sorting against the tree order would make
  // urdfdom free its links recursively, and the builder walks the tree with a stack.
  const RobotDescription robot = parseUrdfString(chainUrdf(19998, "revolute"), "c.urdf", ".");
  ASSERT_EQ(robot.links.size(), 19999u);
  const auto model = ModelBuilder().add("c", robot).build();
  EXPECT_EQ(model->nq, 19998);
}

TEST(HostileUrdf, MoreLinksThanTheLimitAreRefusedNamingTheVariable) {
  const ImportError e = expectImportError(
      [&] { parseUrdfString(chainUrdf(inputLimits().maxLinks + 1), "big.urdf", "."); });
  EXPECT_EQ(e.file(), "big.urdf");
  EXPECT_EQ(e.line(), 1);
  EXPECT_TRUE(contains(e.what(), "AFFORD_MAX_LINKS")) << e.what();
}

TEST(HostileUrdf, MimicCyclesAreRefusedWithTheJointNames) {
  const ImportError self =
      expectImportError([&] { parseUrdfString(chainUrdf(3, "revolute", "j0"), "m.urdf", "."); });
  EXPECT_TRUE(contains(self.what(), "joint 'j0' mimics itself")) << self.what();
  EXPECT_GT(self.line(), 0);

  std::string cycle = chainUrdf(3, "revolute");
  auto addMimic = [&](const std::string& joint, const std::string& target) {
    const std::string key = "<joint name=\"" + joint + "\" type=\"revolute\">";
    cycle.replace(cycle.find(key), key.size(), key + "<mimic joint=\"" + target + "\"/>");
  };
  addMimic("j0", "j1");
  addMimic("j1", "j2");
  addMimic("j2", "j0");
  const ImportError e = expectImportError([&] { parseUrdfString(cycle, "m.urdf", "."); });
  EXPECT_TRUE(contains(e.what(), "'j0' -> 'j1' -> 'j2' -> 'j0'")) << e.what();

  const ImportError unknown =
      expectImportError([&] { parseUrdfString(chainUrdf(2, "revolute", "ghost"), "m.urdf", "."); });
  EXPECT_TRUE(contains(unknown.what(), "mimics unknown joint 'ghost'")) << unknown.what();
}

// Joints that do not make one tree: urdfdom refuses them too, but leaked the links it had
// connected (found by the URDF fuzz target) and named no line. Each is refused by the scan,
// at the joint or link to change, with the names involved.
TEST(HostileUrdf, LinksThatAreNotOneTreeAreRefusedAtTheJointToChange) {
  const auto refuse = [](std::string urdf, const std::vector<std::string>& words, int line) {
    SCOPED_TRACE(urdf);
    const ImportError e = expectImportError([&] { parseUrdfString(urdf, "t.urdf", "."); });
    for (const std::string& w : words) EXPECT_TRUE(contains(e.what(), w)) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
  };
  const auto joint = [](const std::string& name, const std::string& parent,
                        const std::string& child) {
    return "<joint name=\"" + name + "\" type=\"fixed\"><parent link=\"" + parent +
           "\"/><child link=\"" + child + "\"/></joint>\n";
  };
  const std::string links =
      "<robot name=\"t\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n"
      "<link name=\"c\"/>\n";  // lines 1-4
  refuse(links + joint("ab", "a", "b") + joint("bb", "b", "b") + "</robot>",
         {"joint 'bb' connects link 'b' to itself"}, 6);
  refuse(links + joint("ab", "a", "b") + joint("ghost", "b", "d") + "</robot>",
         {"joint 'ghost' names unknown child link 'd'"}, 6);
  refuse(links + joint("ab", "a", "b") + joint("cb", "c", "b") + "</robot>",
         {"link 'b' is the child of joint 'ab' (line 5) and of joint 'cb'"}, 6);
  refuse(links + joint("ab", "a", "b") + "</robot>", {"two root links, 'a' (line 2) and 'c'"}, 4);
  // a is the root; b and c hold each other up. A loop is reported at the parent joint of its
  // first link in file order.
  refuse(links + joint("bc", "b", "c") + joint("cb", "c", "b") + "</robot>",
         {"the joints 'cb' <- 'bc' form a loop", "root link 'a' does not reach"}, 6);
  refuse(links + joint("ab", "a", "b") + joint("bc", "b", "c") + joint("ca", "c", "a") + "</robot>",
         {"the joints 'ca' <- 'bc' <- 'ab' form a loop", "no link is left as the root"}, 7);
  // A tree in any order of its elements is accepted.
  const RobotDescription tree = parseUrdfString(
      "<robot name=\"t\">" + joint("bc", "b", "c") + "<link name=\"c\"/><link name=\"b\"/>" +
          joint("ab", "a", "b") + "<link name=\"a\"/></robot>",
      "t.urdf", ".");
  EXPECT_EQ(tree.rootLink, "a");
}

TEST(HostileUrdf, TheBuilderRefusesAMimicOfAMimicInAnyOrder) {
  // Descriptions built in code bypass the URDF scan: the builder judges on the description.
  for (bool masterFirst : {true, false}) {
    RobotDescription robot = parseUrdfString(chainUrdf(3, "revolute"), "m.urdf", ".");
    robot.joints[masterFirst ? 1 : 0].mimic = MimicDescription{masterFirst ? "j0" : "j1", 1, 0};
    robot.joints[masterFirst ? 2 : 1].mimic = MimicDescription{masterFirst ? "j1" : "j2", 1, 0};
    try {
      ModelBuilder().add("p", robot).build();
      ADD_FAILURE() << "a mimic of a mimic was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(contains(e.what(), "itself mimics")) << e.what();
    }
    robot.joints[0].mimic = MimicDescription{"j0", 1, 0};
    EXPECT_THROW(ModelBuilder().add("p", robot).build(), std::invalid_argument);
  }
}

std::string oneJoint(const std::string& limit, const std::string& shape = "<box size=\"1 1 1\"/>") {
  return "<robot name=\"r\"><link name=\"a\"><collision><geometry>" + shape +
         "</geometry></collision></link><link name=\"b\"/><joint name=\"j\" type=\"revolute\">"
         "<parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>" +
         limit + "</joint></robot>";
}

TEST(HostileUrdf, WrongValuesAreRefusedNamingTheValue) {
  const std::string goodLimit = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {oneJoint(goodLimit, "<box size=\"1 0 1\"/>"), "'1 0 1': 0 is not a positive length"},
      {oneJoint(goodLimit, "<box size=\"1 -2 1\"/>"), "-2 is not a positive length"},
      {oneJoint(goodLimit, "<sphere radius=\"1e300\"/>"), "1e+300 is not a positive length"},
      {oneJoint(goodLimit, "<cylinder radius=\"1\" length=\"0\"/>"), "0 is not a positive"},
      {oneJoint(goodLimit, "<mesh filename=\"m.stl\" scale=\"1 0 1\"/>"), "not a usable scale"},
      {oneJoint("<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"-1\"/>"),
       "velocity limit -1 is negative"},
      {oneJoint("<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1e-300\"/>"),
       "velocity limit 1e-300 is below 1e-06"},
      {oneJoint("<limit lower=\"-1\" upper=\"1\" effort=\"-5\" velocity=\"1\"/>"),
       "effort limit -5 is negative"},
      {oneJoint("<limit lower=\"2\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"),
       "lower limit 2 is above upper limit 1"}};
  for (const auto& [text, message] : cases) {
    const ImportError e = expectImportError([&] { parseUrdfString(text, "v.urdf", ".", noRos()); });
    EXPECT_TRUE(contains(e.what(), message)) << e.what();
    EXPECT_EQ(e.file(), "v.urdf");
    EXPECT_EQ(e.line(), 1);
  }
}

TEST(HostileUrdf, VelocityZeroIsNoLimitWithOneWarning) {
  const RobotDescription robot = parseUrdfString(
      oneJoint("<limit lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"0\"/>"), "z.urdf", ".");
  ASSERT_EQ(robot.warnings.size(), 1u);
  EXPECT_TRUE(contains(robot.warnings[0], "velocity=\"0\" (j), read as no velocity limit"));
}

TEST(HostileUrdf, NamesMustBeUtf8WithoutControlCharacters) {
  for (const std::string& name :
       {std::string("a\xff"), std::string("caf\xe9"), std::string("a\xc0\xaf"),
        std::string("a\xed\xa0\x80"), std::string("a\x01"), std::string("a\xe2\x82")}) {
    const std::string text = "<robot name=\"r\"><link name=\"" + name + "\"/></robot>";
    const ImportError e = expectImportError([&] { parseUrdfString(text, "n.urdf", "."); });
    EXPECT_TRUE(contains(e.what(), "names must be UTF-8 text")) << e.what();
    // The message itself stays printable ASCII.
    for (unsigned char c : std::string(e.what())) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << e.what();
  }
  // Valid UTF-8 beyond ASCII is a name like any other.
  EXPECT_EQ(parseUrdfString("<robot name=\"r\"><link name=\"caf\xc3\xa9\"/></robot>", "n.urdf", ".")
                .links[0]
                .name,
            "caf\xc3\xa9");
}

TEST(HostilePackagePaths, NeverLeaveTheirPackage) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "pkg" / "meshes");
  dir.write("pkg/meshes/m.stl", "x");
  const PackageResolver resolver({dir.path()}, false);
  EXPECT_EQ(resolver.resolve("package://pkg/meshes/../meshes/m.stl", "."),
            (dir.path() / "pkg/meshes/m.stl").lexically_normal());
  for (const std::string& uri : {std::string("package://pkg/../../../../etc/passwd"),
                                 std::string("package://pkg/meshes/../../x.stl"),
                                 std::string("package://../pkg/meshes/m.stl"),
                                 std::string("package://./pkg/meshes/m.stl")}) {
    const ImportError e = expectImportError([&] { resolver.resolve(uri, "."); });
    EXPECT_TRUE(contains(e.what(), uri)) << e.what();
  }
  // Absolute file paths are the user's own files, kept on purpose.
  EXPECT_EQ(resolver.resolve("file:///etc/hostname", "."), std::filesystem::path("/etc/hostname"));
}

// --- SRDF --------------------------------------------------------------------------------------

TEST(HostileSrdf, PolygonSizesBeyondTheIndicesAreRefusedBeforeAnyCast) {
  for (const std::string& size : {std::string("18446744073709551615"), std::string("1e300"),
                                  std::string("9223372036854775808"), std::string("4")}) {
    const std::string text =
        "<robot name=\"r\"><contact name=\"c\"><link name=\"a\"/><point>0 0 "
        "0 1 0 0 0 1 0</point><shape>" +
        size + " 0 1 2</shape></contact></robot>";
    const ImportError e = expectImportError([&] { parseSrdfString(text, "s.srdf"); });
    EXPECT_TRUE(contains(e.what(), "indices but only 3 follow")) << e.what();
  }
}

TEST(HostileSrdf, QuaternionsFarFromUnitAreRefused) {
  for (const std::string& q :
       {std::string("1e308 0 0 0"), std::string("0 0 0 0"), std::string("2 0 0 0")}) {
    const std::string text = "<robot name=\"r\"><handle name=\"h\"><position>0 0 0 " + q +
                             "</position><link name=\"a\"/></handle></robot>";
    const ImportError e = expectImportError([&] { parseSrdfString(text, "q.srdf"); });
    EXPECT_TRUE(contains(e.what(), "a rotation quaternion must have norm 1")) << e.what();
  }
  // Rounded to 4 digits: accepted and normalized.
  const auto s = parseSrdfString(
      "<robot name=\"r\"><handle name=\"h\"><position>0 0 0 0.7071 0 "
      "0.7071 0</position><link name=\"a\"/></handle></robot>",
      "q.srdf");
  EXPECT_NEAR(
      (s.handles.at(0).position.R.transpose() * s.handles.at(0).position.R - Matrix3::Identity())
          .norm(),
      0.0, 1e-12);
}

// --- meshes ------------------------------------------------------------------------------------

TEST(HostileMeshes, HeaderCountsAreCheckedAgainstTheBytes) {
  const auto ply = [](const std::string& count) {
    return "ply\nformat binary_little_endian 1.0\nelement vertex " + count +
           "\nproperty float x\nproperty float y\nproperty float z\nend_header\n" +
           std::string(36, '\0');
  };
  // Within the count limit, but 12 bytes a vertex cannot fit in 36 bytes.
  const ImportError e = expectImportError([&] { loadMeshFromMemory(ply("10000000"), "big.ply"); });
  EXPECT_TRUE(contains(e.what(), "line 3: PLY element 'vertex' claims 10000000")) << e.what();
  EXPECT_TRUE(contains(e.what(), "the file holds only 36 bytes")) << e.what();
  const ImportError limit =
      expectImportError([&] { loadMeshFromMemory(ply("100000000"), "big.ply"); });
  EXPECT_TRUE(contains(limit.what(), "AFFORD_MAX_MESH_VERTICES")) << limit.what();
  // assimp reads the magic and the keywords in any case (the mesh fuzz target's "Ply" header
  // claiming 10^8 vertices hung it): so does the check.
  std::string shouted = ply("10000000");
  for (const char* word : {"ply", "format", "element", "property"}) {
    const std::size_t at = shouted.find(word);
    shouted[at] = static_cast<char>(std::toupper(static_cast<unsigned char>(shouted[at])));
  }
  const ImportError upper = expectImportError([&] { loadMeshFromMemory(shouted, "big.ply"); });
  EXPECT_TRUE(contains(upper.what(), "PLY element 'vertex' claims 10000000")) << upper.what();
  // ... and as tokens, not lines: a keyword glued to the version before it still counts.
  std::string glued = ply("10000000");
  glued.erase(glued.find("1.0\n") + 3, 1);
  const ImportError joined = expectImportError([&] { loadMeshFromMemory(glued, "big.ply"); });
  EXPECT_TRUE(contains(joined.what(), "line 2: PLY element 'vertex' claims 10000000"))
      << joined.what();
  std::string control = ply("10000000");
  control[control.find("1.0\n") + 3] = '\x02';  // a control byte separates as a space does
  const ImportError separated = expectImportError([&] { loadMeshFromMemory(control, "big.ply"); });
  EXPECT_TRUE(contains(separated.what(), "line 2: PLY element 'vertex' claims 10000000"))
      << separated.what();
  // A header statement outside PLY's grammar is refused with its line, whatever assimp would
  // make of it; comments may hold anything.
  for (const auto& [from, to, message] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"element vertex 1", "element v\xe7rtex 1", "outside printable ASCII"},
           {"element vertex 1", "element vertex 1 2", "element NAME COUNT"},
           {"property float x", "property flaot x", "property TYPE NAME"},
           {"property float x", "proprety float x", "is not a PLY header keyword"},
           {"format binary_little_endian", "format binary_middle_endian", "format ascii|"}}) {
    std::string text = ply("1");
    text.replace(text.find(from), from.size(), to);
    const ImportError refused = expectImportError([&] { loadMeshFromMemory(text, "bad.ply"); });
    EXPECT_TRUE(contains(refused.what(), message)) << refused.what();
  }
  // A header must declare vertices (assimp looped for ever over the body of one without).
  for (const std::string header : {"ply\nformat ascii 1.0\nend_header\n1 2\n",
                                   "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
                                   "end_header\n",
                                   "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar "
                                   "int vertex_indices\nend_header\n3 0 1 2\n"})
    EXPECT_TRUE(contains(expectImportError([&] { loadMeshFromMemory(header, "empty.ply"); }).what(),
                         "without a 'vertex' element"));
  std::string commented = ply("1");
  commented.insert(commented.find("element"), "comment made by \xe7 with element x 99\n");
  try {
    loadMeshFromMemory(commented, "commented.ply");
  } catch (const ImportError& e) {
    EXPECT_FALSE(contains(e.what(), "PLY header")) << e.what();
  }
  // The exact count loads.
  EXPECT_EQ(loadMeshFromMemory("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\nelement face 1\nproperty "
                               "list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 "
                               "0\n3 0 1 2\n",
                               "ok.ply")
                ->triangles.size(),
            1u);

  std::string stl(80, ' ');
  const std::uint32_t count = 1000000;
  stl.append(reinterpret_cast<const char*>(&count), 4);
  EXPECT_TRUE(contains(expectImportError([&] { loadMeshFromMemory(stl, "t.stl"); }).what(),
                       "claiming 1000000 triangles"));
}

TEST(HostileMeshes, OffFilesAreReadWholeBeforeAssimpReadsThem) {
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n";
  // What OFF allows loads: comments and blank lines in the header, optional normals, a quad
  // (triangulated), trailing colour numbers and comments on a line.
  EXPECT_EQ(
      loadMeshFromMemory(
          "# by hand\nOFF\n\n# counts\n4 2 0\n" + body + "3 0 1 2\n3 1 3 2 # upper\n", "ok.off")
          ->triangles.size(),
      2u);
  EXPECT_EQ(loadMeshFromMemory("OFF 4 1 0\n" + body + "4 0 1 3 2 255 0 0\n", "quad.off")
                ->triangles.size(),
            2u);
  EXPECT_EQ(loadMeshFromMemory("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n+0 1 0 0 0 1\n3 0 1 2\n",
                               "normals.off")
                ->triangles.size(),
            1u);
  // Each way an OFF file can disagree with its header is refused at its line.
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"OFF\n4 2 0\n" + body + "3 0 1 2\n0\n", "line 8: OFF face 1 has 0 indices"},
           {"OFF\n4 1 0\n" + body + "10 0 1 2 3 0 1 2 3 0 1\n", "faces of 1 to 9"},
           {"OFF\n4 1 0\n" + body + "3 0 1 4\n", "names vertex 4 of 4"},
           {"OFF\n4 1 0\n" + body + "3 0 1\n", "names 2 of its 3 indices"},
           {"OFF\n4 1 0\n" + body + "3 0 1 x\n", "vertex index 'x' is not a non-negative"},
           {"OFF\n4 1 0\n0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n", "line 3: OFF vertex 0 has 2"},
           {"OFF\n4 1 0\n0 0 z\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n", "holds 'z'"},
           {"NOFF\n4 1 0\n" + body + "3 0 1 2\n", "the header asks for 6"},
           {"OFF\n4 3 0\n" + body + "3 0 1 2\n", "ends after 1 face lines"},
           {"OFF\n4 1 0\n" + body + "# the face\n3 0 1 2\n", "line 7: an OFF face line without"},
           {"OFF\n4 1 0\n0 0 0\n\x01 0 0\n", "line 4: byte 1 in an OFF file"},
           {"COFFEE\n4 1 0\n", "line 1: an OFF file must start with its header word"},
           {"4 1 0\n" + body + "3 0 1 2\n", "not '4'"},
           {"XOFF\n4 1 0\n", "line 1: 'XOFF' is not an OFF header"},
           {"nOFF 5\n4 1 0\n", "dimension must be 1, 2 or 3"},
           {"OFF\n0 1 0\n", "needs vertices and faces"},
           {"OFF\n100000000 1 0\n", "AFFORD_MAX_MESH_VERTICES"},
           {"OFF\n4000 4000 0\n" + body, "the file is truncated"},
           {"OFF\n4 1 0\n0 0 0" + std::string(5000, ' ') + "\n", "longer than assimp's limit"}}) {
    const ImportError e = expectImportError([&] { loadMeshFromMemory(text, "bad.off"); });
    EXPECT_TRUE(contains(e.what(), "mesh file 'bad.off'")) << e.what();
    EXPECT_TRUE(contains(e.what(), message)) << "expected '" << message << "' in: " << e.what();
  }
}

TEST(HostileMeshes, BinaryGltfHeadersAndChunksAreCheckedBeforeAssimp) {
  const auto glb = [](std::uint32_t version, std::uint32_t total, std::uint32_t chunk,
                      const char* type, const std::string& json) {
    std::string s = "glTF";
    for (std::uint32_t w : {version, total, chunk}) s.append(reinterpret_cast<const char*>(&w), 4);
    return s + type + json;
  };
  const std::string json = R"({"asset":{"version":"2.0"}})";
  const std::uint32_t size = static_cast<std::uint32_t>(20 + json.size());
  for (const auto& [bytes, message] : std::vector<std::pair<std::string, std::string>>{
           {glb(1, size, json.size(), "JSON", json), "glTF of version 1"},
           {glb(0x12f35ff, size, json.size(), "JSON", json), "of version 19871231"},
           {glb(2, size + 4, json.size(), "JSON", json), "header gives"},
           {glb(2, size, json.size() + 100, "JSON", json), "claims"},
           {glb(2, size, json.size(), "BIN.", json), "first chunk is not its JSON"},
           {std::string("glTF\x02\0\0\0"), "too short"}}) {
    const ImportError e = expectImportError([&] { loadMeshFromMemory(bytes, "bad.glb"); });
    EXPECT_TRUE(contains(e.what(), "mesh file 'bad.glb'")) << e.what();
    EXPECT_TRUE(contains(e.what(), message)) << "expected '" << message << "' in: " << e.what();
  }
  // A .gltf must be JSON (assimp 5.2 read past the end of one that is not), checked with its
  // line; so must the JSON chunk of a .glb.
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"p~indexarrayOf ", "line 1: the glTF JSON does not parse"},
           {"31E436", "line 1: the glTF JSON does not parse"},
           {"{\"asset\":\n{\"version\": }}", "line 2: the glTF JSON does not parse"}}) {
    const ImportError e = expectImportError([&] { loadMeshFromMemory(text, "bad.gltf"); });
    EXPECT_TRUE(contains(e.what(), message)) << "expected '" << message << "' in: " << e.what();
  }
  const std::string broken = R"({"asset":{"version":"2.0"})";
  EXPECT_TRUE(contains(expectImportError([&] {
                         loadMeshFromMemory(
                             glb(2, 20 + broken.size(), broken.size(), "JSON", broken), "bad.glb");
                       }).what(),
                       "does not parse"));
  // A well-formed header passes the check (assimp then finds no mesh in it).
  try {
    loadMeshFromMemory(glb(2, size, json.size(), "JSON", json), "empty.glb");
  } catch (const ImportError& e) {
    EXPECT_FALSE(contains(e.what(), "binary glTF")) << e.what();
  }
}

TEST(HostileMeshes, XmlAndJsonNestingIsBoundedWhateverTheExtension) {
  std::string nodes;
  for (int k = 0; k < 20000; ++k) nodes += "<node>";
  for (const char* name : {"deep.dae", "deep.stl", "deep"}) {
    const ImportError e = expectImportError(
        [&] { loadMeshFromMemory("<?xml version=\"1.0\"?><COLLADA>" + nodes, name); });
    EXPECT_TRUE(contains(e.what(), "nested deeper than the limit")) << e.what();
    EXPECT_TRUE(contains(e.what(), "AFFORD_MAX_MESH_DEPTH")) << e.what();
  }
  const ImportError json = expectImportError([&] {
    loadMeshFromMemory("{\"a\":" + std::string(10000, '[') + std::string(10000, ']') + "}",
                       "deep.gltf");
  });
  EXPECT_TRUE(contains(json.what(), "JSON nested deeper")) << json.what();
}

TEST(HostileMeshes, FaceIndicesOutOfRangeAreRefused) {
  const ImportError e = expectImportError(
      [&] { loadMeshFromMemory("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1000000\n", "bad.obj"); });
  EXPECT_EQ(e.file(), "bad.obj");
}

TEST(HostileMeshes, AMeshFromMemoryReadsNoOtherFile) {
  // The material library names a real file: a mesh stored in a project must not read it, and
  // the geometry still loads.
  TempDir dir;
  const auto mtl = dir.write("m.mtl", "newmtl red\nKd 1 0 0\n");
  const auto mesh = loadMeshFromMemory(
      "mtllib " + mtl.string() + "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n", "t.obj");
  EXPECT_EQ(mesh->triangles.size(), 1u);
}

}  // namespace
}  // namespace afford
