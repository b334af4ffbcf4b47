#include "afford/io/urdf.hpp"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <console_bridge/console.h>

#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <tuple>

#include "afford/io/package_resolver.hpp"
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
};
struct Scan {
  std::vector<LinkScan> links;
  std::vector<JointScan> joints;
};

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
    required(robot, "name");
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
        const std::string name = required(e, "name");
        if (auto [it, fresh] = linkLines.emplace(name, e->GetLineNum()); !fresh)
          fail(e, "duplicate link name '" + name + "' (first defined at line " +
                      std::to_string(it->second) + "); give every link a unique name");
        scan.links.push_back(link(e, name));
      } else if (tag == "joint") {
        const std::string name = required(e, "name");
        if (auto [it, fresh] = jointLines.emplace(name, e->GetLineNum()); !fresh)
          fail(e, "duplicate joint name '" + name + "' (first defined at line " +
                      std::to_string(it->second) + "); give every joint a unique name");
        scan.joints.push_back(joint(e, name));
      }
    }
    if (scan.links.empty()) fail(robot, "no <link> element; a URDF needs at least one link");
    return scan;
  }

 private:
  [[noreturn]] void fail(const XMLElement* e, const std::string& message) const {
    throw ImportError(xml::at(file_, e), message);
  }

  std::string required(const XMLElement* e, const char* attr) const {
    return xml::requiredAttribute(file_, e, attr);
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
      numbers(shape, "size", 3, true);
    } else if (tag == "cylinder") {
      numbers(shape, "radius", 1, true);
      numbers(shape, "length", 1, true);
    } else if (tag == "sphere") {
      numbers(shape, "radius", 1, true);
    } else if (tag == "mesh") {
      required(shape, "filename");
      numbers(shape, "scale", 3);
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

  JointScan joint(const XMLElement* e, const std::string& name) const {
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
      required(r, "link");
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
      for (const char* a : {"lower", "upper"}) numbers(limit, a, 1);
    }
    if (t->second == JointType::Revolute || t->second == JointType::Prismatic) {
      if (!limit)
        fail(e, "a " + type + " joint needs <limit lower=... upper=... effort=... velocity=...>" +
                    (t->second == JointType::Revolute ? " (or use type 'continuous')" : ""));
    }
    if (limit) {
      // urdfdom requires effort and velocity whenever <limit> is present.
      numbers(limit, "effort", 1, true);
      numbers(limit, "velocity", 1, true);
    }
    if (const XMLElement* m = e->FirstChildElement("mimic")) {
      required(m, "joint");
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
  const urdf::ModelInterfaceSharedPtr model = parseWithUrdfdom(text, log);
  if (!model)
    throw ImportError(xml::at(sourceName, root),
                      "urdfdom rejected the robot: " + (log.empty() ? "no detail given" : log) +
                          "; check that every joint names existing parent/child links and "
                          "that the links form one tree");

  RobotDescription robot;
  robot.name = model->getName();
  robot.sourcePath = sourceName;
  robot.rootLink = model->getRoot() ? model->getRoot()->name : std::string();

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
    if (l->inertial) link.mass = l->inertial->mass;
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
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw ImportError(SourceLocation{file.string(), 0, ""},
                      "cannot open the URDF file; check that it exists and is readable");
  std::ostringstream ss;
  ss << in.rdbuf();
  std::error_code ec;
  const fs::path dir = fs::absolute(file, ec).parent_path();
  return parseUrdfString(ss.str(), file.string(), dir, options);
}

}  // namespace afford
