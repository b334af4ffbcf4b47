// `afford edit FILE COMMAND [ARGS]`: the editor's commands for scripting. Every invocation
// opens the project, applies one command through afford::editor::Project and stores cell,
// settings and command log in one transaction (ProjectDatabase::saveProject), so a failing
// command leaves the file as it was. Undo and redo work across invocations through the stored
// command log (docs/editing.md).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "afford/editor/commands.hpp"
#include "afford/editor/geometry.hpp"
#include "afford/editor/import.hpp"
#include "afford/editor/project.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "edit_commands.hpp"

namespace afford::cli {
namespace {

namespace ed = afford::editor;

struct EditOptions {
  std::string file;
  bool force = false;
  std::string prefix, name, link, path, srdf, other, support, contact, text;
  std::vector<double> xyz, rpy, lower, upper, values, points, approach, mask;
  double clearance = 0.0, x = 0.0, y = 0.0, yaw = 0.0, weight = 0.0;
  int geometry = 0, face = 0, attempts = 100, at = -1;
  std::uint64_t seed = 1;
  bool goal = false, clear = false, json = false;
  std::vector<std::string> touching;
  std::vector<std::string> fingers;  // --finger JOINT OPEN CLOSED, repeated
  bool noFingers = false;
  std::string role = "initial";  // set-state --as
  std::vector<std::string> packagePaths;
  // set-planner: only the given fields change.
  std::optional<std::string> planner, optimizer;
  std::optional<std::vector<std::string>> plannerParameters, optimizerParameters;
  std::optional<std::uint64_t> settingsSeed;
  std::optional<double> timeLimit;
  std::optional<std::int64_t> maxIterations;
  std::optional<int> threads;
  double maxOpening = 0.1, depth = 0.035;
  // task model
  std::vector<std::string> grasps, states;
  std::optional<double> tolerance, errorThreshold;
  std::optional<int> projectionIterations;
  // balance
  std::string leftFoot, rightFoot, comMask = "xyz";
  std::vector<std::string> comOf;
} o;

/// "gripper=handle" pairs of set-grasps and set-state-rule (where the handle may be empty:
/// "holds nothing").
std::vector<HeldHandle> graspPairs(const std::vector<std::string>& pairs, bool emptyHandles) {
  std::vector<HeldHandle> out;
  for (const std::string& p : pairs) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || (!emptyHandles && (eq == 0 || eq + 1 == p.size())))
      throw std::invalid_argument("grasp '" + p +
                                  "': write GRIPPER=HANDLE, e.g. arm/gripper=box/top");
    out.push_back({p.substr(0, eq), p.substr(eq + 1)});
  }
  return out;
}

SE3 poseOf(const std::vector<double>& xyz, const std::vector<double>& rpy) {
  const Vector3 t = xyz.empty() ? Vector3::Zero() : Vector3(xyz[0], xyz[1], xyz[2]);
  const Vector3 r = rpy.empty() ? Vector3::Zero() : Vector3(rpy[0], rpy[1], rpy[2]);
  return SE3::fromRpy(t, r);
}

Vector3 vectorOr(const std::vector<double>& v, double fallback) {
  return v.empty() ? Vector3::Constant(fallback) : Vector3(v[0], v[1], v[2]);
}

ed::JointRole role() {
  return o.goal ? ed::JointRole::Goal : ed::JointRole::Initial;
}

ImportOptions importOptions() {
  ImportOptions options;
  for (const auto& p : o.packagePaths) options.packageRoots.emplace_back(p);
  return options;
}

/// Loads the project, runs `edit` on it and stores the result, all in one write transaction:
/// another `afford edit` of the same file waits for it (up to the busy timeout) and then reads
/// what this one wrote, so no edit is lost.
int withProject(const std::function<void(ed::Project&)>& edit) {
  auto db = storage::ProjectDatabase::open(o.file);
  db.writeLocked([&] {
    ed::Project project = ed::Project::load(db);
    edit(project);
    project.save(db);
  });
  return 0;
}

int applyOne(const std::function<ed::CommandPtr(const ed::Project&)>& make) {
  return withProject([&](ed::Project& project) {
    ed::CommandPtr command = make(project);
    const std::string what = command->description();
    project.execute(std::move(command));
    std::cout << what << " (" << project.commandLog().size() << " log entries)\n";
  });
}

const CellPart& partOf(const ed::Project& project, const std::string& prefix) {
  for (const CellPart& p : project.cell().parts)
    if (p.prefix == prefix) return p;
  throw std::invalid_argument("project '" + o.file + "' has no part '" + prefix + "'");
}

/// The --finger triples (JOINT OPEN CLOSED).
std::vector<FingerJoint> fingersOf(const std::vector<std::string>& words) {
  std::vector<FingerJoint> out;
  for (std::size_t k = 0; k + 2 < words.size(); k += 3) {
    FingerJoint f{words[k], 0.0, 0.0};
    using Field = std::pair<const std::string*, double*>;
    for (auto [text, value] : {Field{&words[k + 1], &f.open}, Field{&words[k + 2], &f.closed}}) {
      std::size_t used = 0;
      try {
        *value = std::stod(*text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != text->size() || !std::isfinite(*value))
        throw std::invalid_argument("--finger " + words[k] + ": '" + *text +
                                    "' is not a number; write --finger JOINT OPEN CLOSED");
    }
    out.push_back(std::move(f));
  }
  return out;
}

void fingerOptions(CLI::App* app) {
  app->add_option("--finger", o.fingers,
                  "Finger joint with its open and closed values: JOINT OPEN CLOSED (repeatable)")
      ->expected(3)
      ->take_all();
}

std::string shortJson(const nlohmann::json& j) {
  std::string text = j.dump();
  return text.size() > 110 ? text.substr(0, 107) + "..." : text;
}

int printLog() {
  storage::OpenOptions readOnly;
  readOnly.readOnly = true;
  const auto db = storage::ProjectDatabase::open(o.file, readOnly);
  ed::Project::load(db);  // refuses a damaged log, naming the entry
  const auto log = db.loadCommandLog();
  if (o.json) {
    // Meshes inline: the printed log replays in any project (`afford edit OTHER replay`).
    const ed::MeshStore meshes = db.loadCommandLogMeshes();
    nlohmann::json out = nlohmann::json::array();
    for (const auto& e : log) {
      nlohmann::json entry = nlohmann::json::parse(e.command);
      ed::inlineMeshes(entry, meshes);
      out.push_back({{"entry", std::move(entry)}, {"undone", e.undone}});
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  for (std::size_t k = 0; k < log.size(); ++k) {
    const auto entry = nlohmann::json::parse(log[k].command);
    std::cout << std::setw(3) << k << (log[k].undone ? "  undone  " : "          ")
              << entry.value("command", "?") << "  "
              << (entry.at("command") == "base"
                      ? std::string("(the project before the log)")
                      : shortJson(entry.value("parameters", nlohmann::json())))
              << "\n";
  }
  return 0;
}

constexpr auto sub = &editSubcommand;

void poseOptions(CLI::App* c) {
  c->add_option("--xyz", o.xyz, "Translation X Y Z (m)")->expected(3);
  c->add_option("--rpy", o.rpy, "Roll pitch yaw (rad)")->expected(3);
}

}  // namespace

void addEditCommand(CLI::App& app) {
  CLI::App* edit = app.add_subcommand(
      "edit", "Edit a project file, one command per invocation (docs/editing.md)");
  edit->add_option("file", o.file, "Project file (.afford)")->required();
  edit->require_subcommand(1);

  auto* n = sub(edit, "new", "Create an empty project file", [] {
    writeProject(CellDescription(), SolveSettings(), o.file, o.force);
    std::cout << "created " << o.file << ": an empty project\n";
    return 0;
  });
  n->add_flag("--force", o.force, "Overwrite an existing file");

  for (const auto* kind : {"robot", "environment"}) {
    const bool robot = std::string(kind) == "robot";
    auto* c =
        sub(edit, robot ? "import-robot" : "import-environment",
            robot ? "Import a robot (URDF, SRDF, meshes embedded)"
                  : "Import fixed environment bodies (URDF, SRDF)",
            [robot] {
              return applyOne([robot](const ed::Project&) {
                const SE3 pose = poseOf(o.xyz, o.rpy);
                return ed::importPart(
                    robot ? ed::robotPart(o.prefix, o.path, o.srdf, pose, importOptions())
                          : ed::environmentPart(o.prefix, o.path, o.srdf, pose, importOptions()));
              });
            });
    c->add_option("prefix", o.prefix, "Prefix of its names")->required();
    c->add_option("urdf", o.path, "URDF file")->required()->check(CLI::ExistingFile);
    c->add_option("--srdf", o.srdf, "SRDF file")->check(CLI::ExistingFile);
    c->add_option("--package-path", o.packagePaths,
                  "Folder holding ROS packages for package:// mesh paths (repeatable)");
    poseOptions(c);
  }
  auto* io =
      sub(edit, "import-object",
          "Import a free-flying object: a URDF (with --srdf) or a bare mesh file", [] {
            return applyOne([](const ed::Project&) {
              const Vector3 lower = vectorOr(o.lower, -INFINITY);
              const Vector3 upper = vectorOr(o.upper, INFINITY);
              const bool urdf = std::filesystem::path(o.path).extension() == ".urdf";
              return ed::importPart(
                  urdf ? ed::objectPart(o.prefix, o.path, o.srdf, lower, upper, importOptions())
                       : ed::meshObjectPart(o.prefix, o.path, lower, upper));
            });
          });
  io->add_option("prefix", o.prefix, "Prefix of its names")->required();
  io->add_option("file", o.path, "URDF or mesh file (STL, DAE, OBJ, PLY, glTF)")
      ->required()
      ->check(CLI::ExistingFile);
  io->add_option("--srdf", o.srdf, "SRDF file (URDF objects)")->check(CLI::ExistingFile);
  io->add_option("--package-path", o.packagePaths,
                 "Folder holding ROS packages for package:// mesh paths (repeatable)");
  io->add_option("--lower", o.lower, "Lower translation bounds X Y Z")->expected(3);
  io->add_option("--upper", o.upper, "Upper translation bounds X Y Z")->expected(3);

  sub(edit, "remove", "Remove a part",
      [] { return applyOne([](const ed::Project&) { return ed::removePart(o.prefix); }); })
      ->add_option("prefix", o.prefix)
      ->required();
  auto* rn = sub(edit, "rename", "Rename a part's prefix (task names follow)", [] {
    return applyOne([](const ed::Project&) { return ed::renamePart(o.prefix, o.other); });
  });
  rn->add_option("from", o.prefix)->required();
  rn->add_option("to", o.other)->required();
  auto* sp = sub(edit, "set-pose", "Set a part's base pose in the cell", [] {
    return applyOne(
        [](const ed::Project&) { return ed::setBasePose(o.prefix, poseOf(o.xyz, o.rpy)); });
  });
  sp->add_option("prefix", o.prefix)->required();
  poseOptions(sp);
  auto* si = sub(edit, "set-info", "Set the cell's name and summary", [] {
    return applyOne([](const ed::Project&) { return ed::setCellInfo(o.name, o.text); });
  });
  si->add_option("name", o.name)->required();
  si->add_option("--summary", o.text);

  auto* ag = sub(edit, "add-gripper", "Add a gripper frame on a link (x: approach)", [] {
    return applyOne([](const ed::Project& project) {
      GripperAnnotation g;
      g.name = o.name;
      g.link = o.link;
      g.position = poseOf(o.xyz, o.rpy);
      g.clearance = o.clearance;
      g.disabledCollisionLinks = o.touching;
      g.fingers = o.fingers.empty() && !o.noFingers
                      ? ed::suggestFingers(partOf(project, o.prefix), o.link)
                      : fingersOf(o.fingers);
      return ed::addGripper(o.prefix, g);
    });
  });
  ag->add_option("prefix", o.prefix)->required();
  ag->add_option("name", o.name)->required();
  ag->add_option("link", o.link)->required();
  poseOptions(ag);
  ag->add_option("--clearance", o.clearance);
  ag->add_option("--touch", o.touching, "Links allowed to touch the held object");
  fingerOptions(ag);
  ag->add_flag("--no-fingers", o.noFingers,
               "No finger joints (without --finger they come from the SRDF and the URDF)");

  auto* sf = sub(edit, "set-fingers", "Set a gripper's finger joints with open/closed values", [] {
    return applyOne([](const ed::Project& project) {
      const PartAnnotations annotations = annotationsOf(partOf(project, o.prefix));
      for (GripperAnnotation g : annotations.grippers)
        if (g.name == o.name) {
          g.fingers = fingersOf(o.fingers);
          return ed::editGripper(o.prefix, o.name, std::move(g));
        }
      std::string names;
      for (const GripperAnnotation& g : annotations.grippers)
        names += (names.empty() ? "" : ", ") + g.name;
      throw std::invalid_argument("part '" + o.prefix + "' has no gripper '" + o.name +
                                  "' (its grippers: " + (names.empty() ? "none" : names) + ")");
    });
  });
  sf->add_option("prefix", o.prefix)->required();
  sf->add_option("gripper", o.name, "The gripper's name in its part")->required();
  fingerOptions(sf);

  auto* ah = sub(edit, "add-handle", "Add a handle frame on a link", [] {
    return applyOne([](const ed::Project&) {
      HandleAnnotation h;
      h.name = o.name;
      h.link = o.link;
      h.position = poseOf(o.xyz, o.rpy);
      h.clearance = o.clearance;
      for (std::size_t k = 0; k < o.mask.size(); ++k) h.mask[k] = o.mask[k] != 0.0;
      if (!o.approach.empty()) h.approachingDirection = vectorOr(o.approach, 0);
      return ed::addHandle(o.prefix, h);
    });
  });
  ah->add_option("prefix", o.prefix)->required();
  ah->add_option("name", o.name)->required();
  ah->add_option("link", o.link)->required();
  poseOptions(ah);
  ah->add_option("--clearance", o.clearance);
  ah->add_option("--mask", o.mask, "Six 0/1: constrained x y z rx ry rz (default all 1)")
      ->expected(6);
  ah->add_option("--approach", o.approach, "Approach direction X Y Z in the handle frame")
      ->expected(3);

  auto* wp =
      sub(edit, "set-world-pose",
          "Put a gripper's or handle's frame at a pose in the world (at the initial "
          "configuration), as a gizmo drag in the studio does",
          [] {
            return applyOne([](const ed::Project&) {
              return ed::setAnnotationWorldPose(o.prefix, ed::frameAnnotationFromString(o.text),
                                                o.name, poseOf(o.xyz, o.rpy));
            });
          });
  wp->add_option("prefix", o.prefix)->required();
  wp->add_option("kind", o.text, "gripper or handle")->required();
  wp->add_option("name", o.name, "The annotation's name in its part")->required();
  poseOptions(wp);

  auto* ac = sub(edit, "add-contact", "Add a convex contact polygon on a link", [] {
    return applyOne([](const ed::Project&) {
      if (o.points.size() < 9 || o.points.size() % 3 != 0)
        throw std::invalid_argument("--points needs at least 3 points (x y z each), got " +
                                    std::to_string(o.points.size()) + " numbers");
      ContactAnnotation c;
      c.name = o.name;
      c.link = o.link;
      c.polygons.emplace_back();
      for (std::size_t k = 0; k < o.points.size(); k += 3) {
        c.polygons[0].push_back(int(c.points.size()));
        c.points.emplace_back(o.points[k], o.points[k + 1], o.points[k + 2]);
      }
      return ed::addContact(o.prefix, c);
    });
  });
  ac->add_option("prefix", o.prefix)->required();
  ac->add_option("name", o.name)->required();
  ac->add_option("link", o.link)->required();
  ac->add_option("--points", o.points, "X Y Z ... counter-clockwise seen from outside")->required();

  auto* cf = sub(edit, "contact-from-face",
                 "Add the contact polygon of a picked face (mesh triangle, box face 0..5)", [] {
                   return applyOne([](const ed::Project& project) {
                     const ContactAnnotation c = ed::contactFromFace(
                         partOf(project, o.prefix), o.link, o.geometry, o.face, o.name);
                     Vector3 normal;
                     const double area = ed::polygonArea(c, &normal);
                     std::cout << "contact '" << o.name << "': " << c.points.size()
                               << " points, area " << area << " m2, normal (" << normal.x() << ", "
                               << normal.y() << ", " << normal.z() << ")\n";
                     return ed::addContact(o.prefix, c);
                   });
                 });
  cf->add_option("prefix", o.prefix)->required();
  cf->add_option("name", o.name, "Name of the new contact")->required();
  cf->add_option("link", o.link)->required();
  cf->add_option("geometry", o.geometry, "Index of the link's collision geometry")->required();
  cf->add_option("face", o.face, "Triangle index (mesh), face 0..5 (+x -x +y -y +z -z, box)")
      ->required();

  auto* sh = sub(edit, "suggest-handles", "Print handle proposals for a link (no change)", [] {
    storage::OpenOptions readOnly;
    readOnly.readOnly = true;
    const auto db = storage::ProjectDatabase::open(o.file, readOnly);
    const CellDescription cell = db.loadCell();
    const CellPart* part = nullptr;
    for (const CellPart& p : cell.parts)
      if (p.prefix == o.prefix) part = &p;
    if (!part)
      throw std::invalid_argument("project '" + o.file + "' has no part '" + o.prefix + "'");
    ed::HandleSuggestionOptions so;
    so.maxOpening = o.maxOpening;
    so.depth = o.depth;
    for (const ed::HandleProposal& p : ed::suggestHandles(*part, o.link, so)) {
      // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
      const Vector3 rpy = p.handle.position.R.eulerAngles(2, 1, 0).reverse();
      const auto three = [](const Vector3& v) {
        std::ostringstream os;
        os << v.x() << " " << v.y() << " " << v.z();
        return os.str();
      };
      std::cout << p.handle.name << "\t" << p.description << "\n  accept: afford edit " << o.file
                << " add-handle " << o.prefix << " " << p.handle.name << " " << p.handle.link
                << " --xyz " << three(p.handle.position.t) << " --rpy " << three(rpy)
                << " --clearance " << p.handle.clearance << " --mask";
      for (bool b : p.handle.mask) std::cout << " " << (b ? 1 : 0);
      std::cout << "\n";
    }
    return 0;
  });
  sh->add_option("prefix", o.prefix)->required();
  sh->add_option("link", o.link)->required();
  sh->add_option("--max-opening", o.maxOpening, "Widest gripper opening (m)");
  sh->add_option("--depth", o.depth, "Handle frame depth inside the face (m)");

  auto* pl =
      sub(edit, "place", "Put an object on a support contact, stable and collision-free", [] {
        return applyOne([](const ed::Project&) {
          ed::PlaceRequest r;
          r.object = o.prefix;
          r.support = o.support;
          r.objectContact = o.contact;
          r.x = o.x;
          r.y = o.y;
          r.yaw = o.yaw;
          r.role = role();
          return ed::placeObject(r);
        });
      });
  pl->add_option("object", o.prefix)->required();
  pl->add_option("support", o.support, "Prefixed support contact, e.g. table/top")->required();
  pl->add_option("x", o.x, "World x of the contact centroid")->required();
  pl->add_option("y", o.y, "World y of the contact centroid")->required();
  pl->add_option("--yaw", o.yaw, "Turn about the support normal (rad)");
  pl->add_option("--contact", o.contact, "Prefixed object contact (default: its first)");
  pl->add_flag("--goal", o.goal, "Set the goal pose instead of the initial one");

  auto* gr = sub(edit, "grasp", "Start with GRIPPER holding HANDLE (solves the robot joints)", [] {
    return applyOne([](const ed::Project&) {
      ed::GraspRequest r;
      r.gripper = o.prefix;
      r.handle = o.other;
      r.seed = o.seed;
      r.attempts = o.attempts;
      return ed::graspHandle(r);
    });
  });
  gr->add_option("gripper", o.prefix, "Prefixed gripper, e.g. arm/gripper")->required();
  gr->add_option("handle", o.other, "Prefixed handle, e.g. box/top")->required();
  gr->add_option("--seed", o.seed, "Seed of the random restarts")->check(CLI::NonNegativeNumber);
  gr->add_option("--attempts", o.attempts, "Random restarts");

  auto* sj = sub(edit, "set-joint", "Set a joint's initial (or --goal) values", [] {
    return applyOne([](const ed::Project&) {
      if (!o.clear && o.values.empty())
        throw std::invalid_argument("give the joint's VALUES, or --clear");
      return ed::setJointValues(role(), o.name, o.clear ? std::vector<double>() : o.values);
    });
  });
  sj->add_option("joint", o.name, "Prefixed joint name")->required();
  sj->add_option("values", o.values, "Values in the joint's layout");
  sj->add_flag("--goal", o.goal);
  sj->add_flag("--clear", o.clear, "Remove the joint's value");

  for (const bool goalForm : {false, true}) {
    auto* c =
        sub(edit, goalForm ? "set-goal" : "set-object-pose",
            goalForm ? "Set an object's goal pose" : "Set an object's initial (or --goal) pose",
            [goalForm] {
              return applyOne([goalForm](const ed::Project&) {
                return ed::setObjectPose(goalForm ? ed::JointRole::Goal : role(), o.prefix,
                                         poseOf(o.xyz, o.rpy));
              });
            });
    c->add_option("object", o.prefix)->required();
    poseOptions(c);
    if (!goalForm) c->add_flag("--goal", o.goal);
  }

  auto* sr = sub(edit, "set-rule", "Add a graph rule (or replace rule --at N)", [] {
    return applyOne([](const ed::Project& project) {
      if (o.text != "allow" && o.text != "forbid")
        throw std::invalid_argument("rule decision '" + o.text + "' (allow or forbid)");
      std::vector<GraphRule> rules = project.cell().graphRules;
      const GraphRule rule{o.name, o.other, o.text == "allow"};
      if (o.at < 0) {
        rules.push_back(rule);
      } else if (std::size_t(o.at) < rules.size()) {
        rules[std::size_t(o.at)] = rule;
      } else {
        throw std::invalid_argument("rule index " + std::to_string(o.at) + " (there are " +
                                    std::to_string(rules.size()) + ")");
      }
      return ed::setGraphRules(rules);
    });
  });
  sr->add_option("grippers", o.name, "Regex on prefixed gripper names")->required();
  sr->add_option("handles", o.other, "Regex on prefixed handle names")->required();
  sr->add_option("decision", o.text, "allow or forbid")->required();
  sr->add_option("--at", o.at, "Replace rule N instead of appending");
  auto* rr = sub(edit, "remove-rule", "Remove graph rule N", [] {
    return applyOne([](const ed::Project& project) {
      std::vector<GraphRule> rules = project.cell().graphRules;
      if (o.at < 0 || std::size_t(o.at) >= rules.size())
        throw std::invalid_argument("rule index " + std::to_string(o.at) + " (there are " +
                                    std::to_string(rules.size()) + ")");
      rules.erase(rules.begin() + o.at);
      return ed::setGraphRules(rules);
    });
  });
  rr->add_option("index", o.at)->required();

  auto* sw = sub(edit, "set-weight", "Set (or --clear) a transition's weight", [] {
    return applyOne([](const ed::Project&) {
      return ed::setGraphWeight(o.name, o.clear ? std::nullopt : std::optional(o.weight));
    });
  });
  sw->add_option("name", o.name, "Transition or chain name (afford graph lists them)")->required();
  sw->add_option("weight", o.weight);
  sw->add_flag("--clear", o.clear);

  auto* spl = sub(edit, "set-planner", "Set planner choice and parameters (given fields only)", [] {
    return applyOne([](const ed::Project& project) {
      SolveSettings s = project.settings();
      if (o.planner) s.planner = *o.planner;
      if (o.plannerParameters) s.plannerParameters = *o.plannerParameters;
      if (o.optimizer) s.optimizer = *o.optimizer;
      if (o.optimizerParameters) s.optimizerParameters = *o.optimizerParameters;
      if (o.settingsSeed) s.seed = *o.settingsSeed;
      if (o.timeLimit) s.timeLimit = *o.timeLimit;
      if (o.maxIterations) s.maxIterations = *o.maxIterations;
      if (o.threads) s.threads = *o.threads;
      return ed::setSolveSettings(s);
    });
  });
  spl->add_option("--planner", o.planner);
  spl->add_option("--param", o.plannerParameters, "KEY=VALUE (replaces the list)");
  spl->add_option("--optimizer", o.optimizer);
  spl->add_option("--optimizer-param", o.optimizerParameters, "KEY=VALUE (replaces the list)");
  spl->add_option("--seed", o.settingsSeed)->check(CLI::NonNegativeNumber);
  spl->add_option("--time-limit", o.timeLimit);
  spl->add_option("--max-iterations", o.maxIterations);
  spl->add_option("--threads", o.threads);

  auto* sg =
      sub(edit, "set-grasps", "Set the grasps holding at the start (or --goal); none: free", [] {
        return applyOne([](const ed::Project&) {
          return ed::setTaskGrasps(role(), graspPairs(o.grasps, false));
        });
      });
  sg->add_option("grasps", o.grasps, "GRIPPER=HANDLE pairs, prefixed (e.g. arm/gripper=box/top)");
  sg->add_flag("--goal", o.goal, "Set the goal state's grasps");

  auto* gc = sub(edit, "set-goal-configuration",
                 "Set the complete goal configuration from a JSON file {joint: [values]} "
                 "(or --clear)",
                 [] {
                   return applyOne([](const ed::Project&) {
                     std::map<std::string, std::vector<double>> values;
                     if (!o.clear) {
                       std::ifstream in(o.path);
                       if (!in) throw std::invalid_argument("cannot read '" + o.path + "'");
                       const auto j = nlohmann::json::parse(in, nullptr, false);
                       if (j.is_discarded() || !j.is_object())
                         throw std::invalid_argument("'" + o.path +
                                                     "' is not a JSON object {joint: [values]}");
                       for (const auto& [joint, v] : j.items())
                         values[joint] = v.is_number() ? std::vector<double>{v.get<double>()}
                                                       : v.get<std::vector<double>>();
                     }
                     return ed::setGoalConfiguration(std::move(values));
                   });
                 });
  gc->add_option("file", o.path, "JSON file of joint values");
  gc->add_flag("--clear", o.clear, "Remove the goal configuration");

  auto* lj = sub(edit, "lock-joint", "Lock a joint at a value (in every state, or --state S)", [] {
    return applyOne([](const ed::Project&) { return ed::lockJoint({o.name, o.values, o.states}); });
  });
  lj->add_option("joint", o.name, "Prefixed joint name")->required();
  lj->add_option("values", o.values, "Value(s) in the joint's layout")->required();
  lj->add_option("--state", o.states, "Lock only in this graph state (repeatable)");
  auto* ss =
      sub(edit, "set-state",
          "Set a robot's SRDF group_state as its initial, goal or home configuration", [] {
            return applyOne([](const ed::Project&) {
              return ed::setNamedState(o.prefix, o.name, ed::namedStateRoleFromString(o.role));
            });
          });
  ss->add_option("prefix", o.prefix, "The part (robot) prefix")->required();
  ss->add_option("state", o.name, "The SRDF group_state's name")->required();
  ss->add_option("--as", o.role, "initial, goal or home (both: start there, come back)")
      ->default_val("initial");
  sub(edit, "unlock-joint", "Remove a joint's lock",
      [] { return applyOne([](const ed::Project&) { return ed::unlockJoint(o.name); }); })
      ->add_option("joint", o.name)
      ->required();

  auto* sb =
      sub(edit, "set-balance",
          "Balance a legged robot in every state: both feet fixed, the centre of mass "
          "fixed relative to them (HPP's static stability)",
          [] {
            return applyOne([](const ed::Project&) {
              BalanceConstraint b;
              b.robot = o.name;
              b.leftFoot = o.leftFoot;
              b.rightFoot = o.rightFoot;
              b.comOf = o.comOf;
              if (o.comMask.empty() || o.comMask.find_first_not_of("xyz") != std::string::npos)
                throw std::invalid_argument("--com-mask '" + o.comMask +
                                            "': write the kept components, e.g. xyz or xy");
              for (int k = 0; k < 3; ++k)
                b.comMask[k] = o.comMask.find("xyz"[k]) != std::string::npos;
              return ed::setBalance(std::move(b));
            });
          });
  sb->add_option("robot", o.name, "The robot's name (part prefix)")->required();
  sb->add_option("--left-foot", o.leftFoot, "Prefixed ankle joint or foot link")->required();
  sb->add_option("--right-foot", o.rightFoot, "Prefixed ankle joint or foot link")->required();
  sb->add_option("--com-of", o.comOf,
                 "A joint whose subtree makes the centre of mass (repeatable; default: the "
                 "whole robot)");
  sb->add_option("--com-mask", o.comMask,
                 "Components of the centre of mass kept in the left foot frame (default xyz)");
  sub(edit, "remove-balance", "Stop balancing a robot",
      [] { return applyOne([](const ed::Project&) { return ed::removeBalance(o.name); }); })
      ->add_option("robot", o.name)
      ->required();

  auto* ssr =
      sub(edit, "set-state-rule",
          "Add a rule over whole states (or replace rule --at N), HPP's semantics", [] {
            return applyOne([](const ed::Project& project) {
              if (o.text != "allow" && o.text != "forbid")
                throw std::invalid_argument("rule decision '" + o.text + "' (allow or forbid)");
              StateRule rule;
              rule.allow = o.text == "allow";
              for (const HeldHandle& p : graspPairs(o.grasps, true)) {
                rule.grippers.push_back(p.gripper);
                rule.handles.push_back(p.handle);
              }
              std::vector<StateRule> rules = project.cell().task.stateRules;
              if (o.at < 0)
                rules.push_back(rule);
              else if (std::size_t(o.at) < rules.size())
                rules[std::size_t(o.at)] = rule;
              else
                throw std::invalid_argument("state rule index " + std::to_string(o.at) +
                                            " (there are " + std::to_string(rules.size()) + ")");
              return ed::setStateRules(rules);
            });
          });
  ssr->add_option("decision", o.text, "allow or forbid")->required();
  ssr->add_option("patterns", o.grasps,
                  "GRIPPERS=HANDLES pattern pairs (empty handle: holds nothing)");
  ssr->add_option("--at", o.at, "Replace state rule N instead of appending");
  sub(edit, "remove-state-rule", "Remove state rule N",
      [] {
        return applyOne([](const ed::Project& project) {
          std::vector<StateRule> rules = project.cell().task.stateRules;
          if (o.at < 0 || std::size_t(o.at) >= rules.size())
            throw std::invalid_argument("state rule index " + std::to_string(o.at) +
                                        " (there are " + std::to_string(rules.size()) + ")");
          rules.erase(rules.begin() + o.at);
          return ed::setStateRules(rules);
        });
      })
      ->add_option("index", o.at)
      ->required();

  auto* proj =
      sub(edit, "set-projection", "Set projection tolerance and solver settings (given only)", [] {
        return applyOne([](const ed::Project& project) {
          const TaskModel& t = project.cell().task;
          return ed::setProjectionSettings(
              o.tolerance.value_or(t.projectionTolerance),
              o.errorThreshold ? o.errorThreshold : t.errorThreshold,
              o.projectionIterations ? o.projectionIterations : t.maxProjectionIterations);
        });
      });
  proj->add_option("--tolerance", o.tolerance,
                   "Largest move of the given values when projecting initial/goal");
  proj->add_option("--error-threshold", o.errorThreshold, "Newton error threshold");
  proj->add_option("--max-iterations", o.projectionIterations, "Newton iteration cap");

  addLimitEditCommands(edit, applyOne);
  addEditCollisionCommands(edit, applyOne);

  sub(edit, "undo", "Undo the last command of the log", [] {
    return withProject([](ed::Project& project) {
      if (!project.canUndo())
        throw std::invalid_argument("project '" + o.file + "': nothing to undo");
      project.undo();
      std::cout << "undone (" << project.commandLog().size() << " log entries)\n";
    });
  });
  sub(edit, "redo", "Redo the last undone command", [] {
    return withProject([](ed::Project& project) {
      if (!project.canRedo())
        throw std::invalid_argument("project '" + o.file + "': nothing to redo");
      project.redo();
      std::cout << "redone (" << project.commandLog().size() << " log entries)\n";
    });
  });
  sub(edit, "log", "Print the command log", [] {
    return printLog();
  })->add_flag("--json", o.json, "As JSON");
  sub(edit, "replay", "Apply the commands of a JSON log file (an array of commands)",
      [] {
        return withProject([](ed::Project& project) {
          std::ifstream in(o.path);
          if (!in) throw std::invalid_argument("cannot read '" + o.path + "'");
          nlohmann::json log = nlohmann::json::parse(in, nullptr, false);
          if (log.is_discarded()) throw std::invalid_argument("'" + o.path + "' is not JSON");
          // `afford edit FILE log --json` output is accepted too: the entries not undone.
          if (log.is_array() && !log.empty() && log[0].contains("entry")) {
            nlohmann::json commands = nlohmann::json::array();
            for (std::size_t k = 0; k < log.size(); ++k) {
              const nlohmann::json& e = log[k];
              const auto entry = e.is_object() ? e.find("entry") : e.end();
              if (!e.is_object() || entry == e.end() || !entry->is_object())
                throw std::invalid_argument("'" + o.path + "': entry " + std::to_string(k) +
                                            " has no \"entry\" object, as `afford edit FILE log "
                                            "--json` writes");
              const auto undone = e.find("undone");
              const auto command = entry->find("command");
              const bool isBase =
                  command != entry->end() && command->is_string() && *command == "base";
              if (!(undone != e.end() && undone->is_boolean() && undone->get<bool>()) && !isBase)
                commands.push_back(*entry);
            }
            log = commands;
          }
          project.replay(log);
          std::cout << "replayed " << log.size() << " commands\n";
        });
      })
      ->add_option("log", o.path)
      ->required()
      ->check(CLI::ExistingFile);
}

}  // namespace afford::cli
