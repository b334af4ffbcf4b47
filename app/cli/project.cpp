// Project-file commands: `afford example` (list, or write one as a project), `afford info`,
// `afford runs` and `afford check`.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "afford/cell/examples.hpp"
#include "afford/constraints/balance.hpp"
#include "afford/graph/graph.hpp"
#include "afford/graph/grasp_state.hpp"
#include "afford/io/urdf.hpp"
#include "afford/planning/diagnostics.hpp"
#include "afford/storage/cell_hash.hpp"
#include "afford/storage/project_database.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "diagnostic_output.hpp"
#include "info_collision.hpp"

namespace afford::cli {
namespace {

struct ExampleOptions {
  bool list = false;
  std::string name;
  std::string output;
  bool force = false;
} exampleOptions;

struct FileOptions {
  std::string file;
  bool json = false;
};
FileOptions infoOptions, runsOptions;

struct CheckOptions {
  std::string file;
  bool json = false;
  int acmSamples = 2000;  // as afford solve: the same self-collision matrix, the same findings
} checkOptions;

int runExample(const ExampleOptions& o) {
  if (o.list || o.name.empty()) {
    if (!o.output.empty()) throw std::invalid_argument("-o needs an example NAME");
    for (const auto& e : listExamples()) std::cout << e.name << "\t" << e.summary << "\n";
    return 0;
  }
  const CellDescription cell = exampleCell(o.name);  // throws, listing the known names
  if (o.output.empty())
    throw std::invalid_argument("give -o FILE to write example '" + o.name + "'");
  writeProject(cell, SolveSettings(), o.output, o.force);
  std::cout << "wrote " << o.output << ": example '" << o.name << "' (" << cell.parts.size()
            << " models); next: afford solve " << o.output << "\n";
  return 0;
}

nlohmann::json runsJson(const std::vector<storage::RunSummary>& runs) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : runs) {
    nlohmann::json j = {{"id", r.id},
                        {"status", storage::toString(r.status)},
                        {"planner", r.planner},
                        {"optimizer", r.optimizer},
                        {"seed", r.seed},
                        {"started_at", r.startedAt},
                        {"has_trajectory", r.hasTrajectory}};
    if (r.endedAt) j["ended_at"] = *r.endedAt;
    if (r.pathLength) j["path_length"] = *r.pathLength;
    if (r.optimizedLength) j["optimized_length"] = *r.optimizedLength;
    if (r.duration) j["duration"] = *r.duration;
    if (!r.winningPlanner.empty() && r.winningSeed)
      j["winner"] = {{"planner", r.winningPlanner}, {"seed", *r.winningSeed}};
    list.push_back(j);
  }
  return list;
}

void printRuns(const std::vector<storage::RunSummary>& runs) {
  if (runs.empty()) {
    std::cout << "no runs yet (afford solve FILE)\n";
    return;
  }
  std::cout << std::left << std::setw(5) << "id" << std::setw(17) << "status" << std::setw(10)
            << "planner" << std::setw(7) << "seed" << std::setw(26) << "started (UTC)" << std::right
            << std::setw(9) << "length" << std::setw(11) << "duration"
            << "  won by (planner seed)\n";
  for (const auto& r : runs) {
    std::cout << std::left << std::setw(5) << r.id << std::setw(17) << storage::toString(r.status)
              << std::setw(10) << r.planner << std::setw(7) << r.seed << std::setw(26)
              << r.startedAt << std::right << std::fixed << std::setprecision(3);
    if (r.optimizedLength && *r.optimizedLength > 0)
      std::cout << std::setw(9) << *r.optimizedLength;
    else if (r.pathLength)
      std::cout << std::setw(9) << *r.pathLength;
    else
      std::cout << std::setw(9) << "-";
    if (r.duration)
      std::cout << std::setw(9) << *r.duration << " s";
    else
      std::cout << std::setw(11) << "-";
    if (!r.winningPlanner.empty() && r.winningSeed)
      std::cout << "  " << r.winningPlanner << " " << *r.winningSeed;
    std::cout << "\n";
  }
}

/// A sentence for each run solved for another cell than the stored one (edited or replaced
/// since the solve began).
std::vector<std::string> staleRunWarnings(const storage::ProjectDatabase& db,
                                          const std::string& currentCell) {
  std::vector<std::string> out;
  for (const auto& r : db.listRuns())
    if (!r.cellHash.empty() && r.cellHash != currentCell)
      out.push_back("run " + std::to_string(r.id) +
                    " was solved for another cell than the project's current one (the cell "
                    "was edited after the solve began); its trajectory may not fit the cell");
  return out;
}

storage::ProjectDatabase openReadOnly(const std::string& file) {
  storage::OpenOptions o;
  o.readOnly = true;
  return storage::ProjectDatabase::open(file, o);
}

/// The task model (CellDescription::task) with the states it names in the graph.
nlohmann::json taskJson(const CellDescription& cell, const Problem& problem) {
  const TaskModel& task = cell.task;
  const Graph& graph = *problem.graph;
  nlohmann::json j;
  for (const auto& [key, grasps] : {std::pair{"initial_grasps", &task.initialGrasps},
                                    std::pair{"goal_grasps", &task.goalGrasps}}) {
    j[key] = nlohmann::json::array();
    for (const HeldHandle& g : *grasps)
      j[key].push_back({{"gripper", g.gripper}, {"handle", g.handle}});
  }
  j["initial_state"] = graph.state(graspStateOf(graph, task.initialGrasps)).name;
  j["goal_state"] = graph.state(graspStateOf(graph, task.goalGrasps)).name;
  j["goal_configuration"] = nlohmann::json::object();
  for (const auto& [joint, values] : task.goalConfiguration)
    j["goal_configuration"][joint] = values;
  j["locked_joints"] = nlohmann::json::array();
  for (const LockedJoint& l : task.lockedJoints)
    j["locked_joints"].push_back({{"joint", l.joint}, {"value", l.values}, {"states", l.states}});
  j["state_rules"] = nlohmann::json::array();
  for (const StateRule& r : task.stateRules)
    j["state_rules"].push_back(
        {{"grippers", r.grippers}, {"handles", r.handles}, {"allow", r.allow}});
  j["balance"] = nlohmann::json::array();
  for (const BalanceConstraint& b : task.balance) {
    // The mass and the errors at both ends: what the projection left of the balance.
    const ConstraintSet set = balanceConstraints(*problem.model, b, problem.initial);
    const auto& com =
        static_cast<const RelativeCenterOfMass&>(*set.implicitConstraints.front()->function());
    const auto errorAt = [&](const Vector& q) {
      Data data(*problem.model);
      forwardKinematics(*problem.model, data, q);
      double sum = 0.0;
      for (const ImplicitPtr& c : problem.graph->state(0).constraints.implicitConstraints) {
        if (c->name().rfind(b.robot + "/balance/", 0) != 0) continue;
        Vector e;
        c->error(*problem.model, data, q, c->neutralRightHandSide(), e);
        sum += e.squaredNorm();
      }
      return std::sqrt(sum);
    };
    nlohmann::json entry = {{"robot", b.robot},
                            {"left_foot", b.leftFoot},
                            {"right_foot", b.rightFoot},
                            {"com_of", b.comOf},
                            {"com_mask", b.comMask},
                            {"mass", com.selection().totalMass()},
                            {"initial_error", errorAt(problem.initial)}};
    if (!problem.goalConfigurations.empty())
      entry["goal_error"] = errorAt(problem.goalConfigurations.front());
    j["balance"].push_back(entry);
  }
  // Each override with the limits the model now has (the URDF's where it gives none).
  const Model& model = *problem.model;
  const auto finiteOrNull = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  };
  j["joint_limits"] = nlohmann::json::array();
  for (const CellPart& part : cell.parts) {
    if (part.rootJoint == JointType::Fixed) continue;
    const int n = part.rootJoint == JointType::Planar ? 2 : 3;
    nlohmann::json lower = nlohmann::json::array(), upper = nlohmann::json::array();
    for (int k = 0; k < n; ++k) {
      lower.push_back(finiteOrNull(part.rootLower[k]));
      upper.push_back(finiteOrNull(part.rootUpper[k]));
    }
    j["joint_limits"].push_back(
        {{"joint", part.prefix + "/root_joint"}, {"lower", lower}, {"upper", upper}});
  }
  for (const JointLimitOverride& l : task.jointLimits) {
    const Joint& joint = model.joints[model.jointIndex(l.joint)];
    nlohmann::json entry = {{"joint", l.joint}};
    if (!l.lower.empty()) {
      entry["lower"] = nlohmann::json::array({model.lowerPositionLimit[joint.idxQ]});
      entry["upper"] = nlohmann::json::array({model.upperPositionLimit[joint.idxQ]});
    }
    for (const auto& [key, given, limits] :
         {std::tuple{"velocity", &l.velocity, &model.velocityLimit},
          std::tuple{"acceleration", &l.acceleration, &model.accelerationLimit}}) {
      if (given->empty()) continue;
      for (int k = 0; k < joint.nv; ++k)
        entry[key].push_back(finiteOrNull((*limits)[joint.idxV + k]));
    }
    const auto root = std::find_if(j["joint_limits"].begin(), j["joint_limits"].end(),
                                   [&](const auto& e) { return e["joint"] == l.joint; });
    if (root != j["joint_limits"].end())
      root->update(entry);
    else
      j["joint_limits"].push_back(entry);
  }
  j["speed_scaling"] = {{"velocity", task.velocityScaling},
                        {"acceleration", task.accelerationScaling}};
  j["projection"] = {{"tolerance", task.projectionTolerance},
                     {"error_threshold", task.errorThreshold ? nlohmann::json(*task.errorThreshold)
                                                             : nlohmann::json()},
                     {"max_iterations", task.maxProjectionIterations
                                            ? nlohmann::json(*task.maxProjectionIterations)
                                            : nlohmann::json()},
                     {"initial_moved", problem.initialProjectionDistance},
                     {"goal_moved", problem.goalProjectionDistance}};
  return j;
}

void printTask(const nlohmann::json& t) {
  std::cout << "  initial state: " << t["initial_state"].get<std::string>()
            << "\n  goal state:    " << t["goal_state"].get<std::string>() << "\n";
  for (const auto& [joint, values] : t["goal_configuration"].items()) {
    std::cout << "  goal configuration " << joint << ":";
    for (const auto& v : values) std::cout << " " << v.get<double>();
    std::cout << "\n";
  }
  for (const auto& l : t["locked_joints"]) {
    std::cout << "  locked " << l["joint"].get<std::string>() << " at";
    for (const auto& v : l["value"]) std::cout << " " << v.get<double>();
    std::cout << (l["states"].empty() ? " in every state" : " in");
    for (const auto& s : l["states"]) std::cout << " '" << s.get<std::string>() << "'";
    std::cout << "\n";
  }
  for (const auto& r : t["state_rules"]) {
    std::cout << "  state rule " << (r["allow"].get<bool>() ? "allow" : "forbid") << ":";
    for (std::size_t k = 0; k < r["grippers"].size(); ++k)
      std::cout << " " << r["grippers"][k].get<std::string>() << "="
                << r["handles"][k].get<std::string>();
    std::cout << "\n";
  }
  for (const auto& b : t["balance"]) {
    std::string mask;
    for (int k = 0; k < 3; ++k)
      if (b["com_mask"][k].get<bool>()) mask += "xyz"[k];
    std::cout << "  balance " << b["robot"].get<std::string>() << ": feet "
              << b["left_foot"].get<std::string>() << " and " << b["right_foot"].get<std::string>()
              << " fixed, centre of mass (" << b["mass"].get<double>() << " kg, ";
    if (b["com_of"].empty()) std::cout << "whole robot";
    for (std::size_t k = 0; k < b["com_of"].size(); ++k)
      std::cout << (k ? ", " : "subtree of ") << b["com_of"][k].get<std::string>();
    std::cout << ") kept in " << mask << " of the left foot; error at the initial configuration "
              << b["initial_error"].get<double>();
    if (b.contains("goal_error")) std::cout << ", at the goal " << b["goal_error"].get<double>();
    std::cout << "\n";
  }
  for (const auto& l : t["joint_limits"]) {
    std::cout << "  limits " << l["joint"].get<std::string>() << ":";
    const auto list = [](const nlohmann::json& values) {
      std::string out;
      for (const auto& v : values) {
        std::ostringstream number;
        if (v.is_null())
          number << "-";
        else
          number << v.get<double>();
        out += (out.empty() ? "" : " ") + number.str();
      }
      return out;
    };
    if (l.contains("lower"))
      std::cout << " bounds [" << list(l["lower"]) << "] to [" << list(l["upper"]) << "]";
    if (l.contains("velocity")) std::cout << " velocity " << list(l["velocity"]);
    if (l.contains("acceleration")) std::cout << " acceleration " << list(l["acceleration"]);
    std::cout << "\n";
  }
  std::cout << "  speed scaling: velocity " << t["speed_scaling"]["velocity"].get<double>()
            << ", acceleration " << t["speed_scaling"]["acceleration"].get<double>() << "\n";
  const auto& p = t["projection"];
  std::cout << "  projection: tolerance " << p["tolerance"].get<double>() << ", error threshold "
            << (p["error_threshold"].is_null() ? std::string("default")
                                               : p["error_threshold"].dump())
            << ", iteration cap "
            << (p["max_iterations"].is_null() ? std::string("default") : p["max_iterations"].dump())
            << "; initial moved " << p["initial_moved"].get<double>() << ", goal moved "
            << p["goal_moved"].get<double>() << "\n";
}

int runInfo(const FileOptions& o) {
  const auto db = openReadOnly(o.file);
  const CellDescription cell = db.loadCell();
  const SolveSettings settings = db.loadSettings();
  const auto runs = db.listRuns();
  const auto problem = problemOf(cell, 0, settings.seed);  // the graph needs no collision matrix
  nlohmann::json j;
  j["file"] = o.file;
  j["schema_version"] = db.schemaVersion();
  j["cell"] = {{"name", cell.name}, {"summary", cell.summary}};
  for (const CellPart& part : cell.parts) {
    const PartAnnotations a = annotationsOf(part);
    nlohmann::json p = {{"name", part.prefix},
                        {"kind", toString(part.kind)},
                        {"root_joint", toString(part.rootJoint)},
                        {"urdf", part.source.urdfName},
                        {"srdf", part.source.srdfName},
                        {"meshes", part.source.meshes.size()}};
    for (const auto& g : a.grippers) p["grippers"].push_back(g.name);
    for (const auto& h : a.handles) p["handles"].push_back(h.name);
    for (const auto& c : a.contacts) p["contacts"].push_back(c.name);
    j["models"].push_back(p);
  }
  j["graph"] = {{"states", problem->graph->states().size()},
                {"transitions", problem->graph->transitions().size()}};
  for (const auto& [joint, values] : cell.initialJointValues) j["initial"][joint] = values;
  for (const auto& [joint, values] : cell.goalJointValues) j["goal"][joint] = values;
  j["task"] = taskJson(cell, *problem);
  j["collision"] = collisionJson(cell.task, *problem);
  j["settings"] = {{"planner", settings.planner},      {"parameters", settings.plannerParameters},
                   {"optimizer", settings.optimizer},  {"seed", settings.seed},
                   {"time_limit", settings.timeLimit}, {"threads", settings.threads}};
  j["runs"] = runsJson(runs);
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << o.file << " (schema " << db.schemaVersion() << "): cell '" << cell.name << "'\n  "
            << cell.summary << "\nmodels:\n";
  for (const auto& p : j["models"]) {
    std::cout << "  " << std::left << std::setw(12) << p["name"].get<std::string>() << std::setw(12)
              << p["kind"].get<std::string>() << "root " << p["root_joint"].get<std::string>()
              << ", " << p["meshes"] << " mesh files, from " << p["urdf"].get<std::string>()
              << "\n";
    for (const char* what : {"grippers", "handles", "contacts"}) {
      if (!p.contains(what)) continue;
      std::cout << "      " << what << ":";
      for (const auto& n : p[what]) std::cout << " " << n.get<std::string>();
      std::cout << "\n";
    }
  }
  std::cout << "graph: " << j["graph"]["states"] << " states, " << j["graph"]["transitions"]
            << " transitions\ntask:\n";
  for (const auto& [joint, values] : cell.initialJointValues) {
    std::cout << "  initial " << joint << ":";
    for (double v : values) std::cout << " " << v;
    std::cout << "\n";
  }
  for (const auto& [joint, values] : cell.goalJointValues) {
    std::cout << "  goal    " << joint << ":";
    for (double v : values) std::cout << " " << v;
    std::cout << "\n";
  }
  printTask(j["task"]);
  printCollision(j["collision"]);
  std::cout << "solve settings: planner " << settings.planner << ", optimizer "
            << settings.optimizer << ", seed " << settings.seed << ", time limit "
            << settings.timeLimit << " s, threads " << settings.threads << "\nruns:\n";
  printRuns(runs);
  return 0;
}

int runRuns(const FileOptions& o) {
  const auto runs = openReadOnly(o.file).listRuns();
  if (o.json)
    std::cout << runsJson(runs).dump(2) << "\n";
  else
    printRuns(runs);
  return 0;
}

// SQLite's integrity check and the database's consistency checks, then Afford's own: the cell
// builds into a model and a constraint graph, and the task diagnostics (planning/diagnostics.hpp)
// of its initial configuration, goal, rules and reach. Storage findings and Error diagnostics
// fail the check; Warning and Info diagnostics are printed only.
int runCheck(const CheckOptions& o) {
  const auto db = openReadOnly(o.file);
  std::vector<storage::CheckFinding> findings = db.check();
  CellDiagnosis diagnosis;
  std::vector<std::string> warnings;
  try {
    const CellDescription cell = db.loadCell();
    if (cell.goalJointValues.empty())
      warnings.push_back(
          "the project has no goal: a solve has nothing to reach (set one with afford edit " +
          o.file + " set-goal OBJECT --xyz X Y Z, or place --goal)");
    for (std::string& w : staleRunWarnings(db, storage::cellHash(cell)))
      warnings.push_back(std::move(w));
    const SolveSettings settings = db.loadSettings();
    validate(settings);
    DiagnosticOptions options;
    options.seed = settings.seed;
    diagnosis = diagnoseCell(
        cell,
        [&](const CellDescription& c) { return problemOf(c, o.acmSamples, kCollisionMatrixSeed); },
        options);
  } catch (const std::exception& e) {
    findings.push_back({"cell", e.what()});
  }
  const bool ok = findings.empty() && !diagnosis.hasErrors();
  nlohmann::json j = {{"file", o.file}, {"ok", ok}};
  j["findings"] = nlohmann::json::array();
  for (const auto& f : findings)
    j["findings"].push_back({{"subject", f.subject}, {"problem", f.problem}});
  j["diagnostics"] = diagnosticsJson(diagnosis.diagnostics);
  j["warnings"] = warnings;
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    if (findings.empty())
      std::cout << o.file
                << ": storage ok (SQLite integrity, foreign keys, stored meshes and runs)\n";
    else
      std::cout << o.file << ": " << findings.size() << " problem(s)\n";
    for (const auto& f : findings) std::cout << "  " << f.subject << ": " << f.problem << "\n";
    for (const auto& w : warnings) std::cout << "warning: " << w << "\n";
    printDiagnostics(diagnosis.diagnostics, std::cout);
    if (ok) std::cout << o.file << ": ok (the cell builds, no error diagnostic)\n";
  }
  return ok ? 0 : 2;
}

}  // namespace

void addExampleCommand(CLI::App& app) {
  auto* c =
      app.add_subcommand("example", "List the built-in examples, or write one as a project file");
  c->add_flag("--list", exampleOptions.list, "List the built-in examples");
  c->add_option("name", exampleOptions.name, "Example to write (see --list)");
  c->add_option("-o,--output", exampleOptions.output, "Project file to create (.afford)");
  c->add_flag("--force", exampleOptions.force, "Overwrite an existing file");
  registerCommand(c, [] { return runExample(exampleOptions); });
}

void addProjectCommands(CLI::App& app) {
  auto* info =
      app.add_subcommand("info", "Models, annotations, graph size, task and runs of a project");
  info->add_option("file", infoOptions.file, "Project file")->required();
  info->add_flag("--json", infoOptions.json, "Print JSON");
  registerCommand(info, [] { return runInfo(infoOptions); });

  auto* runs = app.add_subcommand("runs", "The runs stored in a project");
  runs->add_option("file", runsOptions.file, "Project file")->required();
  runs->add_flag("--json", runsOptions.json, "Print JSON");
  registerCommand(runs, [] { return runRuns(runsOptions); });

  auto* check = app.add_subcommand(
      "check",
      "Check a project file: SQLite integrity, stored meshes and runs, that the cell builds, and "
      "the task diagnostics (collisions, support, joint limits, rules, graph, reach; "
      "docs/diagnostics.md).\n"
      "Exit status: 0 no problem (warnings and info are printed), 2 problems or error "
      "diagnostics found (listed) or not a readable project.");
  check->add_option("file", checkOptions.file, "Project file")->required();
  check->add_flag("--json", checkOptions.json, "Print JSON");
  check
      ->add_option("--acm-samples", checkOptions.acmSamples,
                   "Samples of the self-collision matrix (as for solve)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  registerCommand(check, [] { return runCheck(checkOptions); });
}

}  // namespace afford::cli
