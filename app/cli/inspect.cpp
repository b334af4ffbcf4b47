// `afford inspect`: import a cell (a built-in example, or one URDF/SRDF) and print its
// kinematic model, annotations and collision summary, as text or JSON.
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "afford/cell/examples.hpp"
#include "afford/collision/allowed_collision_sampling.hpp"
#include "afford/collision/collision.hpp"
#include "afford/io/import.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/builder.hpp"
#include "afford/model/configuration.hpp"
#include "afford/model/finger_joints.hpp"
#include "afford/model/kinematics.hpp"
#include "commands.hpp"

namespace afford::cli {
namespace {

struct InspectOptions {
  std::string example;
  std::string urdf;
  std::string srdf;
  std::string root = "fixed";
  std::string kind = "robot";
  std::vector<std::string> packagePaths;
  int acmSamples = 2000;
  int validationSamples = 1000;
  std::uint64_t seed = 1;
  bool json = false;
};

InspectOptions inspectOptions;

JointType parseRoot(const std::string& s) {
  if (s == "fixed") return JointType::Fixed;
  if (s == "planar") return JointType::Planar;
  if (s == "floating") return JointType::Floating;
  throw std::invalid_argument("--root '" + s + "': expected fixed, planar or floating");
}

PartKind parseKind(const std::string& s) {
  if (s == "robot") return PartKind::Robot;
  if (s == "object") return PartKind::Object;
  if (s == "environment") return PartKind::Environment;
  throw std::invalid_argument("--kind '" + s + "': expected robot, object or environment");
}

std::string number(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os << std::setprecision(4) << x;
  return os.str();
}

std::string maskString(const DofMask& m) {
  std::string s;
  const char* names[] = {"x", "y", "z", "rx", "ry", "rz"};
  for (int i = 0; i < 6; ++i)
    if (m[i]) s += (s.empty() ? "" : " ") + std::string(names[i]);
  return s.empty() ? "none" : s;
}

const char* shapeName(const Shape& s) {
  return std::visit(
      [](const auto& v) -> const char* {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, Box>) return "box";
        if constexpr (std::is_same_v<T, Cylinder>) return "cylinder";
        if constexpr (std::is_same_v<T, Sphere>) return "sphere";
        return "mesh";
      },
      s);
}

// Loads the cell the options name.
Cell loadCell(const InspectOptions& o, std::string& title) {
  ImportOptions io;
  for (const auto& p : o.packagePaths) io.packageRoots.emplace_back(p);
  if (!o.example.empty()) {
    const CellDescription d = exampleCell(o.example);
    title = "example '" + d.name + "': " + d.summary;
    return buildCell(d, io);
  }
  if (o.urdf.empty()) throw std::invalid_argument("give a URDF file or --example NAME");
  const std::optional<std::filesystem::path> srdf =
      o.srdf.empty() ? std::nullopt : std::optional<std::filesystem::path>(o.srdf);
  PartDescription part = loadPart(o.urdf, srdf, io);
  PartOptions po;
  po.rootJoint = parseRoot(o.root);
  po.kind = parseKind(o.kind);
  if (po.kind == PartKind::Robot) completeFingerJoints(part.robot, part.semantics);
  ModelBuilder b;
  const std::string prefix = part.robot.name.empty() ? "model" : part.robot.name;
  b.add(prefix, part.robot, srdf ? &part.semantics : nullptr, po);
  Cell cell;
  cell.model = b.build();
  cell.initialConfiguration = cell.model->neutralConfiguration();
  title = "model '" + prefix + "' from " + o.urdf;
  return cell;
}

int runInspect(const InspectOptions& o) {
  std::string title;
  const Cell cell = loadCell(o, title);
  const Model& model = *cell.model;
  nlohmann::json j;
  j["title"] = title;
  j["nq"] = model.nq;
  j["nv"] = model.nv;

  for (const Part& p : model.parts) {
    j["parts"].push_back({{"prefix", p.prefix},
                          {"kind", toString(p.kind)},
                          {"root", toString(p.rootJoint)},
                          {"joints", p.joints.size()},
                          {"bodies", p.bodies.size()},
                          {"source", p.sourcePath}});
  }
  for (std::size_t k = 1; k < model.joints.size(); ++k) {
    const Joint& jt = model.joints[k];
    nlohmann::json e{{"name", jt.name}, {"type", toString(jt.type)}, {"nq", jt.nq}, {"nv", jt.nv}};
    if (jt.mimicMaster >= 0) e["mimics"] = model.joints[jt.mimicMaster].name;
    if (jt.nq > 0 && (jt.type == JointType::Revolute || jt.type == JointType::Prismatic)) {
      e["lower"] = model.lowerPositionLimit[jt.idxQ];
      e["upper"] = model.upperPositionLimit[jt.idxQ];
    }
    if (jt.nv > 0 && std::isfinite(model.velocityLimit[jt.idxV]))
      e["velocity"] = model.velocityLimit[jt.idxV];
    j["joints"].push_back(e);
  }
  // Links (body frames): what a gripper, handle or contact is put on; where each is at the
  // initial configuration, and what it draws and collides with.
  {
    Data at(model);
    framesForwardKinematics(model, at, cell.initialConfiguration);
    std::map<FrameIndex, std::pair<int, int>> geometries;  // visual, collision
    for (const auto& g : model.visualGeometries) ++geometries[g.body].first;
    for (const auto& g : model.collisionGeometries) ++geometries[g.body].second;
    for (std::size_t f = 0; f < model.frames.size(); ++f) {
      const Frame& frame = model.frames[f];
      if (frame.type != FrameType::Body || frame.part < 0) continue;
      const Vector3& p = at.oMf[f].t;
      const auto counts = geometries[FrameIndex(f)];
      j["links"].push_back({{"name", frame.name},
                            {"parent_joint", model.joints[std::size_t(frame.parentJoint)].name},
                            {"visuals", counts.first},
                            {"collisions", counts.second},
                            {"position", {p.x(), p.y(), p.z()}}});
    }
  }
  for (const auto& g : model.grippers) {
    nlohmann::json fingers = nlohmann::json::array();
    for (const FingerJoint& f : g.fingers)
      fingers.push_back({{"joint", f.joint}, {"open", f.open}, {"closed", f.closed}});
    j["grippers"].push_back(
        {{"name", g.name}, {"link", g.link}, {"clearance", g.clearance}, {"fingers", fingers}});
  }
  // SRDF group_states: what `afford edit FILE set-state` and the studio's Task panel offer.
  for (const GroupStateDescription& s : model.groupStates) {
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [joint, v] : s.jointValues) values[joint] = v;
    j["named_configurations"].push_back({{"name", s.name}, {"group", s.group}, {"joints", values}});
  }
  for (const auto& h : model.handles)
    j["handles"].push_back({{"name", h.name},
                            {"link", h.link},
                            {"clearance", h.clearance},
                            {"mask", maskString(h.mask)}});
  for (const auto& c : model.contacts)
    j["contacts"].push_back({{"name", c.name}, {"link", c.link}, {"polygons", c.polygons.size()}});

  // Collision: geometry, filtering, a sampled allowed-collision matrix, validation.
  std::map<std::string, int> shapes;
  for (const auto& g : model.collisionGeometries) ++shapes[shapeName(g.shape)];
  const auto unfiltered = std::make_shared<CollisionModel>(cell.model);
  std::map<std::string, int> filters;
  const int ng = unfiltered->numGeometries();
  for (int a = 0; a < ng; ++a)
    for (int b = a + 1; b < ng; ++b) ++filters[toString(unfiltered->filter(a, b))];
  AcmOptions acmOptions;
  acmOptions.samples = o.acmSamples;
  acmOptions.seed = o.seed;
  acmOptions.start = cell.initialConfiguration;
  std::optional<AllowedCollisionMatrix> acm;
  std::string acmSkipped;
  try {
    acm = computeAllowedCollisionMatrix(model, *unfiltered, acmOptions);
  } catch (const std::invalid_argument& e) {
    // A free object without root bounds cannot be sampled; say so and go on without an ACM.
    acmSkipped = e.what();
  }
  CollisionOptions co;
  co.acm = acm;
  const CollisionModel cmodel(cell.model, co);
  CollisionData cdata(cmodel);
  Data data(model);
  CollisionResult result;
  // Every colliding pair of the initial configuration, with depths: objects standing on a
  // support touch it (depth ~ 0), which is a resting contact, not a collision to fix.
  CollisionRequest allPairs;
  allPairs.stopAtFirstCollision = false;
  allPairs.enableContact = true;
  checkCollision(cmodel, cdata, model, data, cell.initialConfiguration, allPairs, result);
  constexpr double kRestingDepth = 1e-6;
  nlohmann::json initialCollisions = nlohmann::json::array(),
                 restingContacts = nlohmann::json::array();
  for (const auto& c : result.contacts) {
    const bool resting =
        !c.withinMarginOnly && c.penetrationDepth <= kRestingDepth &&
        (c.type == PairType::ObjectEnvironment || c.type == PairType::ObjectObject);
    nlohmann::json e{{"body1", c.bodyName1}, {"body2", c.bodyName2}, {"depth", c.penetrationDepth}};
    (resting ? restingContacts : initialCollisions).push_back(e);
  }
  nlohmann::json col;
  col["geometries"] = ng;
  col["shapes"] = shapes;
  col["geometry_pairs"] = ng * (ng - 1) / 2;
  col["filtered"] = filters;
  col["active_pairs_without_acm"] = unfiltered->activePairs().size();
  col["active_pairs"] = cmodel.activePairs().size();
  if (acm) {
    nlohmann::json verdicts;
    for (AcmVerdict v : {AcmVerdict::Adjacent, AcmVerdict::AlwaysColliding,
                         AcmVerdict::NeverColliding, AcmVerdict::User, AcmVerdict::Default})
      verdicts[toString(v)] = acm->count(v);
    col["acm"] = {{"samples", o.acmSamples}, {"seed", o.seed}, {"verdicts", verdicts}};
  } else {
    col["acm"] = {{"skipped", acmSkipped}};
  }
  col["initial"] = {{"collision", !initialCollisions.empty()},
                    {"collisions", initialCollisions},
                    {"resting_contacts", restingContacts}};
  if (acm) {
    std::mt19937_64 rng(o.seed);
    int free = 0;
    for (int i = 0; i < o.validationSamples; ++i) {
      if (!checkCollision(cmodel, cdata, model, data, randomConfiguration(model, rng),
                          CollisionRequest(), result))
        ++free;
    }
    col["random"] = {{"samples", o.validationSamples}, {"collision_free", free}};
  }
  j["collision"] = col;
  j["warnings"] = model.warnings;

  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << title << "\n\n";
  std::cout << "Parts\n";
  for (const auto& p : j["parts"])
    std::cout << "  " << std::left << std::setw(14) << p["prefix"].get<std::string>()
              << std::setw(12) << p["kind"].get<std::string>() << "root " << std::setw(9)
              << p["root"].get<std::string>() << "joints " << std::setw(4) << p["joints"].get<int>()
              << "bodies " << std::setw(4) << p["bodies"].get<int>()
              << p["source"].get<std::string>() << "\n";
  std::cout << "\nConfiguration space: nq = " << model.nq << ", nv = " << model.nv << "\n";
  std::cout << "Joints\n";
  for (const auto& e : j["joints"]) {
    std::cout << "  " << std::left << std::setw(34) << e["name"].get<std::string>() << std::setw(11)
              << e["type"].get<std::string>() << "nq " << e["nq"].get<int>() << " nv "
              << e["nv"].get<int>();
    if (e.contains("lower"))
      std::cout << "  [" << number(e["lower"]) << ", " << number(e["upper"]) << "]";
    if (e.contains("velocity")) std::cout << "  vmax " << number(e["velocity"]);
    if (e.contains("mimics")) std::cout << "  mimics " << e["mimics"].get<std::string>();
    std::cout << "\n";
  }
  std::cout << "\nLinks (position at the initial configuration, m)\n";
  for (const auto& e : j.value("links", nlohmann::json::array())) {
    const auto& p = e["position"];
    std::cout << "  " << std::left << std::setw(34) << e["name"].get<std::string>() << "on "
              << std::setw(34) << e["parent_joint"].get<std::string>() << std::right << "("
              << number(p[0]) << ", " << number(p[1]) << ", " << number(p[2]) << ")  "
              << e["visuals"].get<int>() << " visual, " << e["collisions"].get<int>()
              << " collision\n";
  }
  std::cout << "\nAnnotations\n";
  for (const auto& g : j.value("grippers", nlohmann::json::array())) {
    std::cout << "  gripper  " << g["name"].get<std::string>() << " on "
              << g["link"].get<std::string>() << ", clearance " << number(g["clearance"]);
    for (const auto& f : g["fingers"])
      std::cout << ", finger " << f["joint"].get<std::string>() << " open " << number(f["open"])
                << " closed " << number(f["closed"]);
    std::cout << "\n";
  }
  for (const auto& h : j.value("handles", nlohmann::json::array()))
    std::cout << "  handle   " << h["name"].get<std::string>() << " on "
              << h["link"].get<std::string>() << ", clearance " << number(h["clearance"])
              << ", constrains " << h["mask"].get<std::string>() << "\n";
  for (const auto& c : j.value("contacts", nlohmann::json::array()))
    std::cout << "  contact  " << c["name"].get<std::string>() << " on "
              << c["link"].get<std::string>() << ", " << c["polygons"].get<int>()
              << " polygon(s)\n";
  if (j.contains("named_configurations")) {
    std::cout << "\nNamed configurations (SRDF group_state; afford edit FILE set-state)\n";
    for (const auto& n : j["named_configurations"])
      std::cout << "  " << std::left << std::setw(24) << n["name"].get<std::string>() << std::right
                << "group " << n["group"].get<std::string>() << ", " << n["joints"].size()
                << " joint(s)\n";
  }
  std::cout << "\nCollision\n  " << ng << " geometries (";
  bool first = true;
  for (const auto& [k, v] : shapes)
    std::cout << (first ? "" : ", ") << v << " " << k, first = false;
  std::cout << "), " << col["geometry_pairs"].get<int>() << " geometry pairs\n  filtered:";
  for (const auto& [k, v] : filters)
    if (k != toString(PairFilter::None)) std::cout << " " << k << " " << v;
  std::cout << "\n";
  if (acm) {
    std::cout << "  allowed-collision matrix from " << o.acmSamples << " samples (seed " << o.seed
              << "):";
    for (const auto& [k, v] : col["acm"]["verdicts"].items()) std::cout << " " << k << " " << v;
    std::cout << "\n";
  } else {
    std::cout << "  allowed-collision matrix not computed: " << acmSkipped << "\n";
  }
  std::cout << "  active pairs: " << cmodel.activePairs().size()
            << " (without the matrix: " << unfiltered->activePairs().size() << ")\n";
  auto pairList = [](const nlohmann::json& pairs) {
    std::string out;
    for (const auto& p : pairs)
      out += (out.empty() ? "" : ", ") + p["body1"].get<std::string>() + " / " +
             p["body2"].get<std::string>();
    return out;
  };
  if (!initialCollisions.empty())
    std::cout << "  initial configuration: IN COLLISION (" << pairList(initialCollisions) << ")\n";
  else
    std::cout << "  initial configuration: collision-free\n";
  if (!restingContacts.empty())
    std::cout << "  resting contacts (objects touching their support): "
              << pairList(restingContacts) << "\n";
  if (col.contains("random"))
    std::cout << "  random configurations: " << col["random"]["collision_free"].get<int>() << " of "
              << o.validationSamples << " collision-free\n";
  if (!model.warnings.empty()) {
    std::cout << "\nWarnings\n";
    for (const auto& w : model.warnings) std::cout << "  " << w << "\n";
  }
  return 0;
}

}  // namespace

void addInspectCommand(CLI::App& app) {
  auto* c = app.add_subcommand(
      "inspect", "Import a cell and print its kinematic model, annotations and collision summary");
  c->add_option("urdf", inspectOptions.urdf, "URDF file of one model (instead of --example)");
  c->add_option("--example", inspectOptions.example,
                "A built-in example cell (see 'example --list')");
  c->add_option("--srdf", inspectOptions.srdf, "SRDF file with semantics and annotations");
  c->add_option("--root", inspectOptions.root,
                "Root joint of the URDF model: fixed, planar, floating")
      ->capture_default_str();
  c->add_option("--kind", inspectOptions.kind, "robot, object or environment")
      ->capture_default_str();
  c->add_option("--package-path", inspectOptions.packagePaths,
                "Folder holding ROS-style packages for package:// URIs (repeatable)");
  c->add_option("--acm-samples", inspectOptions.acmSamples,
                "Random configurations sampled for the allowed-collision matrix")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--samples", inspectOptions.validationSamples,
                "Random configurations validated for the summary")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--seed", inspectOptions.seed, "Random seed")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_flag("--json", inspectOptions.json, "Print JSON instead of text");
  c->get_option("urdf")->excludes("--example");
  registerCommand(c, [] { return runInspect(inspectOptions); });
}

}  // namespace afford::cli
