// `afford solve`: solve a project file (storing the run) or a built-in example with a planner
// plugin, optimize and time the path; `afford planners` / `afford plugins`: the plugins.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/planning/diagnostics.hpp"
#include "afford/planning/outcome_explanation.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/portfolio.hpp"
#include "afford/planning/race.hpp"
#include "afford/planning/segment_labels.hpp"
#include "afford/planning/solve_pipeline.hpp"
#include "afford/session/solve_and_store.hpp"
#include "afford/storage/project_database.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "diagnostic_output.hpp"

namespace afford::cli {
namespace {

struct SolveCommandOptions {
  CellInput input;
  SolveSettings settings;  // defaults; only the options given override a project's settings
  int acmSamples = 2000;
  bool json = false;
  bool noStore = false;
  bool noDiagnostics = false;
  bool profile = false;
};

SolveCommandOptions solveOptions;
struct GivenOptions {
  CLI::Option *planner, *params, *optimizer, *optimizerParams, *seed, *timeLimit, *maxIterations,
      *threads;
} given;
bool pluginsJson = false;

// The graph state of a configuration, by name ("?" when none).
std::string stateName(const Graph& g, const Vector& q) {
  const auto s = g.stateOf(q, 1e-5, true);
  return s ? g.state(*s).name : "?";
}

SolveSettings effectiveSettings(const SolveSettings& stored) {
  SolveSettings s = stored;
  const SolveSettings& cli = solveOptions.settings;
  if (given.planner->count()) s.planner = cli.planner;
  if (given.params->count()) s.plannerParameters = cli.plannerParameters;
  if (given.optimizer->count()) s.optimizer = cli.optimizer;
  if (given.optimizerParams->count()) s.optimizerParameters = cli.optimizerParameters;
  if (given.seed->count()) s.seed = cli.seed;
  if (given.timeLimit->count()) s.timeLimit = cli.timeLimit;
  if (given.maxIterations->count()) s.maxIterations = cli.maxIterations;
  if (given.threads->count()) s.threads = cli.threads;
  return s;
}

nlohmann::json outcomeJson(const LoadedCell& loaded, const SolveSettings& settings,
                           const Problem& problem, const SolveOutcome& out) {
  nlohmann::json j;
  j["cell"] = loaded.cell.name;
  j["source"] = loaded.source;
  j["planner"] = settings.planner;
  j["seed"] = settings.seed;
  j["threads"] = out.race.planners.size();
  j["status"] = toString(out.status);
  j["solved"] = out.status == PlannerStatus::Solved;
  j["wall_time"] = out.race.elapsed;
  j["graph"] = {{"states", problem.graph->states().size()},
                {"transitions", problem.graph->transitions().size()}};
  const PlannerStatistics& st = out.statistics;
  j["statistics"] = {{"time", st.time},
                     {"iterations", st.iterations},
                     {"nodes", st.nodes},
                     {"connected_components", st.connectedComponents},
                     {"states_reached", st.statesReached},
                     {"leaves", st.leaves},
                     {"e_distri", st.eDistribution},
                     {"e_foliation", st.eFoliation}};
  if (out.status == PlannerStatus::Solved)
    j["winner"] = {{"planner", out.winningPlanner}, {"seed", out.winningSeed}};
  if (out.race.planners.size() > 1) {
    nlohmann::json per = nlohmann::json::array();
    for (std::size_t i = 0; i < out.race.planners.size(); ++i)
      per.push_back({{"planner", out.race.entrants[i].planner},
                     {"seed", out.race.entrants[i].seed},
                     {"status", toString(out.race.statuses[i])},
                     {"time", out.race.planners[i]->statistics().time},
                     {"iterations", out.race.planners[i]->statistics().iterations}});
    j["race"] = per;
  }
  nlohmann::json transitions = nlohmann::json::array();
  for (const auto& t : st.transitions)
    if (t.tries > 0)
      transitions.push_back({{"name", t.name},
                             {"tries", t.tries},
                             {"projection_failures", t.projectionFailures},
                             {"continuity_failures", t.continuityFailures},
                             {"collision_failures", t.collisionFailures},
                             {"successes", t.successes}});
  j["transitions"] = transitions;
  nlohmann::json profile = nlohmann::json::array();
  for (const ProfilePhase& p : st.profile)
    profile.push_back({{"phase", p.name}, {"seconds", p.seconds}, {"calls", p.calls}});
  j["profile"] = profile;
  nlohmann::json counters = nlohmann::json::array();
  for (const auto& [name, value] : st.counters)
    counters.push_back({{"name", name}, {"value", value}});
  j["statistics"]["counters"] = counters;
  if (out.path) {
    j["path"]["length"] = st.pathLength;
    if (settings.optimizer != "none") {
      j["path"]["optimizer"] = settings.optimizer;
      j["path"]["optimized_length"] = st.optimizedLength;
    }
    j["path"]["segments"] = out.path->numSegments();
    j["path"]["duration"] = out.trajectory->duration;
    j["path"]["gripper_events"] = out.trajectory->events.size();
    nlohmann::json states = nlohmann::json::array();
    std::string last;
    for (std::size_t i = 0; i < out.path->numSegments(); ++i) {
      const std::string s = stateName(*problem.graph, out.path->segment(i)->initial());
      if (s != last) states.push_back(s), last = s;
    }
    const std::string s = stateName(*problem.graph, out.path->end());
    if (s != last) states.push_back(s);
    j["path"]["states"] = states;
    // The solution in plain words (the graph names stay in "states" and "transitions").
    std::vector<TransitionIndex> followed;
    std::vector<Vector> ends;
    for (std::size_t i = 0; i < out.path->numSegments(); ++i) {
      followed.push_back(out.path->segment(i)->transition());
      ends.push_back(out.path->segment(i)->end());
    }
    j["path"]["steps"] = distinctSteps(segmentLabels(*problem.graph, followed, ends));
  }
  return j;
}

// Where the winner's planning time went (`--profile`): per phase, its share of the planning
// time, calls and time per call; the rest is the planner's own bookkeeping.
void printProfile(const nlohmann::json& j) {
  const double total = j["statistics"]["time"].get<double>();
  const auto nodes = j["statistics"]["nodes"].get<std::size_t>();
  if (j["profile"].empty()) {
    std::cout << "profile: the planner measures no phases\n";
    return;
  }
  std::cout << "profile (" << formatSeconds(total) << " of planning";
  if (nodes > 0)
    std::cout << ", " << std::setprecision(3) << 1e3 * total / double(nodes) << " ms per node over "
              << nodes << " nodes";
  std::cout << "):\n  " << std::left << std::setw(22) << "phase" << std::right << std::setw(11)
            << "seconds" << std::setw(8) << "share" << std::setw(11) << "calls" << std::setw(14)
            << "us per call"
            << "\n";
  double measured = 0.0;
  auto row = [&](const std::string& name, double seconds, std::int64_t calls) {
    std::cout << "  " << std::left << std::setw(22) << name << std::right << std::fixed
              << std::setprecision(4) << std::setw(11) << seconds << std::setprecision(1)
              << std::setw(7) << (total > 0 ? 100.0 * seconds / total : 0.0) << "%";
    if (calls > 0)
      std::cout << std::setw(11) << calls << std::setprecision(2) << std::setw(14)
                << 1e6 * seconds / double(calls);
    std::cout << std::defaultfloat << "\n";
  };
  for (const auto& p : j["profile"]) {
    measured += p["seconds"].get<double>();
    row(p["phase"].get<std::string>(), p["seconds"].get<double>(), p["calls"].get<std::int64_t>());
  }
  row("other (bookkeeping)", std::max(0.0, total - measured), 0);
}

void printText(const nlohmann::json& j, const std::string& summary) {
  std::cout << j["source"].get<std::string>() << ": " << summary << "\n";
  std::cout << "graph: " << j["graph"]["states"] << " states, " << j["graph"]["transitions"]
            << " transitions\n";
  std::cout << "planner " << j["planner"].get<std::string>() << ", seed " << j["seed"];
  if (j["threads"].get<int>() > 1) std::cout << ", " << j["threads"] << " threads racing";
  std::cout << ": " << j["status"].get<std::string>() << " in "
            << formatSeconds(j["wall_time"].get<double>());
  if (j.contains("winner") && j["threads"].get<int>() > 1)
    std::cout << ", won by " << j["winner"]["planner"].get<std::string>() << " with seed "
              << j["winner"]["seed"] << " (replay: --planner "
              << j["winner"]["planner"].get<std::string>() << " --seed " << j["winner"]["seed"]
              << " --threads 1)";
  std::cout << "\n";
  const auto& st = j["statistics"];
  std::cout << "  iterations " << st["iterations"] << ", nodes " << st["nodes"] << ", components "
            << st["connected_components"] << ", states reached " << st["states_reached"]
            << ", leaves " << st["leaves"] << ", e_distri " << std::setprecision(4)
            << st["e_distri"].get<double>() << ", e_foliation " << st["e_foliation"].get<double>()
            << "\n";
  if (!st["counters"].empty()) {
    std::cout << " ";
    for (const auto& c : st["counters"])
      std::cout << " " << c["name"].get<std::string>() << " " << c["value"].get<std::int64_t>();
    std::cout << "\n";
  }
  if (j.contains("race")) {
    for (const auto& r : j["race"])
      std::cout << "  " << r["planner"].get<std::string>() << " seed " << r["seed"] << ": "
                << r["status"].get<std::string>() << " after " << r["time"].get<double>() << " s\n";
  }
  if (j.contains("path")) {
    const auto& p = j["path"];
    std::cout << "path: length " << p["length"].get<double>();
    if (p.contains("optimized_length"))
      std::cout << " -> " << p["optimized_length"].get<double>() << " after "
                << p["optimizer"].get<std::string>();
    std::cout << ", " << p["segments"] << " segments, duration " << p["duration"].get<double>()
              << " s, " << p["gripper_events"] << " gripper events\n  states:";
    for (const auto& s : p["states"]) std::cout << "\n    " << s.get<std::string>();
    std::cout << "\n  steps:";
    for (const auto& s : p["steps"]) std::cout << "\n    " << s.get<std::string>();
    std::cout << "\n";
  } else {
    std::cout << "no path: the per-transition counts below say where extensions failed "
                 "(docs/planner.md, 'Reading a failed solve')\n";
  }
  if (!j["transitions"].empty()) {
    std::cout << "transitions (tries / projection, continuity, collision failures / "
                 "successes):\n";
    for (const auto& t : j["transitions"])
      std::cout << "  " << std::left << std::setw(48) << t["name"].get<std::string>() << std::right
                << std::setw(7) << t["tries"].get<std::int64_t>() << " / "
                << t["projection_failures"].get<std::int64_t>() << ", "
                << t["continuity_failures"].get<std::int64_t>() << ", "
                << t["collision_failures"].get<std::int64_t>() << " / "
                << t["successes"].get<std::int64_t>() << "\n";
  }
  if (j.contains("run"))
    std::cout << "stored as run " << j["run"] << " in " << j["project"].get<std::string>() << "\n";
}

int runSolve(const SolveCommandOptions& o) {
  const LoadedCell loaded = loadCellInput(o.input);
  SolveSettings settings = effectiveSettings(loaded.settings);
  validate(settings);
  std::string capped;
  settings.threads = capRaceThreads(settings.threads, &capped);
  if (!capped.empty()) std::cerr << "afford: warning: " << capped << "\n";
  PluginRegistry& reg = plugins();
  raceEntrants(reg, settings);  // unknown planners and misrouted parameters, before any work
  const ProblemFactory factory = [&](const CellDescription& cell) {
    return problemOf(cell, o.acmSamples, kCollisionMatrixSeed);
  };
  // The task diagnostics run on the problem the planner gets; an Error refuses the solve
  // before a run is recorded.
  std::shared_ptr<const Problem> problem;
  std::vector<Diagnostic> diagnostics;
  if (o.noDiagnostics) {
    problem = factory(loaded.cell);
  } else {
    DiagnosticOptions options;
    options.seed = settings.seed;
    CellDiagnosis diagnosis = diagnoseCell(loaded.cell, factory, options);
    if (diagnosis.hasErrors()) {
      if (o.json) {
        nlohmann::json j = {{"cell", loaded.cell.name},
                            {"source", loaded.source},
                            {"status", "refused"},
                            {"solved", false},
                            {"diagnostics", diagnosticsJson(diagnosis.diagnostics)}};
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << loaded.source
                  << ": not solved: the task diagnostics found errors (fix them, or give "
                     "--no-diagnostics to solve anyway)\n";
        printDiagnostics(diagnosis.diagnostics, std::cout);
      }
      return 2;
    }
    problem = std::move(diagnosis.problem);
    diagnostics = std::move(diagnosis.diagnostics);
  }

  // A project run is recorded as running before the solve and completed atomically after
  // (session::solveAndStore, which the studio's Solve button uses too).
  const bool store = !o.input.file.empty() && !o.noStore;
  ProgressLine line;
  CancelOnInterrupt interrupt;
  const auto progress = [&](const Progress& p) {
    std::ostringstream os;
    os << "solving: " << p.iterations << " iterations, " << p.nodes << " nodes, "
       << p.connectedComponents << " components, " << p.leavesReached << " leaves, "
       << formatSeconds(p.elapsed);
    line.update(os.str());
  };
  if (store) {
    const auto free = session::freeBytesBeside(o.input.file);
    if (free && *free < session::kLowDiskSpaceBytes)
      std::cerr << "afford: warning: only " << *free / (1u << 20) << " MiB are free beside '"
                << o.input.file
                << "': the run may not be stored (a solution is then kept in a trajectory file "
                   "named when the solve ends)\n";
  }
  SolveOutcome out;
  storage::RunId run = 0;
  try {
    if (store) {
      auto db = storage::ProjectDatabase::open(o.input.file);
      session::StoredSolve stored = session::solveAndStore(db, reg, loaded.cell, problem, settings,
                                                           &CancelOnInterrupt::flag(), progress);
      run = stored.run;
      out = std::move(stored.outcome);
    } else {
      out = solveWithSettings(reg, problem, settings, &CancelOnInterrupt::flag(), progress);
    }
  } catch (const std::exception&) {
    line.clear();
    throw;
  }
  line.clear();

  nlohmann::json j = outcomeJson(loaded, settings, *problem, out);
  j["diagnostics"] = diagnosticsJson(diagnostics);
  if (store) {
    j["run"] = run;
    j["project"] = o.input.file;
  }
  if (o.json)
    std::cout << j.dump(2) << "\n";
  else {
    printText(j, loaded.cell.summary);
    if (o.profile) printProfile(j);
    for (const std::string& sentence :
         explainOutcome(out.status, out.winningPlanner, out.statistics))
      std::cout << sentence << "\n";
    printDiagnostics(diagnostics, std::cout);
  }
  return out.status == PlannerStatus::Solved ? 0 : 3;
}

int runPlugins(bool json) {
  PluginRegistry& reg = plugins();
  if (json) {
    nlohmann::json j;
    for (const auto& p : reg.planners())
      j["planners"].push_back(
          {{"name", p.name},
           {"version", p.version},
           {"file", p.file.string()},
           {"description", p.description},
           {"parameters", parametersJson(reg.createPlanner(p.name)->parameters())}});
    for (const auto& p : reg.optimizers())
      j["optimizers"].push_back(
          {{"name", p.name},
           {"version", p.version},
           {"file", p.file.string()},
           {"description", p.description},
           {"parameters", parametersJson(reg.createOptimizer(p.name)->parameters())}});
    j["refused"] = nlohmann::json::array();
    for (const auto& r : reg.refused())
      j["refused"].push_back({{"file", r.file.string()}, {"reason", r.reason}});
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  auto show = [](const PluginInfo& info, const ParameterSet& params) {
    std::cout << info.name << " " << info.version << "  (" << info.file.string() << ")\n  "
              << info.description << "\n";
    printParameters(std::cout, params);
  };
  std::cout << "Planners\n";
  for (const auto& p : reg.planners()) show(p, reg.createPlanner(p.name)->parameters());
  std::cout << "Optimizers\n";
  for (const auto& p : reg.optimizers()) show(p, reg.createOptimizer(p.name)->parameters());
  if (!reg.refused().empty()) {
    std::cout << "Refused modules (not loaded; docs/plugins.md)\n";
    for (const auto& r : reg.refused()) std::cout << "  " << r.reason << "\n";
  }
  return 0;
}

}  // namespace

void addSolveCommand(CLI::App& app) {
  auto* c = app.add_subcommand(
      "solve",
      "Solve a project (the run is stored in it) or a built-in example with a planner plugin, "
      "optimize and time the path. Options given override the project's stored settings.\n"
      "The task diagnostics (docs/diagnostics.md) run first: an error refuses the solve.\n"
      "Exit status: 0 solved, 3 not solved within the limits (or cancelled with Ctrl-C), 2 bad "
      "input or file, or an error diagnostic.");
  SolveSettings& s = solveOptions.settings;
  addCellInput(c, solveOptions.input, "to solve; the run is stored in it");
  given.planner = c->add_option("--planner", s.planner,
                                "Planner plugin (see 'afford plugins'); 'auto' races every "
                                "built-in planner, 'a,b' races the planners listed")
                      ->capture_default_str();
  given.params =
      c->add_option("--param", s.plannerParameters,
                    "Planner parameter KEY=VALUE (repeatable); in a portfolio, KEY=VALUE goes "
                    "to every planner declaring KEY, PLANNER.KEY=VALUE to that planner only");
  given.optimizer = c->add_option("--optimizer", s.optimizer, "Optimizer plugin, or 'none'")
                        ->capture_default_str();
  given.optimizerParams = c->add_option("--optimizer-param", s.optimizerParameters,
                                        "Optimizer parameter KEY=VALUE (repeatable)");
  given.seed = c->add_option("--seed", s.seed, "Random seed (thread i uses seed + i)")
                   ->check(CLI::NonNegativeNumber)
                   ->capture_default_str();
  given.timeLimit = c->add_option("--time-limit", s.timeLimit, "Seconds")
                        ->check(CLI::PositiveNumber)
                        ->capture_default_str();
  given.maxIterations =
      c->add_option("--max-iterations", s.maxIterations, "Iteration cap (default: none)");
  given.threads = c->add_option("--threads", s.threads,
                                "Independently seeded planners racing (capped at 4 x the "
                                "hardware threads, at most 256)")
                      ->check(CLI::PositiveNumber)
                      ->capture_default_str();
  c->add_option("--acm-samples", solveOptions.acmSamples, "Samples of the self-collision matrix")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_flag("--json", solveOptions.json, "Print JSON");
  c->add_flag("--profile", solveOptions.profile,
              "Print where the planning time went: projection, continuity certification, "
              "collision, nearest neighbours (the JSON always has it)");
  c->add_flag("--no-store", solveOptions.noStore, "Do not record the run in the project");
  c->add_flag("--no-diagnostics", solveOptions.noDiagnostics,
              "Solve without running the task diagnostics first");
  registerCommand(c, [] { return runSolve(solveOptions); });
  registerCommand(
      app.add_subcommand("planners", "List planner and optimizer plugins with their parameters"),
      [] { return runPlugins(false); });
  auto* p = app.add_subcommand(
      "plugins", "The loaded planner and optimizer plugins with their declared parameters");
  p->add_flag("--json", pluginsJson, "Print JSON");
  registerCommand(p, [] { return runPlugins(pluginsJson); });
}

}  // namespace afford::cli
