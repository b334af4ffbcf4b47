#include "hostile_inputs.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <stdexcept>

namespace afford::test {
namespace fs = std::filesystem;

ScratchDir::ScratchDir(const std::string& name) {
  std::string templ = (fs::temp_directory_path() / ("afford_hostile_" + name + "_XXXXXX")).string();
  if (!::mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed for " + templ);
  path_ = templ;
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

fs::path ScratchDir::write(const std::string& name, const std::string& bytes) const {
  const fs::path p = path_ / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

namespace {

// prefix + the decimal n (a function: GCC 12 warns falsely on "literal" + std::to_string).
std::string indexed(const char* prefix, std::size_t n) {
  std::string s(prefix);
  s += std::to_string(n);
  return s;
}

// Replaces every "@KEY@" of `text`.
std::string fill(std::string text, const std::map<std::string, std::string>& values) {
  for (const auto& [key, value] : values) {
    const std::string marker = "@" + key + "@";
    for (std::size_t at = text.find(marker); at != std::string::npos;
         at = text.find(marker, at + value.size()))
      text.replace(at, marker.size(), value);
  }
  return text;
}

// A valid two-link arm; each @...@ is a place where a case puts a hostile value.
constexpr const char* kArm = R"(<?xml version="1.0"?>
<robot name="@ROBOT@">
  <link name="@BASE@">
    <inertial><mass value="@MASS@"/><inertia ixx="@IXX@" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><origin xyz="@GXYZ@" rpy="@GRPY@"/><geometry>@SHAPE@</geometry></collision>
  </link>
  <link name="tip"/>
  <joint name="@JOINT@" type="revolute">
    <parent link="@PARENT@"/>
    <child link="tip"/>
    <origin xyz="@JXYZ@" rpy="0 0 0"/>
    <axis xyz="@AXIS@"/>
    <limit lower="@LOWER@" upper="@UPPER@" effort="@EFFORT@" velocity="@VELOCITY@"/>
    <dynamics damping="@DAMPING@"/>
  </joint>
</robot>
)";

const std::map<std::string, std::string> kArmDefaults = {{"ROBOT", "arm"},
                                                         {"BASE", "base"},
                                                         {"MASS", "1"},
                                                         {"IXX", "1"},
                                                         {"GXYZ", "0 0 0"},
                                                         {"GRPY", "0 0 0"},
                                                         {"SHAPE", "<box size=\"0.1 0.1 0.1\"/>"},
                                                         {"JOINT", "j1"},
                                                         {"PARENT", "base"},
                                                         {"JXYZ", "0 0 0.1"},
                                                         {"AXIS", "0 0 1"},
                                                         {"LOWER", "-1"},
                                                         {"UPPER", "1"},
                                                         {"EFFORT", "1"},
                                                         {"VELOCITY", "1"},
                                                         {"DAMPING", "0"}};

std::string arm(std::map<std::string, std::string> changes) {
  for (const auto& [k, v] : kArmDefaults) changes.emplace(k, v);
  return fill(kArm, changes);
}

HostileCase inspect(const std::string& label, const fs::path& file,
                    std::vector<std::string> more = {}) {
  HostileCase c;
  c.label = label;
  c.args = {"inspect", file.string()};
  c.args.insert(c.args.end(), more.begin(), more.end());
  c.culprit = file.filename().string();
  return c;
}

std::string links(std::size_t n, const std::string& prefix = "l") {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += "<link name=\"" + prefix + std::to_string(i) + "\"/>\n";
  return s;
}

std::string joint(const std::string& name, const std::string& parent, const std::string& child,
                  const std::string& extra = "") {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>" +
         extra + "</joint>\n";
}

// A chain of n revolute joints l0 -> l1 -> ... -> ln where joint k mimics mimicOf(k) (or none
// when it returns an empty name).
template <class MimicOf>
std::string mimicChain(std::size_t n, MimicOf mimicOf) {
  std::string s = "<robot name=\"m\">\n" + links(n + 1);
  for (std::size_t k = 0; k < n; ++k) {
    const std::string target = mimicOf(k);
    s += joint(indexed("j", k), indexed("l", k), indexed("l", k + 1),
               target.empty() ? "" : "<mimic joint=\"" + target + "\"/>");
  }
  return s + "</robot>\n";
}

}  // namespace

std::vector<HostileCase> urdfStructureCases(const ScratchDir& dir) {
  std::vector<HostileCase> cases;
  auto add = [&](const std::string& label, const std::string& name, const std::string& text) {
    cases.push_back(inspect(label, dir.write(name, text)));
  };
  // Mimics: a joint mimicking itself at every position of a chain, cycles of every length,
  // and mimic chains (a mimic of a mimic) that end in a cycle.
  for (std::size_t n : {1u, 2u, 5u, 50u})
    for (std::size_t self : {std::size_t{0}, n - 1})
      add(indexed("joint ", self) + indexed(" of ", n) + " mimics itself",
          indexed("self_mimic_", n) + indexed("_", self) + ".urdf",
          mimicChain(n,
                     [&](std::size_t k) { return k == self ? indexed("j", k) : std::string(); }));
  for (std::size_t length : {2u, 3u, 7u, 100u, 1000u})
    add(indexed("a cycle of ", length) + " mimics", indexed("mimic_cycle_", length) + ".urdf",
        mimicChain(length, [&](std::size_t k) { return indexed("j", (k + 1) % length); }));
  for (std::size_t length : {3u, 20u})
    add(indexed("a mimic chain ending in a cycle of 2 (", length) + " joints)",
        indexed("mimic_tail_cycle_", length) + ".urdf", mimicChain(length, [&](std::size_t k) {
          return k + 1 < length ? indexed("j", k + 1) : indexed("j", length - 2);
        }));
  add("a mimic of a mimic", "mimic_of_mimic.urdf",
      mimicChain(3, [](std::size_t k) { return k == 0 ? std::string() : indexed("j", k - 1); }));
  add("a mimic of an unknown joint", "mimic_unknown.urdf",
      mimicChain(2, [](std::size_t k) { return k == 1 ? std::string("nowhere") : std::string(); }));

  // Sizes: many links (a chain and a flat star), beyond AFFORD_MAX_LINKS.
  for (std::size_t n : {20001u, 200000u}) {
    std::string chain = "<robot name=\"c\">\n" + links(n + 1);
    for (std::size_t k = 0; k < n; ++k)
      chain += indexed("<joint name=\"j", k) + "\" type=\"fixed\"><parent link=\"l" +
               std::to_string(k) + indexed("\"/><child link=\"l", k + 1) + "\"/></joint>\n";
    add(indexed("a chain of ", n) + " links", indexed("chain_", n) + ".urdf", chain + "</robot>\n");
  }
  add("300,000 unconnected links", "many_links.urdf",
      "<robot name=\"s\">\n" + links(300000) + "</robot>\n");
  {
    // A chain within the default limit, refused by a lowered one: the variable works.
    std::string chain = "<robot name=\"c\">\n" + links(51);
    for (std::size_t k = 0; k < 50; ++k)
      chain += joint(indexed("j", k), indexed("l", k), indexed("l", k + 1));
    HostileCase c = inspect("a chain of 50 links with AFFORD_MAX_LINKS=10",
                            dir.write("chain_limited.urdf", chain + "</robot>\n"));
    c.env["AFFORD_MAX_LINKS"] = "10";
    cases.push_back(c);
  }

  // XML nesting beyond tinyxml2's depth limit, inside <robot> and inside a link.
  for (std::size_t depth : {101u, 1000u, 100000u}) {
    std::string open, close;
    for (std::size_t k = 0; k < depth; ++k) open += "<a>", close += "</a>";
    add(indexed("XML nested ", depth) + " deep", indexed("deep_", depth) + ".urdf",
        "<robot name=\"d\"><link name=\"l\">" + open + close + "</link></robot>\n");
  }
  // Tree structure: cycles, two parents, unknown links, no root.
  add("a cycle of joints", "joint_cycle.urdf",
      "<robot name=\"c\">" + links(3) + joint("a", "l0", "l1") + joint("b", "l1", "l2") +
          joint("c", "l2", "l0") + "</robot>");
  add("a link with two parents", "two_parents.urdf",
      "<robot name=\"c\">" + links(3) + joint("a", "l0", "l2") + joint("b", "l1", "l2") +
          "</robot>");
  add("a joint naming an unknown link", "unknown_link.urdf",
      "<robot name=\"c\">" + links(1) + joint("a", "l0", "ghost") + "</robot>");
  add("two roots", "two_roots.urdf", "<robot name=\"c\">" + links(2) + "</robot>");
  add("a duplicate link", "duplicate_link.urdf",
      "<robot name=\"c\"><link name=\"x\"/><link name=\"x\"/></robot>");
  add("not XML", "not_xml.urdf", "this is not < xml");
  add("an empty file", "empty.urdf", "");
  add("an SDF file", "model.urdf", "<sdf version=\"1.6\"><model name=\"m\"/></sdf>");
  return cases;
}

namespace {
// The arm with `changes` for each case, written as PREFIX_N.urdf.
struct ArmCases {
  const ScratchDir& dir;
  const char* prefix;
  std::vector<HostileCase> cases;
  void add(const std::string& label, const std::map<std::string, std::string>& changes) {
    cases.push_back(
        inspect(label, dir.write(indexed(prefix, cases.size()) + ".urdf", arm(changes))));
  }
};
}  // namespace

std::vector<HostileCase> urdfNumberCases(const ScratchDir& dir) {
  ArmCases arms{dir, "number_", {}};
  const auto add = [&](const std::string& label, const std::map<std::string, std::string>& c) {
    arms.add(label, c);
  };
  const std::vector<std::string> nonFinite = {"nan",    "NaN",      "inf", "-inf", "1e309",
                                              "-1e999", "0x1p2000", "abc", "1..2", ""};
  for (const std::string& v : nonFinite) {
    add("mass '" + v + "'", {{"MASS", v}});
    add("inertia '" + v + "'", {{"IXX", v}});
    add("damping '" + v + "'", {{"DAMPING", v}});
    add("joint origin '" + v + "'", {{"JXYZ", "0 " + v + " 0"}});
    add("geometry rpy '" + v + "'", {{"GRPY", v + " 0 0"}});
    add("axis '" + v + "'", {{"AXIS", "0 0 " + v}});
    add("lower limit '" + v + "'", {{"LOWER", v}});
  }
  return arms.cases;
}

std::vector<HostileCase> urdfRangeCases(const ScratchDir& dir) {
  ArmCases arms{dir, "range_", {}};
  const auto add = [&](const std::string& label, const std::map<std::string, std::string>& c) {
    arms.add(label, c);
  };
  // Sizes that are zero, negative, tiny, huge or not finite.
  for (const std::string v : {"0", "-0.1", "-1e300", "1e300", "1e-400", "nan", "inf"}) {
    add("box size '" + v + "'", {{"SHAPE", "<box size=\"0.1 " + std::string(v) + " 0.1\"/>"}});
    add("sphere radius '" + v + "'", {{"SHAPE", "<sphere radius=\"" + std::string(v) + "\"/>"}});
    add("cylinder radius '" + v + "'",
        {{"SHAPE", "<cylinder radius=\"" + std::string(v) + "\" length=\"0.1\"/>"}});
    add("cylinder length '" + v + "'",
        {{"SHAPE", "<cylinder radius=\"0.1\" length=\"" + std::string(v) + "\"/>"}});
    add("mesh scale '" + v + "'",
        {{"SHAPE", "<mesh filename=\"m.stl\" scale=\"1 " + std::string(v) + " 1\"/>"}});
  }
  for (const std::string v : {"1e300", "-1e200", "1e7"})
    add("an origin at " + v + " m", {{"GXYZ", v + " 0 0"}});
  // Limits: negative, vanishing or reversed.
  for (const std::string v : {"-1", "1e-300", "1e-9", "-0.0001", "nan"})
    add("velocity limit '" + v + "'", {{"VELOCITY", v}});
  for (const std::string v : {"-1", "-1e300", "nan"})
    add("effort limit '" + v + "'", {{"EFFORT", v}});
  add("lower limit above upper", {{"LOWER", "2"}, {"UPPER", "1"}});
  add("lower limit far above upper", {{"LOWER", "1e300"}, {"UPPER", "-1e300"}});
  add("a zero axis", {{"AXIS", "0 0 0"}});
  add("an axis of two numbers", {{"AXIS", "0 1"}});
  add("an unknown geometry", {{"SHAPE", "<capsule radius=\"1\" length=\"1\"/>"}});
  add("an empty geometry", {{"SHAPE", ""}});
  return arms.cases;
}

std::vector<HostileCase> nameCases(const ScratchDir& dir) {
  // Bytes that are not UTF-8, or are control characters; names end up in JSON output.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"a lone continuation byte", "a\x80z"},
      {"a lone 0xff", "a\xffz"},
      {"Latin-1 'e acute'", "caf\xe9"},
      {"an overlong slash", "a\xc0\xafz"},
      {"an overlong NUL", "a\xc0\x80z"},
      {"a UTF-16 surrogate", "a\xed\xa0\x80z"},
      {"a code point above U+10FFFF", "a\xf4\x90\x80\x80z"},
      {"a truncated sequence", "a\xe2\x82"},
      {"0xf5", "a\xf5\x80\x80\x80z"},
      {"a control character", "a\x01z"},
      {"an escape sequence", "a\x1b[31mz"},
      {"DEL", "a\x7fz"}};
  std::vector<HostileCase> cases;
  int n = 0;
  for (const auto& [what, name] : bad) {
    for (const char* slot : {"ROBOT", "BASE", "JOINT"}) {
      std::map<std::string, std::string> changes{{slot, name}};
      if (std::string(slot) == "BASE") changes["PARENT"] = name;
      cases.push_back(inspect(std::string(slot) + " name with " + what,
                              dir.write(indexed("name_", n++) + ".urdf", arm(changes))));
    }
    cases.push_back(inspect("a parent link reference with " + what,
                            dir.write(indexed("name_", n++) + ".urdf", arm({{"PARENT", name}}))));
  }
  return cases;
}

std::vector<HostileCase> fileKindCases(const ScratchDir& dir) {
  std::vector<HostileCase> cases;
  const fs::path fifo = dir.path() / "model.urdf";
  if (::mkfifo(fifo.c_str(), 0600) != 0) throw std::runtime_error("mkfifo failed");
  const fs::path meshFifo = dir.path() / "fifo_mesh.stl";
  if (::mkfifo(meshFifo.c_str(), 0600) != 0) throw std::runtime_error("mkfifo failed");
  const fs::path srdfFifo = dir.path() / "fifo.srdf";
  if (::mkfifo(srdfFifo.c_str(), 0600) != 0) throw std::runtime_error("mkfifo failed");
  fs::create_directories(dir.path() / "folder.urdf");
  fs::create_directories(dir.path() / "folder_mesh.stl");
  const fs::path ok = dir.write("ok.urdf", arm({}));

  cases.push_back(inspect("a FIFO as the URDF", fifo));
  cases.push_back(inspect("a folder as the URDF", dir.path() / "folder.urdf"));
  for (const char* device : {"/dev/zero", "/dev/urandom", "/dev/null", "/dev/stdin"}) {
    HostileCase c = inspect(std::string(device) + " as the URDF", device);
    c.culprit = device;
    cases.push_back(c);
  }
  cases.push_back(inspect("a missing URDF", dir.path() / "missing.urdf"));
  {
    HostileCase c = inspect("a FIFO as the SRDF", ok, {"--srdf", srdfFifo.string()});
    c.culprit = srdfFifo.filename().string();
    cases.push_back(c);
    HostileCase z = inspect("/dev/zero as the SRDF", ok, {"--srdf", "/dev/zero"});
    z.culprit = "/dev/zero";
    cases.push_back(z);
  }
  // Collision meshes that are not regular files.
  for (const std::string& mesh :
       {meshFifo.filename().string(), std::string("folder_mesh.stl"), std::string("/dev/zero"),
        std::string("/dev/urandom"), std::string("file:///dev/zero")}) {
    const fs::path urdf = dir.write(indexed("mesh_kind_", cases.size()) + ".urdf",
                                    arm({{"SHAPE", "<mesh filename=\"" + mesh + "\"/>"}}));
    HostileCase c = inspect("collision mesh '" + mesh + "'", urdf);
    cases.push_back(c);
  }
  // Above the size cap (lowered for the test so that the file stays small).
  {
    const fs::path big = dir.write("big.urdf", arm({}) + std::string(5000, ' '));
    HostileCase c = inspect("a URDF above AFFORD_MAX_FILE_BYTES", big);
    c.env["AFFORD_MAX_FILE_BYTES"] = "4096";
    cases.push_back(c);
  }
  // package:// paths that leave their package.
  fs::create_directories(dir.path() / "pkgs" / "pkg" / "meshes");
  for (const std::string& uri :
       {std::string("package://pkg/../../../../../../etc/passwd"),
        std::string("package://pkg/meshes/../../../escape.stl"),
        std::string("package://../pkg/x.stl"), std::string("package://./pkg/x.stl"),
        std::string("package://pkg/../pkg/../../ok.urdf")}) {
    const fs::path urdf = dir.write(indexed("package_", cases.size()) + ".urdf",
                                    arm({{"SHAPE", "<mesh filename=\"" + uri + "\"/>"}}));
    cases.push_back(
        inspect("mesh '" + uri + "'", urdf, {"--package-path", (dir.path() / "pkgs").string()}));
  }
  return cases;
}

namespace {

std::string meshUrdf(const std::string& file) {
  return arm({{"SHAPE", "<mesh filename=\"" + file + "\"/>"}});
}

std::string binaryStlHeader(std::uint32_t count) {
  std::string s(80, 'x');
  s.append(reinterpret_cast<const char*>(&count), 4);
  return s;
}

}  // namespace

std::vector<HostileCase> meshCases(const ScratchDir& dir) {
  std::vector<HostileCase> cases;
  int n = 0;
  auto add = [&](const std::string& label, const std::string& extension, const std::string& bytes) {
    const std::string mesh = indexed("mesh_", n++) + "." + extension;
    dir.write(mesh, bytes);
    cases.push_back(inspect(label, dir.write(mesh + ".urdf", meshUrdf(mesh))));
  };
  // PLY headers claiming more than the file holds (or than any limit), ASCII and binary.
  for (const std::string& count :
       {std::string("100000000"), std::string("4294967296"), std::string("18446744073709551615"),
        std::string("99999999999999999999999"), std::string("-1"), std::string("12abc")})
    for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"})
      add(std::string("a ") + format + " PLY claiming " + count + " vertices", "ply",
          "ply\nformat " + std::string(format) + " 1.0\nelement vertex " + count +
              "\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
              "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  add("a PLY claiming 10^8 faces", "ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float "
      "y\nproperty float z\nelement face 100000000\nproperty list uchar int vertex_indices\n"
      "end_header\n" +
          std::string(36, '\0'));
  add("a PLY without end_header", "ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  // Binary STL counts beyond the file.
  for (std::uint32_t count : {1000u, 100000000u, 0xffffffffu})
    add(indexed("a binary STL claiming ", count) + " triangles", "stl",
        binaryStlHeader(count) + std::string(50, '\0'));
  // COLLADA node trees nested deep (assimp walks and frees them recursively).
  for (std::size_t depth : {600u, 20000u, 200000u}) {
    std::string nodes;
    for (std::size_t k = 0; k < depth; ++k) nodes += indexed("<node id=\"n", k) + "\">";
    for (std::size_t k = 0; k < depth; ++k) nodes += "</node>";
    add(indexed("COLLADA with ", depth) + " nested nodes", "dae",
        "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" "
        "version=\"1.4.1\"><library_visual_scenes><visual_scene id=\"s\">" +
            nodes +
            "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#s\"/>"
            "</scene></COLLADA>\n");
  }
  // The same nesting behind a misleading extension, and in glTF's JSON.
  {
    std::string nodes;
    for (int k = 0; k < 20000; ++k) nodes += "<node>";
    add("COLLADA nesting in a file named .stl", "stl", "<?xml version=\"1.0\"?><COLLADA>" + nodes);
    add("glTF with JSON nested 100,000 deep", "gltf",
        "{\"asset\":{\"version\":\"2.0\"},\"extras\":" + std::string(100000, '[') +
            std::string(100000, ']') + "}");
  }
  // OBJ faces naming vertices that do not exist.
  add("an OBJ face naming vertex 1000000", "obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 1000000\n");
  add("an OBJ face naming vertex -5", "obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -5\n");
  add("an OBJ with only points", "obj", "v 0 0 0\nv 1 0 0\np 1\n");
  add("an OBJ naming a FIFO as its material library", "obj",
      "mtllib /dev/zero\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 1000\n");
  add("an empty mesh", "stl", "");
  // OFF files whose counts, lines, face sizes or indices are not what their header says.
  const std::string offBody = "0 0 0\n1 0 0\n0 1 0\n";
  for (const auto& [label, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"an OFF claiming 10^8 vertices", "OFF\n100000000 1 0\n" + offBody + "3 0 1 2\n"},
           {"an OFF claiming 4294967296 faces", "OFF\n3 4294967296 0\n" + offBody + "3 0 1 2\n"},
           {"an OFF with a face of no index", "OFF\n3 2 0\n" + offBody + "3 0 1 2\n0\n"},
           {"an OFF with a face of 10 indices",
            "OFF\n3 1 0\n" + offBody + "10 0 1 2 0 1 2 0 1 2 0\n"},
           {"an OFF face naming vertex 3 of 3", "OFF\n3 1 0\n" + offBody + "3 0 1 3\n"},
           {"an OFF face naming vertex -1", "OFF\n3 1 0\n" + offBody + "3 0 1 -1\n"},
           {"an OFF missing its face lines", "OFF\n3 5 0\n" + offBody + "3 0 1 2\n"},
           {"an OFF vertex with two numbers", "OFF\n3 1 0\n0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
           {"an OFF comment inside the body", "OFF\n3 1 0\n" + offBody + "# faces\n3 0 1 2\n"},
           {"an OFF with a NUL byte",
            "OFF\n3 1 0\n0 0 0\n1 0" + std::string(1, '\0') + "0\n0 1 0\n3 0 1 2\n"},
           {"an OFF line of 5000 bytes",
            "OFF\n3 1 0\n0 0 0" + std::string(5000, ' ') + "\n1 0 0\n0 1 0\n3 0 1 2\n"},
           {"an OFF header word that is not OFF", "COFFEE\n3 1 0\n" + offBody + "3 0 1 2\n"},
           {"an OFF dimension of 4", "nOFF\n4\n3 1 0\n" + offBody + "3 0 1 2\n"}})
    add(label, "off", bytes);
  // Seeded random bytes, and random mutations of a valid ASCII STL, under each extension.
  std::mt19937 rng(17);
  const std::string stl =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid t\n";
  for (const char* extension : {"stl", "dae", "obj", "ply", "gltf", "glb", "off", "3ds"})
    for (int k = 0; k < 4; ++k) {
      std::string bytes(64 + rng() % 512, '\0');
      for (char& c : bytes) c = static_cast<char>(rng());
      if (k == 0) bytes = "ply\n" + bytes;
      if (k == 1) bytes = "<?xml version=\"1.0\"?><COLLADA>" + bytes;
      add(std::string("random bytes (") + std::to_string(k) + ") as ." + extension, extension,
          bytes);
    }
  return cases;
}

namespace {

std::string contactSrdf(const std::string& points, const std::string& shape) {
  return "<robot name=\"arm\"><contact name=\"c\"><link name=\"base\"/><point>" + points +
         "</point><shape>" + shape + "</shape></contact></robot>\n";
}

std::string handleSrdf(const std::string& position) {
  return "<robot name=\"arm\"><handle name=\"h\" clearance=\"0.01\">" + position +
         "<link name=\"base\"/></handle></robot>\n";
}

}  // namespace

std::vector<HostileCase> srdfCases(const ScratchDir& dir) {
  std::vector<HostileCase> cases;
  const fs::path urdf = dir.write("arm.urdf", arm({}));
  int n = 0;
  auto add = [&](const std::string& label, const std::string& srdf) {
    const fs::path file = dir.write(indexed("s_", n++) + ".srdf", srdf);
    HostileCase c = inspect(label, urdf, {"--srdf", file.string()});
    c.culprit = file.filename().string();
    cases.push_back(c);
  };
  const std::string square = "0 0 0  1 0 0  1 1 0  0 1 0";
  // Polygon sizes whose index sums overflow, or that are not counts at all.
  for (const std::string& size :
       {std::string("18446744073709551615"), std::string("18446744073709551614"),
        std::string("9223372036854775808"), std::string("4294967299"), std::string("1e300"),
        std::string("1e19"), std::string("-3"), std::string("2.5"), std::string("2"),
        std::string("nan"), std::string("5")})
    add("a polygon of size " + size, contactSrdf(square, size + " 0 1 2 3"));
  for (const std::string& index :
       {std::string("4"), std::string("-1"), std::string("2147483648"), std::string("4294967296"),
        std::string("1e300"), std::string("0.5")})
    add("a point index " + index, contactSrdf(square, "4 0 1 2 " + index));
  add("an empty shape", contactSrdf(square, ""));
  add("points not in triples", contactSrdf("0 0 0 1 0", "3 0 1 2"));
  // Quaternions far from unit norm, and non-finite positions.
  for (const std::string& q : {std::string("1e308 0 0 0"), std::string("0 0 0 0"),
                               std::string("2 0 0 0"), std::string("1e-300 0 0 0"),
                               std::string("1e308 1e308 1e308 1e308"), std::string("inf 0 0 0")}) {
    add("position quaternion (text) " + q, handleSrdf("<position>0 0 0 " + q + "</position>"));
    add("position wxyz " + q, handleSrdf("<position xyz=\"0 0 0\" wxyz=\"" + q + "\"/>"));
  }
  add("position xyz 1e999", handleSrdf("<position xyz=\"1e999 0 0\" rpy=\"0 0 0\"/>"));
  // Names.
  add("a handle name that is not UTF-8",
      "<robot name=\"arm\"><handle name=\"h\xff\" clearance=\"0.01\"><position xyz=\"0 0 0\" "
      "rpy=\"0 0 0\"/><link name=\"base\"/></handle></robot>");
  add("a disable_collisions link that is not UTF-8",
      "<robot name=\"arm\"><disable_collisions link1=\"base\" link2=\"t\xc0\xafp\"/></robot>");
  add("an unknown link",
      "<robot name=\"arm\"><disable_collisions link1=\"base\" link2=\"ghost\"/></robot>");
  {
    std::string many = "<robot name=\"arm\">";
    for (int k = 0; k < 200; ++k) many += "<disable_collisions link1=\"base\" link2=\"tip\"/>";
    add("200 SRDF elements with AFFORD_MAX_SRDF_ELEMENTS=100", many + "</robot>");
    cases.back().env["AFFORD_MAX_SRDF_ELEMENTS"] = "100";
  }
  std::string deep = "<robot name=\"arm\">";
  for (int k = 0; k < 50000; ++k) deep += "<group name=\"g\">";
  add("an SRDF nested 50,000 deep", deep);
  return cases;
}

namespace {

// A scene of the valid arm with `rule` as the graph rule (YAML) and `extra` lines.
std::string scene(const std::string& rules, const std::string& robotName = "arm",
                  const std::string& urdf = "arm.urdf", const std::string& pose = "") {
  return "robots:\n  - name: " + robotName + "\n    urdf: " + urdf + "\n" + pose +
         (rules.empty() ? "" : "rules:\n" + rules);
}

std::string rule(const std::string& grippers) {
  // Single quotes in YAML: a quote is doubled.
  std::string q;
  for (char c : grippers) q += c == '\'' ? std::string("''") : std::string(1, c);
  return "  - {grippers: '" + q + "', handles: '.*', allow: false}\n";
}

}  // namespace

std::vector<HostileCase> sceneCases(const ScratchDir& dir) {
  std::vector<HostileCase> cases;
  dir.write("arm.urdf", arm({}));
  int n = 0;
  auto add = [&](const std::string& label, const std::string& yaml, bool mustRefuse = true) {
    const fs::path file = dir.write(indexed("scene_", n++) + ".yaml", yaml);
    HostileCase c;
    c.label = label;
    c.args = {"import", file.string(), "-o",
              (dir.path() / (file.stem().string() + ".afford")).string(), "--force"};
    c.culprit = file.filename().string();
    c.mustRefuse = mustRefuse;
    cases.push_back(c);
  };
  // Rule patterns nested deep, too long, or not RE2 syntax.
  for (std::size_t depth : {65u, 1000u, 100000u})
    add(indexed("a rule pattern nested ", depth) + " deep",
        scene(rule(std::string(depth, '(') + "a" + std::string(depth, ')'))));
  add("a rule pattern of 100,000 characters", scene(rule(std::string(100000, 'a'))));
  for (const std::string& bad :
       {std::string("arm/("), std::string("(a)\\1"), std::string("(?=a)a"), std::string("(?<=a)b"),
        std::string("a{2000}"), std::string("[z-a]"), std::string("*a"), std::string("a\\")})
    add("the rule pattern '" + bad + "'", scene(rule(bad)));
  // Patterns that backtrack catastrophically in a backtracking engine: valid, so the import
  // may succeed, but it must end quickly.
  for (const std::string& slow : {std::string("(a+)+b"), std::string("(a|aa)+$"),
                                  std::string("(.*a){25}"), std::string("((a*)*)*b")})
    add("the backtracking pattern '" + slow + "'", scene(rule(slow)), false);
  // YAML nesting, names, quaternions.
  add("YAML nested 100,000 deep", "robots: " + std::string(100000, '[') + std::string(100000, ']'));
  add("YAML block nesting 100,000 deep", [] {
    std::string s = "robots:\n";
    for (int k = 0; k < 100000; ++k) s += "- ";
    return s + "x\n";
  }());
  add("a part name that is not UTF-8", scene("", "arm\xff"));
  add("a part name with a control character", scene("", "arm\x07"));
  for (const std::string& q : {std::string("[1e308, 0, 0, 0]"), std::string("[0, 0, 0, 0]"),
                               std::string("[0, 0, 0, 2]"), std::string("[1e-200, 0, 0, 0]"),
                               std::string("[.nan, 0, 0, 1]"), std::string("[.inf, 0, 0, 1]")})
    add("pose quaternion " + q,
        scene("", "arm", "arm.urdf", "    pose: {quaternion: " + q + "}\n"));
  add("a pose at 1e999", scene("", "arm", "arm.urdf", "    pose: {xyz: [1e999, 0, 0]}\n"));
  // Files the scene names that are not regular files.
  const fs::path fifo = dir.path() / "scene_fifo.urdf";
  if (::mkfifo(fifo.c_str(), 0600) != 0) throw std::runtime_error("mkfifo failed");
  add("a FIFO as a part's URDF", scene("", "arm", fifo.filename().string()));
  add("/dev/zero as a part's URDF", scene("", "arm", "/dev/zero"));
  add("a folder as a part's URDF", scene("", "arm", "."));
  const fs::path sceneFifo = dir.path() / "fifo.yaml";
  if (::mkfifo(sceneFifo.c_str(), 0600) != 0) throw std::runtime_error("mkfifo failed");
  for (const fs::path& s : {sceneFifo, fs::path("/dev/zero")}) {
    HostileCase c;
    c.label = "the scene file " + s.string();
    c.args = {"import", s.string(), "-o", (dir.path() / "x.afford").string(), "--force"};
    c.culprit = s.is_absolute() && s.parent_path() == "/dev" ? s.string() : s.filename().string();
    cases.push_back(c);
  }
  return cases;
}

std::vector<HostileCase> regressionCases(const fs::path& folder, const ScratchDir& dir) {
  std::vector<HostileCase> cases;
  if (!fs::is_directory(folder)) return cases;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.is_regular_file() && e.path().extension() != ".md") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  // The robot that regression SRDF and scene inputs refer to.
  const fs::path robot = dir.write("regression_arm.urdf", arm({}));
  for (const fs::path& f : files) {
    // Copied, so that relative references stay inside the scratch folder.
    const fs::path copy = dir.path() / f.filename();
    fs::copy_file(f, copy, fs::copy_options::overwrite_existing);
    const std::string ext = f.extension().string();
    HostileCase c;
    c.label = "regression input " + f.filename().string();
    c.culprit = f.filename().string();
    if (ext == ".yaml") {
      c.args = {"import", copy.string(), "-o", (dir.path() / "r.afford").string(), "--force"};
    } else if (ext == ".srdf") {
      c.args = {"inspect", robot.string(), "--srdf", copy.string()};
    } else if (ext == ".urdf") {
      c.args = {"inspect", copy.string()};
    } else {
      // A mesh: inspected as the collision mesh of the arm.
      const fs::path urdf =
          dir.write(f.filename().string() + ".urdf", meshUrdf(f.filename().string()));
      c.args = {"inspect", urdf.string()};
    }
    cases.push_back(c);
  }
  return cases;
}

}  // namespace afford::test
