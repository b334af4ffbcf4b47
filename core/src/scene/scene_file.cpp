#include "afford/scene/scene_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "afford/constraints/balance.hpp"
#include "afford/graph/rule_pattern.hpp"
#include "afford/graph/state_rules.hpp"
#include "afford/io/input_limits.hpp"
#include "afford/io/package_resolver.hpp"
#include "afford/io/srdf.hpp"
#include "afford/io/urdf.hpp"
#include "afford/io/value_check.hpp"
#include "afford/io/yaml_reader.hpp"
#include "afford/model/finger_joints.hpp"
#include "scene_checks.hpp"
#include "scene_collision.hpp"
#include "scene_limits.hpp"

namespace afford {
namespace fs = std::filesystem;
using YAML::Node;

namespace {

using detail::NamedEntry;
using detail::ValueEntry;

class SceneReader : YamlReader {
 public:
  SceneReader(std::string file, fs::path baseDirectory, const SceneOptions& options)
      : YamlReader(std::move(file)), base_(std::move(baseDirectory)), options_(options) {}

  SceneFile run(const Node& root) {
    if (!root.IsMap())
      fail(root, "",
           "the scene file holds " + describeYaml(root) + ", expected a map with the keys " +
               joined(kTopKeys));
    checkKeys(root, "", kTopKeys);
    SceneFile scene;
    scene.cell.name = fs::path(file()).stem().string();
    if (const Node n = root["name"]) scene.cell.name = text(n, "name");
    if (const Node n = root["summary"]) scene.cell.summary = text(n, "summary");
    readPackagePaths(root["package_paths"], scene);
    resolver_ = PackageResolver(scene.packageRoots, options_.useRosPackagePath);
    importOptions_.packageRoots = scene.packageRoots;
    importOptions_.useRosPackagePath = options_.useRosPackagePath;
    importOptions_.loadVisualMeshes = false;  // only links and collision meshes are checked here
    importOptions_.meshCache = &meshCache_;

    // Sections are read in file order, so parts (and the model's configuration layout) follow
    // the file: robots first when the file lists them first.
    const std::map<std::string, PartKind> sections = {{"robots", PartKind::Robot},
                                                      {"objects", PartKind::Object},
                                                      {"environment", PartKind::Environment}};
    for (const auto& item : root) {
      const std::string key = item.first.Scalar();
      const auto section = sections.find(key);
      if (section == sections.end()) continue;
      const Node list = item.second;
      if (!list.IsSequence())
        fail(list, key, "expected a list of parts ('- name: ...'), got " + describeYaml(list));
      for (std::size_t i = 0; i < list.size(); ++i)
        scene.cell.parts.push_back(readPart(list[i], key + ("[" + std::to_string(i) + "]"),
                                            section->second, scene.warnings));
    }
    if (scene.cell.parts.empty())
      fail(root, "", "the scene has no part; add models under robots, objects or environment");

    std::vector<ValueEntry> initial, goal;
    if (const Node n = root["initial"]) initial = readValues(n, "initial", scene.cell);
    if (const Node n = root["goal"]) goal = readValues(n, "goal", scene.cell);
    if (const Node n = root["rules"]) scene.cell.graphRules = readRules(n);
    std::vector<ValueEntry> goalConfiguration;
    std::vector<NamedEntry> grasps, locks;
    TaskModel& task = scene.cell.task;
    if (const Node n = root["initial_grasps"])
      task.initialGrasps = readGrasps(n, "initial_grasps", grasps);
    if (const Node n = root["goal_grasps"]) task.goalGrasps = readGrasps(n, "goal_grasps", grasps);
    if (const Node n = root["goal_configuration"])
      goalConfiguration = readValues(n, "goal_configuration", scene.cell);
    if (const Node n = root["locked_joints"]) task.lockedJoints = readLocks(n, locks);
    if (const Node n = root["projection"]) readProjection(n, task);
    if (const Node n = root["state_rules"]) task.stateRules = readStateRules(n);
    std::vector<SourceLocation> balanceAt;
    if (const Node n = root["balance"]) task.balance = readBalance(n, balanceAt);
    detail::CollisionPlaces collisionAt;
    const YamlReader& reader = *this;
    if (const Node n = root["margins"]) detail::readMargins(reader, n, task, collisionAt);
    if (const Node n = root["disabled_collisions"])
      detail::readDisabledPairs(reader, n, task, collisionAt);
    if (const Node n = root["preplacement"])
      detail::readPreplacementDistances(reader, n, task, collisionAt);
    if (const Node n = root["planner"]) scene.settings = readPlanner(n);
    std::vector<detail::JointLimitEntry> limitsAt;
    if (const Node n = root["joint_limits"])
      detail::readJointLimits(n, file(), scene.cell, partBounds_, limitsAt);
    if (const Node n = root["speed_scaling"]) detail::readSpeedScaling(n, file(), task);
    for (const auto& [root, where] : unboundedRoots_) {
      // A named copy: clang 14 does not let a lambda capture a structured binding.
      const std::string& prefix = root;
      const CellPart& part = *std::find_if(scene.cell.parts.begin(), scene.cell.parts.end(),
                                           [&](const CellPart& c) { return c.prefix == prefix; });
      if (!part.rootLower.allFinite() || !part.rootUpper.allFinite())
        scene.warnings.push_back(ImportError::format(
            where, "the " + std::string(toString(part.rootJoint)) +
                       " root has no bounds, so its poses cannot be sampled; add bounds "
                       "{lower: [x, y, z], upper: [x, y, z]}"));
    }

    // Embedded first, so that the check below builds the cell from the embedded bytes as a
    // project will: a mesh missing from them fails here, not later.
    if (options_.embedMeshes)
      for (CellPart& part : scene.cell.parts)
        embedMeshes(part.source, importOptions_, &scene.warnings);
    detail::checkSceneAgainstModel(scene, file(), importOptions_, initial, goal, goalConfiguration,
                                   grasps, locks, balanceAt, limitsAt, collisionAt);
    for (const ValueEntry& e : initial) scene.cell.initialJointValues[e.joint] = e.values;
    for (const ValueEntry& e : goal) scene.cell.goalJointValues[e.joint] = e.values;
    for (const ValueEntry& e : goalConfiguration) task.goalConfiguration[e.joint] = e.values;
    return scene;
  }

 private:
  inline static const std::vector<std::string> kTopKeys = {"name",
                                                           "summary",
                                                           "package_paths",
                                                           "robots",
                                                           "objects",
                                                           "environment",
                                                           "initial",
                                                           "goal",
                                                           "rules",
                                                           "planner",
                                                           "initial_grasps",
                                                           "goal_grasps",
                                                           "goal_configuration",
                                                           "locked_joints",
                                                           "projection",
                                                           "state_rules",
                                                           "balance",
                                                           "joint_limits",
                                                           "speed_scaling",
                                                           "margins",
                                                           "disabled_collisions",
                                                           "preplacement"};

  Vector3 vector3(const Node& n, const std::string& path, const std::string& layout) const {
    const auto v = numbers(n, path, 3, layout);
    return Vector3(v[0], v[1], v[2]);
  }

  // --- files ---------------------------------------------------------------------------------

  void readPackagePaths(const Node& n, SceneFile& scene) const {
    for (const fs::path& root : options_.packageRoots)
      scene.packageRoots.push_back(fs::absolute(root).lexically_normal());
    if (!n) return;
    requireList(n, "package_paths", "a list of folders");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string path = "package_paths[" + std::to_string(i) + "]";
      const std::string written = text(n[i], path);
      const fs::path folder = fs::absolute(base_ / written).lexically_normal();
      // Not an error: a root given on the command line may stand in for it (a scene written
      // on another machine); a file that is then still missing is reported by name.
      std::error_code ec;
      if (!fs::is_directory(folder, ec)) {
        scene.warnings.push_back(ImportError::format(
            at(n[i], path), "package path '" + written + "' (resolved to " + folder.string() +
                                ") is not a folder, skipped; paths are relative to the scene "
                                "file's folder"));
        continue;
      }
      scene.packageRoots.push_back(folder);
    }
  }

  /// The file a `urdf`/`srdf` value names (relative to the scene file, or package://).
  fs::path resolveFile(const Node& n, const std::string& path, std::string& written) const {
    written = text(n, path);
    if (written.empty()) fail(n, path, "empty file name");
    return resolver_.resolve(written, base_, at(n, path));
  }

  std::string readFile(const Node& n, const std::string& path, const fs::path& file,
                       const std::string& written, const char* kind) const {
    try {
      return readInputFile(file, kind);
    } catch (const ImportError& e) {
      fail(n, path,
           "cannot read the " + std::string(kind) + " file '" + written + "' (resolved to " +
               file.string() + "): " + e.message() +
               "; relative paths are taken from the scene file's folder, package:// URIs from "
               "the package paths");
    }
  }

  // --- parts ---------------------------------------------------------------------------------

  SE3 pose(const Node& n, const std::string& path) const {
    requireMap(n, path, "a pose {xyz: [x, y, z], rpy: [r, p, y]} or {xyz, quaternion}");
    checkKeys(n, path, {"xyz", "rpy", "quaternion"});
    Vector3 t = Vector3::Zero();
    if (const Node xyz = n["xyz"]) t = vector3(xyz, path + ".xyz", "x y z, metres");
    const Node rpy = n["rpy"], quaternion = n["quaternion"];
    if (rpy && quaternion) fail(n, path, "both rpy and quaternion are given; keep one of them");
    if (rpy) return SE3::fromRpy(t, vector3(rpy, path + ".rpy", "roll pitch yaw, radians"));
    if (quaternion) {
      const auto q = numbers(quaternion, path + ".quaternion", 4, "x y z w");
      if (const auto problem = io::quaternionProblem(q[3], q[0], q[1], q[2]))
        fail(quaternion, path + ".quaternion",
             "the quaternion " + *problem +
                 "; give a unit quaternion [x, y, z, w] ([0, 0, 0, 1] "
                 "for no rotation)");
      return SE3(Quaternion(q[3], q[0], q[1], q[2]), t);
    }
    return SE3::translation(t);
  }

  JointType rootJoint(const Node& n, const std::string& path) const {
    const std::string s = text(n, path);
    if (s == "fixed") return JointType::Fixed;
    if (s == "planar") return JointType::Planar;
    if (s == "floating") return JointType::Floating;
    fail(n, path, "unknown root joint '" + s + "'; expected fixed, planar or floating");
  }

  void bounds(const Node& n, const std::string& path, CellPart& part) const {
    requireMap(n, path, "a map {lower: [x, y, z], upper: [x, y, z]}");
    checkKeys(n, path, {"lower", "upper"});
    if (part.rootJoint == JointType::Fixed)
      fail(n, path,
           "bounds are given but the root joint is fixed; remove them or set "
           "root_joint to planar or floating");
    const bool planar = part.rootJoint == JointType::Planar;
    Vector3 limit[2];
    const char* keys[] = {"lower", "upper"};
    for (int k = 0; k < 2; ++k) {
      const Node v = n[keys[k]];
      const std::string p = path + "." + keys[k];
      if (!v) fail(n, p, std::string("missing '") + keys[k] + "'; give both lower and upper");
      if (planar && v.IsSequence() && v.size() == 2) {
        const auto xy = numbers(v, p, 2, "x y");
        limit[k] = Vector3(xy[0], xy[1], 0.0);  // the plane has no z
      } else {
        limit[k] = vector3(v, p, planar ? "x y [z]" : "x y z");
      }
    }
    if (const auto problem = io::boundsProblem(limit[0], limit[1])) fail(n, path, *problem);
    part.rootLower = limit[0];
    part.rootUpper = limit[1];
  }

  CellPart readPart(const Node& n, const std::string& at0, PartKind kind,
                    std::vector<std::string>& warnings) {
    requireMap(n, at0, "a part {name: ..., urdf: ...}");
    CellPart part;
    part.kind = kind;
    if (!n["name"]) fail(n, at0, "missing 'name' (the part's prefix, e.g. 'arm')");
    part.prefix = name(n["name"], at0 + ".name");
    if (part.prefix.find('/') != std::string::npos)
      fail(n["name"], at0 + ".name",
           "name '" + part.prefix +
               "' contains '/'; prefixes are "
               "plain names (joints are named prefix/joint)");
    const std::string path = at0 + " (" + part.prefix + ")";
    checkKeys(n, path, {"name", "urdf", "srdf", "pose", "root_joint", "bounds", "annotations"});
    if (auto [it, fresh] = partLines_.emplace(part.prefix, at(n, path).line); !fresh)
      fail(n["name"], path + ".name",
           "a part named '" + part.prefix + "' is already defined at line " +
               std::to_string(it->second) + "; names must be unique");

    if (!n["urdf"]) fail(n, path, "missing 'urdf' (the model file, relative to the scene file)");
    std::string written;
    const fs::path urdf = resolveFile(n["urdf"], path + ".urdf", written);
    part.source.urdf = readFile(n["urdf"], path + ".urdf", urdf, written, "URDF");
    part.source.urdfName = urdf.string();
    part.source.baseDirectory = urdf.parent_path().string();
    if (const Node s = n["srdf"]) {
      const fs::path srdf = resolveFile(s, path + ".srdf", written);
      part.source.srdf = readFile(s, path + ".srdf", srdf, written, "SRDF");
      part.source.srdfName = srdf.string();
    }

    if (const Node p = n["pose"]) part.basePose = pose(p, path + ".pose");
    part.rootJoint = kind == PartKind::Object ? JointType::Floating : JointType::Fixed;
    if (const Node r = n["root_joint"]) {
      part.rootJoint = rootJoint(r, path + ".root_joint");
      if (kind == PartKind::Environment && part.rootJoint != JointType::Fixed)
        fail(r, path + ".root_joint",
             "environment parts never move, so their root joint is fixed; list the model "
             "under objects to move it");
    }
    if (const Node b = n["bounds"]) {
      bounds(b, path + ".bounds", part);
      partBounds_[part.prefix] = at(b, path + ".bounds").line;
    } else if (part.rootJoint != JointType::Fixed) {
      // Warned once joint_limits, which may give them, are read.
      unboundedRoots_.emplace_back(part.prefix, at(n, path));
    }

    // The URDF is parsed here so that annotation links are checked with the scene's line
    // numbers; buildCell would only name the part.
    const RobotDescription robot = parseUrdfString(part.source.urdf, part.source.urdfName,
                                                   part.source.baseDirectory, importOptions_);
    if (const Node a = n["annotations"]) {
      SemanticDescription srdf;
      if (!part.source.srdf.empty()) {
        srdf = parseSrdfString(part.source.srdf, part.source.srdfName);
        warnings.insert(warnings.end(), srdf.warnings.begin(), srdf.warnings.end());
        if (part.kind == PartKind::Robot) completeFingerJoints(robot, srdf);
      }
      PartAnnotations annotations{srdf.grippers, srdf.handles, srdf.contacts};
      readAnnotations(a, path + ".annotations", robot, annotations);
      part.annotations = std::move(annotations);
    }
    return part;
  }

  // --- annotations ---------------------------------------------------------------------------

  std::string link(const Node& n, const std::string& path, const RobotDescription& robot) const {
    const std::string l = text(n, path);
    if (!robot.findLink(l)) {
      std::vector<std::string> links;
      for (const LinkDescription& d : robot.links) links.push_back(d.name);
      fail(n, path,
           "no link '" + l + "' in " + robot.sourcePath + " (links: " + joined(links) + ")");
    }
    return l;
  }

  DofMask mask(const Node& n, const std::string& path) const {
    const char* help =
        "; write six booleans [tx, ty, tz, rx, ry, rz] (true = constrained) or a string of "
        "six 0/1 such as \"111110\"";
    DofMask out{};
    if (n.IsSequence()) {
      if (n.size() != 6)
        fail(n, path, "the mask has " + std::to_string(n.size()) + " values" + help);
      for (std::size_t k = 0; k < 6; ++k)
        out[k] = boolean(n[k], path + "[" + std::to_string(k) + "]");
      return out;
    }
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      if (s.size() == 6 &&
          std::all_of(s.begin(), s.end(), [](char c) { return c == '0' || c == '1'; })) {
        for (std::size_t k = 0; k < 6; ++k) out[k] = s[k] == '1';
        return out;
      }
    }
    fail(n, path, "bad mask " + describeYaml(n) + help);
  }

  double clearance(const Node& n, const std::string& path) const {
    const double c = number(n, path);
    if (const auto problem = io::clearanceProblem(c)) fail(n, path, *problem);
    return c;
  }

  /// A gripper's finger joints: a list of {joint, open, closed} (checkFingerJoint).
  std::vector<FingerJoint> fingers(const Node& n, const std::string& path,
                                   const RobotDescription& robot) const {
    requireList(n, path, "a list of finger joints {joint: name, open: value, closed: value}");
    std::vector<FingerJoint> out;
    for (std::size_t k = 0; k < n.size(); ++k) {
      const Node f = n[k];
      const std::string p = path + "[" + std::to_string(k) + "]";
      requireMap(f, p, "a finger joint {joint: name, open: value, closed: value}");
      checkKeys(f, p, {"joint", "open", "closed"});
      for (const char* key : {"joint", "open", "closed"})
        if (!f[key]) fail(f, p, std::string("missing '") + key + "'");
      FingerJoint finger{text(f["joint"], p + ".joint"), number(f["open"], p + ".open"),
                         number(f["closed"], p + ".closed")};
      try {
        checkFingerJoint(robot, finger, "finger");
      } catch (const std::invalid_argument& e) {
        fail(f, p, e.what());
      }
      out.push_back(std::move(finger));
    }
    return out;
  }

  /// The entry named by `n["name"]` in `list`, or a new one appended; `created` says which.
  template <class Annotation>
  Annotation& entry(const Node& n, const std::string& path, std::vector<Annotation>& list,
                    bool& created) const {
    requireMap(n, path, "a map with at least 'name'");
    if (!n["name"]) fail(n, path, "missing 'name'");
    const std::string id = name(n["name"], path + ".name");
    auto it =
        std::find_if(list.begin(), list.end(), [&](const Annotation& a) { return a.name == id; });
    created = it == list.end();
    if (!created) return *it;
    list.emplace_back();
    list.back().name = id;
    return list.back();
  }

  void readAnnotations(const Node& n, const std::string& path, const RobotDescription& robot,
                       PartAnnotations& out) const {
    requireMap(n, path, "a map with grippers, handles, contacts or remove");
    checkKeys(n, path, {"remove", "grippers", "handles", "contacts"});
    if (const Node r = n["remove"]) {
      requireList(r, path + ".remove", "a list of annotation names");
      for (std::size_t i = 0; i < r.size(); ++i) {
        const std::string p = path + ".remove[" + std::to_string(i) + "]";
        const std::string id = text(r[i], p);
        const auto named = [&](const auto& a) { return a.name == id; };
        const std::size_t before = out.grippers.size() + out.handles.size() + out.contacts.size();
        std::erase_if(out.grippers, named);
        std::erase_if(out.handles, named);
        std::erase_if(out.contacts, named);
        if (before == out.grippers.size() + out.handles.size() + out.contacts.size()) {
          std::vector<std::string> names;
          for (const auto& a : out.grippers) names.push_back(a.name);
          for (const auto& a : out.handles) names.push_back(a.name);
          for (const auto& a : out.contacts) names.push_back(a.name);
          fail(r[i], p,
               "no annotation '" + id + "' to remove (the SRDF has: " +
                   (names.empty() ? std::string("none") : joined(names)) + ")");
        }
      }
    }
    if (const Node list = n["grippers"]) {
      requireList(list, path + ".grippers", "a list of grippers");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const Node g = list[i];
        const std::string p = path + ".grippers[" + std::to_string(i) + "]";
        bool created = false;
        GripperAnnotation& a = entry(g, p, out.grippers, created);
        checkKeys(g, p, {"name", "link", "pose", "clearance", "disabled_collisions", "fingers"});
        if (created && !g["link"]) fail(g, p, "new gripper '" + a.name + "' needs a 'link'");
        if (const Node v = g["link"]) a.link = link(v, p + ".link", robot);
        if (const Node v = g["pose"]) a.position = pose(v, p + ".pose");
        if (const Node v = g["clearance"]) a.clearance = clearance(v, p + ".clearance");
        if (const Node v = g["disabled_collisions"]) {
          requireList(v, p + ".disabled_collisions", "a list of link names");
          a.disabledCollisionLinks.clear();
          for (std::size_t k = 0; k < v.size(); ++k)
            a.disabledCollisionLinks.push_back(
                link(v[k], p + ".disabled_collisions[" + std::to_string(k) + "]", robot));
        }
        if (const Node v = g["fingers"]) a.fingers = fingers(v, p + ".fingers", robot);
      }
    }
    if (const Node list = n["handles"]) {
      requireList(list, path + ".handles", "a list of handles");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const Node h = list[i];
        const std::string p = path + ".handles[" + std::to_string(i) + "]";
        bool created = false;
        HandleAnnotation& a = entry(h, p, out.handles, created);
        checkKeys(h, p,
                  {"name", "link", "pose", "clearance", "mask", "mask_complement", "approach"});
        if (created && !h["link"]) fail(h, p, "new handle '" + a.name + "' needs a 'link'");
        if (const Node v = h["link"]) a.link = link(v, p + ".link", robot);
        if (const Node v = h["pose"]) a.position = pose(v, p + ".pose");
        if (const Node v = h["clearance"]) a.clearance = clearance(v, p + ".clearance");
        if (const Node v = h["mask"]) a.mask = mask(v, p + ".mask");
        if (const Node v = h["mask_complement"]) a.maskComplement = mask(v, p + ".mask_complement");
        if (const Node v = h["approach"]) {
          const Vector3 d = vector3(v, p + ".approach", "x y z, in the handle frame");
          if (const auto problem = io::directionProblem(d, "the approach direction"))
            fail(v, p + ".approach", *problem);
          a.approachingDirection = d.normalized();
        }
      }
    }
    if (const Node list = n["contacts"]) {
      requireList(list, path + ".contacts", "a list of contacts");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const Node c = list[i];
        const std::string p = path + ".contacts[" + std::to_string(i) + "]";
        bool created = false;
        ContactAnnotation& a = entry(c, p, out.contacts, created);
        checkKeys(c, p, {"name", "link", "points", "polygons"});
        if (created)
          for (const char* key : {"link", "points", "polygons"})
            if (!c[key]) fail(c, p, "new contact '" + a.name + "' needs '" + key + "'");
        if (const Node v = c["link"]) a.link = link(v, p + ".link", robot);
        if (const Node v = c["points"]) {
          requireList(v, p + ".points", "a list of points [x, y, z]");
          if (v.size() == 0) fail(v, p + ".points", "the point list is empty");
          a.points.clear();
          for (std::size_t k = 0; k < v.size(); ++k)
            a.points.push_back(vector3(v[k], p + ".points[" + std::to_string(k) + "]", "x y z"));
        }
        if (const Node v = c["polygons"]) {
          requireList(v, p + ".polygons", "a list of polygons, each a list of point indices");
          if (v.size() == 0) fail(v, p + ".polygons", "the polygon list is empty");
          a.polygons.clear();
          for (std::size_t k = 0; k < v.size(); ++k) {
            const std::string pk = p + ".polygons[" + std::to_string(k) + "]";
            requireList(v[k], pk, "a list of point indices");
            std::vector<int> polygon;
            for (std::size_t j = 0; j < v[k].size(); ++j)
              polygon.push_back(integer<int>(v[k][j], pk + "[" + std::to_string(j) + "]"));
            a.polygons.push_back(std::move(polygon));
          }
        }
        // Checked after both keys are read: either may have changed the other's range.
        const Node polygons = c["polygons"];
        for (std::size_t k = 0; k < a.polygons.size(); ++k)
          if (const auto problem = io::polygonProblem(a.polygons[k], a.points.size()))
            fail(polygons ? polygons[k] : c, p + ".polygons[" + std::to_string(k) + "]", *problem);
      }
    }
  }

  // --- initial, goal, rules, planner ---------------------------------------------------------

  std::vector<ValueEntry> readValues(const Node& n, const std::string& path,
                                     const CellDescription& cell) const {
    requireMap(n, path,
               "a map of joint values (prefix/joint: value) and object poses "
               "(object: {xyz, rpy})");
    std::vector<ValueEntry> out;
    std::set<std::string> seen;
    for (const auto& item : n) {
      const Node keyNode = item.first, value = item.second;
      const std::string key = text(keyNode, path);
      const std::string p = path + "." + key;
      ValueEntry e;
      e.where = at(keyNode, p);
      const auto part = std::find_if(cell.parts.begin(), cell.parts.end(),
                                     [&](const CellPart& c) { return c.prefix == key; });
      if (part != cell.parts.end()) {
        // An object (or a robot on a free root) by its name: the pose of its root joint.
        if (part->rootJoint == JointType::Fixed)
          fail(keyNode, p,
               "part '" + key +
                   "' has a fixed root, so it has no pose to set "
                   "here; give joint values as '" +
                   key +
                   "/<joint>: value' or set "
                   "its pose in the part's 'pose'");
        const SE3 m = pose(value, p);
        e.joint = key + "/root_joint";
        if (part->rootJoint == JointType::Floating) {
          const Quaternion q = m.quaternion();
          e.values = {m.t.x(), m.t.y(), m.t.z(), q.x(), q.y(), q.z(), q.w()};
        } else {
          // A planar root moves in the plane of its base pose: x, y and the angle about z.
          const Vector3 z = m.R.col(2);
          if (std::abs(m.t.z()) > 1e-12 || (z - Vector3::UnitZ()).norm() > 1e-9)
            fail(value, p,
                 "part '" + key +
                     "' has a planar root: give x, y and a yaw only "
                     "(z = 0, roll = pitch = 0)");
          e.values = {m.t.x(), m.t.y(), std::atan2(m.R(1, 0), m.R(0, 0))};
        }
      } else if (value.IsMap()) {
        std::vector<std::string> parts;
        for (const CellPart& c : cell.parts) parts.push_back(c.prefix);
        fail(keyNode, p,
             "'" + key + "' is neither a part nor a prefixed joint (parts: " + joined(parts) +
                 "); a pose is given by the part's name");
      } else if (value.IsScalar()) {
        e.joint = key;
        e.values = {number(value, p)};
      } else if (value.IsSequence()) {
        e.joint = key;
        e.values = numbers(value, p, 0, "the joint's configuration");
      } else {
        fail(value, p,
             "expected a number or a list of numbers for joint '" + key +
                 "' (or the name of an object with a pose), got " + describeYaml(value));
      }
      if (!seen.insert(e.joint).second)
        fail(keyNode, p, "'" + e.joint + "' is given twice in " + path);
      out.push_back(std::move(e));
    }
    return out;
  }

  std::vector<GraphRule> readRules(const Node& n) const {
    requireList(n, "rules", "a list of rules {grippers: regex, handles: regex, allow: bool}");
    std::vector<GraphRule> rules;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = "rules[" + std::to_string(i) + "]";
      const Node r = n[i];
      requireMap(r, p, "a rule {grippers: regex, handles: regex, allow: bool}");
      checkKeys(r, p, {"grippers", "handles", "allow"});
      GraphRule rule;
      using Field = std::pair<const char*, std::string*>;
      for (auto [key, field] : {Field{"grippers", &rule.grippers}, Field{"handles", &rule.handles}})
        if (const Node v = r[key]) {
          *field = text(v, p + "." + key);
          try {
            checkRulePattern(*field);
          } catch (const std::invalid_argument& e) {
            fail(v, p + "." + key, e.what());
          }
        }
      if (!r["allow"]) fail(r, p, "missing 'allow' (true or false)");
      rule.allow = boolean(r["allow"], p + ".allow");
      rules.push_back(rule);
    }
    return rules;
  }

  std::vector<HeldHandle> readGrasps(const Node& n, const std::string& path,
                                     std::vector<NamedEntry>& names) const {
    requireList(n, path, "a list of grasps {gripper: prefix/gripper, handle: prefix/handle}");
    std::vector<HeldHandle> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      const Node g = n[i];
      requireMap(g, p, "a grasp {gripper: prefix/gripper, handle: prefix/handle}");
      checkKeys(g, p, {"gripper", "handle"});
      HeldHandle h;
      for (const char* key : {"gripper", "handle"}) {
        if (!g[key]) fail(g, p, std::string("missing '") + key + "'");
        const std::string value = name(g[key], p + "." + key);
        (std::string(key) == "gripper" ? h.gripper : h.handle) = value;
        names.push_back(
            {value,
             std::string(key) == "gripper" ? NamedEntry::Kind::Gripper : NamedEntry::Kind::Handle,
             at(g[key], p + "." + key),
             {}});
      }
      out.push_back(std::move(h));
    }
    return out;
  }

  std::vector<LockedJoint> readLocks(const Node& n, std::vector<NamedEntry>& names) const {
    const char* what = "a list of locked joints {joint: prefix/joint, value: v, states: [...]}";
    requireList(n, "locked_joints", what);
    std::vector<LockedJoint> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = "locked_joints[" + std::to_string(i) + "]";
      const Node l = n[i];
      requireMap(l, p, what);
      checkKeys(l, p, {"joint", "value", "states"});
      LockedJoint lock;
      if (!l["joint"]) fail(l, p, "missing 'joint' (a prefixed joint name)");
      lock.joint = name(l["joint"], p + ".joint");
      if (!l["value"])
        fail(l, p,
             "missing 'value' (the joint's value, or a list for a "
             "multi-coordinate joint)");
      const Node v = l["value"];
      lock.values = v.IsSequence() ? numbers(v, p + ".value", 0, "the joint's configuration")
                                   : std::vector<double>{number(v, p + ".value")};
      if (const Node st = l["states"]) {
        requireList(st, p + ".states", "a list of graph state names");
        for (std::size_t k = 0; k < st.size(); ++k)
          lock.states.push_back(text(st[k], p + ".states[" + std::to_string(k) + "]"));
      }
      names.push_back(
          {lock.joint, NamedEntry::Kind::Joint, at(l["joint"], p + ".joint"), lock.values});
      out.push_back(std::move(lock));
    }
    return out;
  }

  std::vector<StateRule> readStateRules(const Node& n) const {
    const char* what =
        "a list of state rules {grippers: [patterns], handles: [patterns], allow: bool}";
    requireList(n, "state_rules", what);
    std::vector<StateRule> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = "state_rules[" + std::to_string(i) + "]";
      const Node r = n[i];
      requireMap(r, p, what);
      checkKeys(r, p, {"grippers", "handles", "allow"});
      StateRule rule;
      for (const char* key : {"grippers", "handles"}) {
        if (!r[key]) fail(r, p, std::string("missing '") + key + "' (a list of patterns)");
        const Node list = requireList(r[key], p + "." + key, "a list of patterns");
        auto& target = std::string(key) == "grippers" ? rule.grippers : rule.handles;
        for (std::size_t k = 0; k < list.size(); ++k) {
          const std::string pk = p + "." + key + "[" + std::to_string(k) + "]";
          target.push_back(list[k].IsNull() ? std::string() : text(list[k], pk));
        }
      }
      if (rule.grippers.size() != rule.handles.size())
        fail(r, p,
             "the rule has " + std::to_string(rule.grippers.size()) + " gripper patterns and " +
                 std::to_string(rule.handles.size()) +
                 " handle patterns; give one handle pattern per gripper (\"\" = holds nothing)");
      if (!r["allow"]) fail(r, p, "missing 'allow' (true or false)");
      rule.allow = boolean(r["allow"], p + ".allow");
      try {
        StateRuleMatcher({rule}, {});
      } catch (const std::invalid_argument& e) {
        fail(r, p, e.what());
      }
      out.push_back(std::move(rule));
    }
    return out;
  }

  /// One balance map or a list of them; `where` gets each entry's place for the model checks.
  std::vector<BalanceConstraint> readBalance(const Node& n,
                                             std::vector<SourceLocation>& where) const {
    const char* what =
        "a balance {robot: name, left_foot: prefix/joint, right_foot: prefix/joint, com_of: "
        "[prefix/joint], com_mask: [x, y, z]} or a list of them";
    std::vector<Node> entries;
    std::vector<std::string> paths;
    if (n.IsMap()) {
      entries.push_back(n);
      paths.push_back("balance");
    } else {
      requireList(n, "balance", what);
      for (std::size_t i = 0; i < n.size(); ++i) {
        entries.push_back(n[i]);
        paths.push_back("balance[" + std::to_string(i) + "]");
      }
    }
    std::vector<BalanceConstraint> out;
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Node& b = entries[i];
      const std::string& p = paths[i];
      requireMap(b, p, what);
      checkKeys(b, p, {"robot", "left_foot", "right_foot", "com_of", "com_mask"});
      BalanceConstraint balance;
      for (auto [key, field] :
           {std::pair{"robot", &balance.robot}, std::pair{"left_foot", &balance.leftFoot},
            std::pair{"right_foot", &balance.rightFoot}}) {
        if (!b[key])
          fail(b, p,
               std::string("missing '") + key + "' (" +
                   (std::string(key) == "robot" ? "the robot's name"
                                                : "the prefixed ankle joint or foot link") +
                   ")");
        *field = name(b[key], p + "." + key);
      }
      if (const Node c = b["com_of"]) {
        if (c.IsSequence()) {
          for (std::size_t k = 0; k < c.size(); ++k)
            balance.comOf.push_back(name(c[k], p + ".com_of[" + std::to_string(k) + "]"));
          if (balance.comOf.empty())
            fail(c, p + ".com_of", "the list is empty; leave 'com_of' out for the whole robot");
        } else {
          balance.comOf.push_back(name(c, p + ".com_of"));
        }
      }
      if (const Node m = b["com_mask"]) {
        requireList(m, p + ".com_mask", "three booleans (x, y, z in the left foot frame)");
        if (m.size() != 3)
          fail(m, p + ".com_mask",
               "expected three booleans (x, y, z), got " + std::to_string(m.size()));
        for (std::size_t k = 0; k < 3; ++k)
          balance.comMask[k] = boolean(m[k], p + ".com_mask[" + std::to_string(k) + "]");
        if (!balance.comMask[0] && !balance.comMask[1] && !balance.comMask[2])
          fail(m, p + ".com_mask", "the mask keeps no component; keep at least one");
      }
      for (const BalanceConstraint& other : out)
        if (other.robot == balance.robot)
          fail(b, p, "robot '" + balance.robot + "' is balanced twice; give one balance per robot");
      where.push_back(at(b, p));
      out.push_back(std::move(balance));
    }
    return out;
  }

  void readProjection(const Node& n, TaskModel& task) const {
    requireMap(n, "projection", "a map {tolerance, error_threshold, max_iterations}");
    checkKeys(n, "projection", {"tolerance", "error_threshold", "max_iterations"});
    if (const Node v = n["tolerance"]) {
      task.projectionTolerance = number(v, "projection.tolerance");
      if (task.projectionTolerance < 0)
        fail(v, "projection.tolerance", "the tolerance is negative; give a distance >= 0");
    }
    if (const Node v = n["error_threshold"]) {
      task.errorThreshold = number(v, "projection.error_threshold");
      if (!(*task.errorThreshold > 0))
        fail(v, "projection.error_threshold", "the error threshold must be > 0");
    }
    if (const Node v = n["max_iterations"]) {
      task.maxProjectionIterations = integer<int>(v, "projection.max_iterations");
      if (*task.maxProjectionIterations < 1)
        fail(v, "projection.max_iterations", "the iteration cap must be >= 1");
    }
  }

  SolveSettings readPlanner(const Node& n) const {
    requireMap(n, "planner", "a map {name, parameters, optimizer, seed, time_limit, ...}");
    checkKeys(
        n, "planner",
        {"name", "parameters", "optimizer", "seed", "time_limit", "max_iterations", "threads"});
    SolveSettings s;
    if (const Node v = n["name"]) s.planner = name(v, "planner.name");
    if (const Node v = n["parameters"]) s.plannerParameters = assignments(v, "planner.parameters");
    if (const Node v = n["optimizer"]) {
      if (v.IsMap()) {
        checkKeys(v, "planner.optimizer", {"name", "parameters"});
        if (const Node o = v["name"]) s.optimizer = name(o, "planner.optimizer.name");
        if (const Node o = v["parameters"])
          s.optimizerParameters = assignments(o, "planner.optimizer.parameters");
      } else {
        s.optimizer = name(v, "planner.optimizer");
      }
    }
    if (const Node v = n["seed"]) s.seed = integer<std::uint64_t>(v, "planner.seed");
    if (const Node v = n["time_limit"]) s.timeLimit = number(v, "planner.time_limit");
    if (const Node v = n["max_iterations"])
      s.maxIterations = integer<std::int64_t>(v, "planner.max_iterations");
    if (const Node v = n["threads"]) s.threads = integer<int>(v, "planner.threads");
    try {
      validate(s);
    } catch (const std::invalid_argument& e) {
      fail(n, "planner", e.what());
    }
    return s;
  }

  fs::path base_;
  SceneOptions options_;
  PackageResolver resolver_;
  ImportOptions importOptions_;
  MeshCache meshCache_;
  std::map<std::string, int> partLines_;
  /// Parts whose `bounds` bound their root, with the key's line.
  std::map<std::string, int> partBounds_;
  std::vector<std::pair<std::string, SourceLocation>> unboundedRoots_;
};

}  // namespace

SceneFile parseSceneString(const std::string& text, const std::string& sourceName,
                           const fs::path& baseDirectory, const SceneOptions& options) {
  const Node root = parseYaml(text, sourceName);
  return SceneReader(sourceName, baseDirectory, options).run(root);
}

SceneFile loadSceneFile(const fs::path& file, const SceneOptions& options) {
  const std::string text = readInputFile(file, "scene");
  std::error_code ec;
  return parseSceneString(text, file.string(), fs::absolute(file, ec).parent_path(), options);
}

}  // namespace afford
