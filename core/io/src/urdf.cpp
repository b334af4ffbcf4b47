#include "afford/io/urdf.hpp"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <console_bridge/console.h>

#include <map>
#include <mutex>
#include <set>
#include <string_view>
#include <tuple>

#include "afford/io/input_limits.hpp"
#include "afford/io/package_resolver.hpp"
#include "afford/io/value_check.hpp"
#include "xml_util.hpp"

namespace afford {
namespace fs = std::filesystem;
using tinyxml2::XMLElement;

namespace {

// ------------------------------------------------------------------------------------------
// Pre-scan: everything urdfdom would reject (or silently accept) is checked here with lines.

struct GeometryScan {
  SourceLocation where;      ///< the <visual>/<collision> element
  SourceLocation meshWhere;  ///< the <mesh> element, when a mesh
  SE3 origin;
  std::optional<Eigen::Vector4d> rgba;
};
struct LinkScan {
  std::string name;
  SourceLocation where;
  std::vector<GeometryScan> visuals, collisions;
};
struct JointScan {
  std::string name;
  SourceLocation where;
  SE3 origin;
  std::string mimicked;       ///< the joint named by <mimic joint=...>, empty when none
  std::string parent, child;  ///< link names of <parent link=...> and <child link=...>
};
struct Scan {
  std::vector<LinkScan> links;
  std::vector<JointScan> joints;
  /// Joints whose <limit velocity="0">: read as "no velocity limit", as ROS tools do.
  std::vector<std::string> unlimitedVelocity;
};

// Velocities below this (rad/s or m/s) are typing errors, not limits: a trajectory at 1e-300
// would take longer than the age of the universe.
constexpr double kMinVelocityLimit = 1e-6;

const std::map<std::string, JointType> kJointTypes = {
    {"revolute", JointType::Revolute},   {"continuous", JointType::Continuous},
    {"prismatic", JointType::Prismatic}, {"fixed", JointType::Fixed},
    {"floating", JointType::Floating},   {"planar", JointType::Planar}};

class Scanner {
 public:
  explicit Scanner(std::string file) : file_(std::move(file)) {}

  Scan run(const XMLElement* robot) {
    if (std::string(robot->Name()) != "robot")
      fail(robot, std::string("the root element is <") + robot->Name() +
                      ">, expected <robot>; is this a URDF file?");
    requiredName(robot, "name");
    std::size_t links = 0, joints = 0;
    for (const XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
      links += std::string_view(e->Name()) == "link";
      joints += std::string_view(e->Name()) == "joint";
    }
    const std::size_t maxLinks = inputLimits().maxLinks;
    if (links > maxLinks || joints > maxLinks)
      fail(robot, "the robot has " + std::to_string(links) + " links and " +
                      std::to_string(joints) + " joints; each count is limited to " +
                      limitText(maxLinks, "AFFORD_MAX_LINKS"));
    // Materials first: visuals may name a material defined anywhere in the file.
    for (const XMLElement* m = robot->FirstChildElement("material"); m;
         m = m->NextSiblingElement("material"))
      material(m);
    for (const XMLElement* l = robot->FirstChildElement("link"); l;
         l = l->NextSiblingElement("link"))
      for (const char* kind : {"visual"})
        for (const XMLElement* v = l->FirstChildElement(kind); v; v = v->NextSiblingElement(kind))
          if (const XMLElement* m = v->FirstChildElement("material")) material(m);

    Scan scan;
    std::map<std::string, int> linkLines, jointLines;
    for (const XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "link") {
        const std::string name = requiredName(e, "name");
        if (auto [it, fresh] = linkLines.emplace(name, e->GetLineNum()); !fresh)
          fail(e, "duplicate link name '" + name + "' (first defined at line " +
                      std::to_string(it->second) + "); give every link a unique name");
        scan.links.push_back(link(e, name));
      } else if (tag == "joint") {
        const std::string name = requiredName(e, "name");
        if (auto [it, fresh] = jointLines.emplace(name, e->GetLineNum()); !fresh)
          fail(e, "duplicate joint name '" + name + "' (first defined at line " +
                      std::to_string(it->second) + "); give every joint a unique name");
        scan.joints.push_back(joint(e, name, scan));
      }
    }
    if (scan.links.empty()) fail(robot, "no <link> element; a URDF needs at least one link");
    checkMimics(scan);
    checkTree(scan);
    return scan;
  }

 private:
  [[noreturn]] void fail(const XMLElement* e, const std::string& message) const {
    throw ImportError(xml::at(file_, e), message);
  }

  std::string required(const XMLElement* e, const char* attr) const {
    return xml::requiredAttribute(file_, e, attr);
  }
  std::string requiredName(const XMLElement* e, const char* attr) const {
    return xml::requiredName(file_, e, attr);
  }

  /// Refuses any of `values` (read from `attr`) outside (lo, hi]; `expected` says what is valid.
  void inRange(const XMLElement* e, const char* attr, const std::vector<double>& values, double lo,
               double hi, const std::string& expected) const {
    for (double v : values)
      if (!(v > lo && v <= hi))
        fail(e, std::string("attribute ") + attr + " '" + e->Attribute(attr) +
                    "': " + xml::formatNumber(v) + " is not " + expected);
  }
  void positiveLengths(const XMLElement* e, const char* attr, std::size_t count) const {
    inRange(e, attr, *numbers(e, attr, count, true), 0.0, io::kMaxLength,
            "a positive length of at most " + xml::formatNumber(io::kMaxLength) + " m");
  }

  /// The joints must make the links one tree. urdfdom refuses the other cases too, but leaks
  /// the links it had connected (shared_ptr cycles) and names no line; so they are refused
  /// here first: an unknown link, a joint from a link to itself, a link with two parent joints,
  /// more than one root, and links that the root does not reach (they hang in a loop).
  /// Iterative; O(n log n) in the number of links and joints.
  void checkTree(const Scan& scan) const {
    std::map<std::string, const LinkScan*> links;
    for (const LinkScan& l : scan.links) links.emplace(l.name, &l);
    std::map<std::string, const JointScan*> parentJoint;       // by child link
    std::multimap<std::string, const JointScan*> childJoints;  // by parent link
    for (const JointScan& j : scan.joints) {
      for (const std::string* link : {&j.parent, &j.child})
        if (!links.count(*link))
          throw ImportError(j.where, "joint '" + j.name + "' names unknown " +
                                         (link == &j.parent ? "parent" : "child") + " link '" +
                                         *link + "'; name a <link> of this file");
      if (j.parent == j.child)
        throw ImportError(j.where, "joint '" + j.name + "' connects link '" + j.child +
                                       "' to itself; its parent and child must differ");
      if (auto [it, fresh] = parentJoint.emplace(j.child, &j); !fresh)
        throw ImportError(j.where, "link '" + j.child + "' is the child of joint '" +
                                       it->second->name + "' (" + "line " +
                                       std::to_string(it->second->where.line) + ") and of joint '" +
                                       j.name +
                                       "'; a link has one parent joint (a closed chain cannot be "
                                       "stated in URDF: leave one joint out)");
      childJoints.emplace(j.parent, &j);
    }
    const LinkScan* root = nullptr;
    for (const LinkScan& l : scan.links) {
      if (parentJoint.count(l.name)) continue;
      if (root)
        throw ImportError(l.where, "two root links, '" + root->name + "' (" + "line " +
                                       std::to_string(root->where.line) + ") and '" + l.name +
                                       "': no joint has either as its child; the links must make "
                                       "one tree, so connect one to the other with a joint");
      root = &l;
    }
    std::size_t reached = 0;
    if (root) {
      std::vector<const std::string*> open{&root->name};
      while (!open.empty()) {
        const std::string* link = open.back();
        open.pop_back();
        ++reached;
        const auto [first, last] = childJoints.equal_range(*link);
        for (auto it = first; it != last; ++it) open.push_back(&it->second->child);
      }
    }
    if (reached == scan.links.size()) return;
    // Every link has a parent joint but some cannot be reached from the root: a loop.
    for (const LinkScan& l : scan.links) {
      std::string loop;
      std::set<std::string> seen;
      const std::string* at = &l.name;
      while (parentJoint.count(*at) && seen.insert(*at).second) at = &parentJoint.at(*at)->parent;
      if (!parentJoint.count(*at)) continue;  // reached a root: this link is in the tree
      const std::string start = *at;
      do {
        const JointScan* j = parentJoint.at(*at);
        loop += "'" + j->name + "' <- ";
        at = &j->parent;
      } while (*at != start);
      loop.resize(loop.size() - 4);
      throw ImportError(parentJoint.at(start)->where,
                        "the joints " + loop + " form a loop" +
                            (root ? ", which the root link '" + root->name + "' does not reach"
                                  : " and no link is left as the root") +
                            "; a URDF is a tree: leave one of these joints out");
    }
  }

  /// A mimic joint must end at a joint that does not mimic: a joint mimicking itself or a
  /// cycle of mimics has no value to copy. The walk is iterative; each joint is visited once.
  void checkMimics(const Scan& scan) const {
    std::map<std::string, const JointScan*> byName;
    for (const JointScan& j : scan.joints) byName.emplace(j.name, &j);
    std::map<std::string, int> state;  // 1: on the current walk, 2: known to end well
    for (const JointScan& start : scan.joints) {
      std::vector<const JointScan*> walk;
      const JointScan* j = &start;
      while (j && !j->mimicked.empty() && state[j->name] != 2) {
        if (state[j->name] == 1) {
          std::string cycle;
          bool inCycle = false;
          for (const JointScan* w : walk) {
            inCycle = inCycle || w == j;
            if (inCycle) cycle += "'" + w->name + "' -> ";
          }
          throw ImportError(
              j->where, walk.size() == 1 || cycle == "'" + j->name + "' -> "
                            ? "joint '" + j->name + "' mimics itself; name another joint in <mimic>"
                            : "the mimic joints form a cycle (" + cycle + "'" + j->name +
                                  "'); one joint of the chain must not mimic");
        }
        state[j->name] = 1;
        walk.push_back(j);
        const auto next = byName.find(j->mimicked);
        if (next == byName.end())
          throw ImportError(j->where, "joint '" + j->name + "' mimics unknown joint '" +
                                          j->mimicked + "'; name a joint of this file");
        j = next->second;
      }
      for (const JointScan* w : walk) state[w->name] = 2;
    }
  }

  std::optional<std::vector<double>> numbers(const XMLElement* e, const char* attr,
                                             std::size_t count, bool isRequired = false) const {
    const char* v = e->Attribute(attr);
    if (!v) {
      if (isRequired)
        fail(e, std::string("missing required attribute '") + attr + "' (" + std::to_string(count) +
                    " number" + (count == 1 ? "" : "s") + ")");
      return std::nullopt;
    }
    return xml::parseNumbers(v, count, xml::at(file_, e), std::string("attribute ") + attr);
  }

  SE3 origin(const XMLElement* parent) const {
    const XMLElement* o = parent->FirstChildElement("origin");
    if (!o) return SE3();
    const auto xyz = numbers(o, "xyz", 3);
    const auto rpy = numbers(o, "rpy", 3);
    if (xyz)
      inRange(o, "xyz", *xyz, -io::kMaxLength, io::kMaxLength,
              "a position within " + xml::formatNumber(io::kMaxLength) + " m");
    if (rpy) inRange(o, "rpy", *rpy, -1e6, 1e6, "an angle within 1e6 rad");
    const Vector3 t = xyz ? Vector3((*xyz)[0], (*xyz)[1], (*xyz)[2]) : Vector3::Zero();
    const Vector3 r = rpy ? Vector3((*rpy)[0], (*rpy)[1], (*rpy)[2]) : Vector3::Zero();
    return SE3::fromRpy(t, r);
  }

  std::optional<Eigen::Vector4d> color(const XMLElement* m) const {
    const XMLElement* c = m->FirstChildElement("color");
    if (!c) return std::nullopt;
    const auto v = numbers(c, "rgba", 4, true);
    return Eigen::Vector4d((*v)[0], (*v)[1], (*v)[2], (*v)[3]);
  }

  void material(const XMLElement* m) {
    const auto c = color(m);
    if (const XMLElement* t = m->FirstChildElement("texture")) required(t, "filename");
    const char* name = m->Attribute("name");
    if (c && name && *name && !materials_.count(name)) materials_[name] = *c;
  }

  GeometryScan geometry(const XMLElement* g, bool visual) const {
    GeometryScan s;
    s.where = xml::at(file_, g);
    s.origin = origin(g);
    const XMLElement* geom = g->FirstChildElement("geometry");
    if (!geom) fail(g, "missing <geometry>; add one of <box>, <cylinder>, <sphere>, <mesh>");
    const XMLElement* shape = geom->FirstChildElement();
    if (!shape) fail(geom, "empty <geometry>; add one of <box>, <cylinder>, <sphere>, <mesh>");
    const std::string tag = shape->Name();
    if (tag == "box") {
      positiveLengths(shape, "size", 3);
    } else if (tag == "cylinder") {
      positiveLengths(shape, "radius", 1);
      positiveLengths(shape, "length", 1);
    } else if (tag == "sphere") {
      positiveLengths(shape, "radius", 1);
    } else if (tag == "mesh") {
      required(shape, "filename");
      // A negative scale mirrors the mesh (left/right parts share one file), so only zero
      // and absurd magnitudes are refused.
      if (const auto scale = numbers(shape, "scale", 3))
        for (double v : *scale)
          if (!(std::abs(v) >= 1e-9 && std::abs(v) <= 1e9))
            fail(shape, "attribute scale '" + std::string(shape->Attribute("scale")) +
                            "': " + xml::formatNumber(v) +
                            " is not a usable scale (its magnitude must be within 1e-9..1e9; "
                            "a negative scale mirrors the mesh)");
      s.meshWhere = xml::at(file_, shape);
    } else {
      fail(shape, "unknown geometry <" + tag + "> (expected box, cylinder, sphere, mesh)");
    }
    if (visual) {
      if (const XMLElement* m = g->FirstChildElement("material")) {
        s.rgba = color(m);
        if (!s.rgba) {
          const char* name = m->Attribute("name");
          if (name && materials_.count(name)) s.rgba = materials_.at(name);
        }
      }
    }
    return s;
  }

  LinkScan link(const XMLElement* e, const std::string& name) const {
    LinkScan s;
    s.name = name;
    s.where = xml::at(file_, e);
    if (const XMLElement* in = e->FirstChildElement("inertial")) {
      origin(in);
      if (const XMLElement* m = in->FirstChildElement("mass")) numbers(m, "value", 1, true);
      if (const XMLElement* i = in->FirstChildElement("inertia"))
        for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) numbers(i, a, 1);
    }
    for (const XMLElement* v = e->FirstChildElement("visual"); v;
         v = v->NextSiblingElement("visual"))
      s.visuals.push_back(geometry(v, true));
    for (const XMLElement* c = e->FirstChildElement("collision"); c;
         c = c->NextSiblingElement("collision"))
      s.collisions.push_back(geometry(c, false));
    return s;
  }

  JointScan joint(const XMLElement* e, const std::string& name, Scan& scan) const {
    JointScan s;
    s.name = name;
    s.where = xml::at(file_, e);
    const char* typeAttr = e->Attribute("type");
    if (!typeAttr)
      fail(e,
           "missing required attribute 'type' (revolute, continuous, prismatic, fixed, "
           "floating, planar)");
    const std::string type = typeAttr;
    const auto t = kJointTypes.find(type);
    if (t == kJointTypes.end())
      fail(e, "unknown joint type '" + type +
                  "' (expected revolute, continuous, prismatic, fixed, floating, planar)");
    for (const char* rel : {"parent", "child"}) {
      const XMLElement* r = e->FirstChildElement(rel);
      if (!r) fail(e, std::string("missing <") + rel + " link=\"...\"/>");
      (std::string_view(rel) == "parent" ? s.parent : s.child) = requiredName(r, "link");
    }
    s.origin = origin(e);
    if (const XMLElement* a = e->FirstChildElement("axis")) {
      const auto v = numbers(a, "xyz", 3, true);
      const bool moving = t->second != JointType::Fixed && t->second != JointType::Floating;
      if (moving && Vector3((*v)[0], (*v)[1], (*v)[2]).norm() < 1e-12)
        fail(a, "axis of a " + type + " joint is zero; give a non-zero direction");
    }
    const XMLElement* limit = e->FirstChildElement("limit");
    if (limit) {
      const auto lower = numbers(limit, "lower", 1), upper = numbers(limit, "upper", 1);
      if (lower && upper && (*lower)[0] > (*upper)[0])
        fail(limit, "lower limit " + xml::formatNumber((*lower)[0]) + " is above upper limit " +
                        xml::formatNumber((*upper)[0]) + "; swap them");
    }
    if (t->second == JointType::Revolute || t->second == JointType::Prismatic) {
      if (!limit)
        fail(e, "a " + type + " joint needs <limit lower=... upper=... effort=... velocity=...>" +
                    (t->second == JointType::Revolute ? " (or use type 'continuous')" : ""));
    }
    if (limit) {
      // urdfdom requires effort and velocity whenever <limit> is present. Zero is how many
      // real files say "not given" (ROS tools read it so); a negative or vanishing limit is
      // an error.
      const double effort = (*numbers(limit, "effort", 1, true))[0];
      const double velocity = (*numbers(limit, "velocity", 1, true))[0];
      if (effort < 0)
        fail(limit, "effort limit " + xml::formatNumber(effort) +
                        " is negative; give a positive limit (or 0 for none)");
      if (velocity < 0 || (velocity > 0 && velocity < kMinVelocityLimit))
        fail(limit,
             "velocity limit " + xml::formatNumber(velocity) + " is " +
                 (velocity < 0 ? "negative" : "below " + xml::formatNumber(kMinVelocityLimit)) +
                 "; give a positive limit in rad/s or m/s (or 0 for none)");
      if (velocity == 0 && t->second != JointType::Fixed) scan.unlimitedVelocity.push_back(name);
    }
    if (const XMLElement* m = e->FirstChildElement("mimic")) {
      const std::string mimicked = requiredName(m, "joint");
      if (t->second != JointType::Fixed) s.mimicked = mimicked;  // a fixed joint ignores it
      numbers(m, "multiplier", 1);
      numbers(m, "offset", 1);
    }
    if (const XMLElement* d = e->FirstChildElement("dynamics"))
      for (const char* a : {"damping", "friction"}) numbers(d, a, 1);
    if (const XMLElement* c = e->FirstChildElement("calibration"))
      for (const char* a : {"rising", "falling", "reference_position"}) numbers(c, a, 1);
    if (const XMLElement* c = e->FirstChildElement("safety_controller"))
      for (const char* a : {"soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"})
        numbers(c, a, 1);
    return s;
  }

  std::string file_;
  std::map<std::string, Eigen::Vector4d> materials_;
};

// ------------------------------------------------------------------------------------------
// urdfdom, with its console output captured for the message.

class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) lines.push_back(text);
  }
  std::vector<std::string> lines;
};

// urdfdom links hold their children by shared_ptr: destroying a long chain whose names sort
// against the tree order would recurse once per link. Unlinking every link first makes the
// destruction flat.
struct FlatDestruction {
  urdf::ModelInterfaceSharedPtr model;
  ~FlatDestruction() {
    if (!model) return;
    for (auto& [name, link] : model->links_) {
      link->child_links.clear();
      link->child_joints.clear();
    }
  }
};

urdf::ModelInterfaceSharedPtr parseWithUrdfdom(const std::string& text, std::string& log) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CaptureHandler capture;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (...) {
    console_bridge::useOutputHandler(previous);
    throw;
  }
  console_bridge::useOutputHandler(previous);
  for (const auto& l : capture.lines) log += (log.empty() ? "" : "; ") + l;
  return model;
}

Vector3 toEigen(const urdf::Vector3& v) {
  return Vector3(v.x, v.y, v.z);
}

}  // namespace

RobotDescription parseUrdfString(const std::string& text, const std::string& sourceName,
                                 const fs::path& baseDir, const ImportOptions& options) {
  tinyxml2::XMLDocument doc;
  xml::parseDocument(doc, text, sourceName);
  const XMLElement* root = doc.RootElement();
  if (!root)
    throw ImportError(SourceLocation{sourceName, 0, ""}, "empty document; expected <robot>");
  const Scan scan = Scanner(sourceName).run(root);

  std::string log;
  const FlatDestruction parsed{parseWithUrdfdom(text, log)};
  const urdf::ModelInterfaceSharedPtr& model = parsed.model;
  if (!model)
    throw ImportError(xml::at(sourceName, root),
                      "urdfdom rejected the robot: " + (log.empty() ? "no detail given" : log) +
                          "; check that every joint names existing parent/child links and "
                          "that the links form one tree");

  RobotDescription robot;
  robot.name = model->getName();
  robot.sourcePath = sourceName;
  robot.rootLink = model->getRoot() ? model->getRoot()->name : std::string();
  if (!scan.unlimitedVelocity.empty()) {
    std::string names;
    for (std::size_t k = 0; k < scan.unlimitedVelocity.size() && k < 5; ++k)
      names += (k ? ", " : "") + scan.unlimitedVelocity[k];
    if (scan.unlimitedVelocity.size() > 5) names += ", ...";
    robot.warnings.push_back(sourceName + ": " + std::to_string(scan.unlimitedVelocity.size()) +
                             " joint(s) give velocity=\"0\" (" + names +
                             "), read as no velocity limit");
  }

  const PackageResolver resolver(options.packageRoots, options.useRosPackagePath);
  MeshCache localCache;
  MeshCache& cache = options.meshCache ? *options.meshCache : localCache;
  // Embedded meshes used by several geometries are read once per parse.
  using EmbeddedKey = std::tuple<std::string, double, double, double>;
  std::map<EmbeddedKey, std::shared_ptr<const Mesh>> embedded;

  auto convertShape = [&](const urdf::GeometrySharedPtr& g, const GeometryScan& where,
                          bool collision) -> std::optional<Shape> {
    switch (g->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*g);
        Box box;
        box.size = toEigen(b.dim);
        return box;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(*g);
        Cylinder cyl;
        cyl.radius = c.radius;
        cyl.length = c.length;
        return cyl;
      }
      case urdf::Geometry::SPHERE: {
        Sphere s;
        s.radius = static_cast<const urdf::Sphere&>(*g).radius;
        return s;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(*g);
        MeshShape shape;
        shape.uri = m.filename;
        shape.scale = toEigen(m.scale);
        if (options.embeddedMeshes) {
          shape.resolvedPath = m.filename;
          if (!collision && !options.loadVisualMeshes) return shape;
          const auto it = options.embeddedMeshes->find(m.filename);
          if (it == options.embeddedMeshes->end()) {
            const std::string message = "mesh '" + m.filename +
                                        "' is not stored with the model; import the model "
                                        "again with its mesh files";
            if (collision) throw ImportError(where.meshWhere, message);
            robot.warnings.push_back(message + "; the visual is dropped");
            return std::nullopt;
          }
          const EmbeddedKey key{m.filename, shape.scale.x(), shape.scale.y(), shape.scale.z()};
          auto& slot = embedded[key];
          try {
            if (!slot)
              slot = loadMeshFromMemory(it->second, m.filename, shape.scale, options.mesh,
                                        where.meshWhere);
          } catch (const ImportError& e) {
            if (collision) throw;
            robot.warnings.push_back(e.what() + std::string("; the visual is dropped"));
            return std::nullopt;
          }
          shape.mesh = slot;
          return shape;
        }
        shape.resolvedPath = resolver.resolve(m.filename, baseDir, where.meshWhere).string();
        if (!collision && !options.loadVisualMeshes) return shape;
        try {
          shape.mesh = cache.load(shape.resolvedPath, shape.scale, options.mesh, where.meshWhere);
        } catch (const ImportError& e) {
          if (collision) throw;
          robot.warnings.push_back(e.what() + std::string("; the visual is dropped"));
          return std::nullopt;
        }
        return shape;
      }
    }
    throw ImportError(where.where, "unsupported geometry type");
  };

  for (const LinkScan& ls : scan.links) {
    const urdf::LinkConstSharedPtr l = model->getLink(ls.name);
    if (!l) throw ImportError(ls.where, "urdfdom lost link '" + ls.name + "'");
    LinkDescription link;
    link.name = ls.name;
    if (l->inertial) {
      link.mass = l->inertial->mass;
      const urdf::Vector3& c = l->inertial->origin.position;
      link.centerOfMass = Vector3(c.x, c.y, c.z);
    }
    auto convert = [&](const auto& array, const std::vector<GeometryScan>& scans, bool collision,
                       std::vector<GeometryDescription>& out) {
      if (array.size() != scans.size())
        throw ImportError(ls.where, "urdfdom read " + std::to_string(array.size()) +
                                        " geometries where the file has " +
                                        std::to_string(scans.size()));
      for (std::size_t k = 0; k < array.size(); ++k) {
        if (!array[k]->geometry) continue;
        auto shape = convertShape(array[k]->geometry, scans[k], collision);
        if (!shape) continue;
        GeometryDescription g;
        g.name = array[k]->name;
        g.origin = scans[k].origin;
        g.shape = std::move(*shape);
        g.rgba = scans[k].rgba;
        out.push_back(std::move(g));
      }
    };
    convert(l->visual_array, ls.visuals, false, link.visuals);
    convert(l->collision_array, ls.collisions, true, link.collisions);
    robot.links.push_back(std::move(link));
  }

  for (const JointScan& js : scan.joints) {
    const urdf::JointConstSharedPtr j = model->getJoint(js.name);
    if (!j) throw ImportError(js.where, "urdfdom lost joint '" + js.name + "'");
    JointDescription joint;
    joint.name = js.name;
    joint.parentLink = j->parent_link_name;
    joint.childLink = j->child_link_name;
    joint.origin = js.origin;
    joint.axis = toEigen(j->axis);
    switch (j->type) {
      case urdf::Joint::REVOLUTE:
        joint.type = JointType::Revolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = JointType::Continuous;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = JointType::Prismatic;
        break;
      case urdf::Joint::FLOATING:
        joint.type = JointType::Floating;
        break;
      case urdf::Joint::PLANAR:
        joint.type = JointType::Planar;
        break;
      case urdf::Joint::FIXED:
        joint.type = JointType::Fixed;
        break;
      default:
        throw ImportError(js.where, "unknown joint type");
    }
    if (j->limits) {
      if (joint.type == JointType::Revolute || joint.type == JointType::Prismatic) {
        joint.limits.lower = {j->limits->lower};
        joint.limits.upper = {j->limits->upper};
        if (j->limits->lower > j->limits->upper)
          throw ImportError(js.where, "lower limit " + std::to_string(j->limits->lower) +
                                          " is above upper limit " +
                                          std::to_string(j->limits->upper) + "; swap them");
      }
      if (joint.type != JointType::Fixed) {
        joint.limits.velocity = j->limits->velocity;
        joint.limits.effort = j->limits->effort;
      }
    }
    if (j->mimic && joint.type != JointType::Fixed) {
      MimicDescription mimic;
      mimic.joint = j->mimic->joint_name;
      mimic.multiplier = j->mimic->multiplier;
      mimic.offset = j->mimic->offset;
      joint.mimic = mimic;
    }
    robot.joints.push_back(std::move(joint));
  }
  return robot;
}

RobotDescription loadUrdfFile(const fs::path& file, const ImportOptions& options) {
  const std::string text = readInputFile(file, "URDF");
  std::error_code ec;
  const fs::path dir = fs::absolute(file, ec).parent_path();
  return parseUrdfString(text, file.string(), dir, options);
}

}  // namespace afford
