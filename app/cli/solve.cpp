// `afford solve` and `afford planners`: solve a built-in example (project files arrive with
// the storage issue) with any planner plugin, optimize and time-parametrize the path, and print
// what the solve measured; list the planners and their declared parameters.
#include <atomic>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/planning/race.hpp"
#include "afford/planning/time_parametrization.hpp"
#include "commands.hpp"

namespace afford::cli {
namespace {

struct SolveOptions {
  std::string example;
  std::string planner = "mrrt";
  std::vector<std::string> params;
  std::string optimizer = "shortcut";
  std::vector<std::string> optimizerParams;
  std::uint64_t seed = 1;
  double timeLimit = 60.0;
  std::int64_t maxIterations = -1;
  int threads = 1;
  int acmSamples = 2000;
  bool json = false;
};

SolveOptions solveOptions;
std::atomic<bool> interrupted{false};

void onSignal(int) {
  interrupted = true;
}

PluginRegistry& registry() {
  static PluginRegistry r;
  static bool loaded = false;
  if (!loaded) {
    std::vector<std::string> errors;
    r.loadDefault(&errors);
    for (const auto& e : errors) std::cerr << "afford: warning: " << e << "\n";
    loaded = true;
  }
  return r;
}

// The graph state of a configuration, by name ("?" when none).
std::string stateName(const Graph& g, const Vector& q) {
  const auto s = g.stateOf(q, 1e-5, true);
  return s ? g.state(*s).name : "?";
}

int runSolve(const SolveOptions& o) {
  if (o.example.empty())
    throw std::invalid_argument("give --example NAME (see 'afford example --list')");
  PluginRegistry& reg = registry();
  if (!reg.hasPlanner(o.planner)) reg.createPlanner(o.planner);  // throws, listing the known
  ProblemOptions po;
  po.acm.samples = o.acmSamples;
  po.acm.seed = o.seed;
  const CellDescription cell = exampleCell(o.example);
  const auto problem = buildProblem(cell, ImportOptions(), po);

  StopCondition stop;
  stop.timeLimit = o.timeLimit;
  if (o.maxIterations >= 0) stop.maxIterations = o.maxIterations;
  stop.cancel = &interrupted;
  std::signal(SIGINT, onSignal);
  const RaceResult race = raceSolve(reg, o.planner, o.params, problem, o.seed, o.threads, stop);
  std::signal(SIGINT, SIG_DFL);

  nlohmann::json j;
  j["example"] = cell.name;
  j["planner"] = o.planner;
  j["seed"] = o.seed;
  j["threads"] = o.threads;
  j["status"] = toString(race.status);
  j["solved"] = race.status == PlannerStatus::Solved;
  j["wall_time"] = race.elapsed;
  j["graph"] = {{"states", problem->graph->states().size()},
                {"transitions", problem->graph->transitions().size()}};
  const int shown = race.winner >= 0 ? race.winner : 0;
  const PlannerStatistics& st = race.planners[shown]->statistics();
  j["statistics"] = {{"time", st.time},
                     {"iterations", st.iterations},
                     {"nodes", st.nodes},
                     {"connected_components", st.connectedComponents},
                     {"states_reached", st.statesReached},
                     {"leaves", st.leaves},
                     {"e_distri", st.eDistribution},
                     {"e_foliation", st.eFoliation}};
  if (o.threads > 1) {
    nlohmann::json per = nlohmann::json::array();
    for (std::size_t i = 0; i < race.planners.size(); ++i)
      per.push_back({{"seed", o.seed + i},
                     {"status", toString(race.statuses[i])},
                     {"time", race.planners[i]->statistics().time},
                     {"iterations", race.planners[i]->statistics().iterations}});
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

  if (race.winner >= 0) {
    auto path = race.planners[race.winner]->solution();
    j["path"]["length"] = path->length();
    if (o.optimizer != "none") {
      auto opt = reg.createOptimizer(o.optimizer);
      for (const auto& a : o.optimizerParams) opt->editParameters().setFromAssignment(a);
      StopCondition ostop;
      ostop.timeLimit = std::max(1.0, o.timeLimit);
      ostop.cancel = &interrupted;
      path = opt->optimize(*problem, path, o.seed, ostop);
      j["path"]["optimizer"] = o.optimizer;
      j["path"]["optimized_length"] = path->length();
    }
    const auto flat = path->flatten();
    j["path"]["segments"] = flat->numSegments();
    const Trajectory traj = timeParametrize(*flat, problem->graph.get());
    j["path"]["duration"] = traj.duration;
    j["path"]["gripper_events"] = traj.events.size();
    // The sequence of graph states the path visits.
    nlohmann::json states = nlohmann::json::array();
    std::string last;
    Vector q;
    PathWorkspace ws;
    for (std::size_t i = 0; i < flat->numSegments(); ++i) {
      const std::string s = stateName(*problem->graph, flat->segment(i)->initial());
      if (s != last) states.push_back(s), last = s;
    }
    const std::string s = stateName(*problem->graph, flat->end());
    if (s != last) states.push_back(s);
    j["path"]["states"] = states;
  }

  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "example '" << cell.name << "': " << cell.summary << "\n";
    std::cout << "graph: " << j["graph"]["states"] << " states, " << j["graph"]["transitions"]
              << " transitions\n";
    std::cout << "planner " << o.planner << ", seed " << o.seed;
    if (o.threads > 1) std::cout << ", " << o.threads << " threads racing";
    std::cout << ": " << toString(race.status) << " in " << std::fixed << std::setprecision(3)
              << race.elapsed << " s\n";
    std::cout << "  iterations " << st.iterations << ", nodes " << st.nodes << ", components "
              << st.connectedComponents << ", states reached " << st.statesReached << ", leaves "
              << st.leaves << ", e_distri " << std::setprecision(4) << st.eDistribution
              << ", e_foliation " << st.eFoliation << "\n";
    if (j.contains("race")) {
      for (const auto& r : j["race"])
        std::cout << "  seed " << r["seed"] << ": " << r["status"].get<std::string>() << " after "
                  << r["time"].get<double>() << " s\n";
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
      std::cout << "\n";
    }
    if (!transitions.empty()) {
      std::cout << "transitions (tries / projection, continuity, collision failures / "
                   "successes):\n";
      for (const auto& t : transitions)
        std::cout << "  " << std::left << std::setw(48) << t["name"].get<std::string>()
                  << std::right << std::setw(7) << t["tries"].get<std::int64_t>() << " / "
                  << t["projection_failures"].get<std::int64_t>() << ", "
                  << t["continuity_failures"].get<std::int64_t>() << ", "
                  << t["collision_failures"].get<std::int64_t>() << " / "
                  << t["successes"].get<std::int64_t>() << "\n";
    }
  }
  return race.status == PlannerStatus::Solved ? 0 : 3;
}

int runPlanners() {
  PluginRegistry& reg = registry();
  auto show = [](const PluginInfo& info, const ParameterSet& params) {
    std::cout << info.name << " " << info.version << "  (" << info.file.string() << ")\n  "
              << info.description << "\n";
    for (const auto& s : params.specs()) {
      std::cout << "    " << std::left << std::setw(24) << s.name << std::setw(8)
                << toString(s.type) << " default " << formatParameterValue(s.defaultValue);
      if (s.type == ParameterType::Int || s.type == ParameterType::Double)
        std::cout << " in [" << s.minimum << ", " << s.maximum << "]";
      if (s.type == ParameterType::Choice) {
        std::cout << " (one of:";
        for (std::size_t k = 0; k < s.choices.size(); ++k)
          std::cout << (k ? ", " : " ") << s.choices[k];
        std::cout << ")";
      }
      std::cout << "\n      " << s.help << "\n";
    }
  };
  std::cout << "Planners\n";
  for (const auto& p : reg.planners()) show(p, reg.createPlanner(p.name)->parameters());
  std::cout << "Optimizers\n";
  for (const auto& p : reg.optimizers()) show(p, reg.createOptimizer(p.name)->parameters());
  return 0;
}

}  // namespace

void addSolveCommand(CLI::App& app) {
  auto* c = app.add_subcommand(
      "solve",
      "Solve a built-in example with a planner plugin, optimize and time the path.\n"
      "Exit status: 0 solved, 3 not solved within the limits, 2 bad input.");
  c->add_option("--example", solveOptions.example, "A built-in example (see 'example --list')")
      ->required();
  c->add_option("--planner", solveOptions.planner, "Planner plugin (see 'afford planners')")
      ->capture_default_str();
  c->add_option("--param", solveOptions.params, "Planner parameter KEY=VALUE (repeatable)");
  c->add_option("--optimizer", solveOptions.optimizer, "Optimizer plugin, or 'none'")
      ->capture_default_str();
  c->add_option("--optimizer-param", solveOptions.optimizerParams,
                "Optimizer parameter KEY=VALUE (repeatable)");
  c->add_option("--seed", solveOptions.seed, "Random seed (thread i uses seed + i)")
      ->capture_default_str();
  c->add_option("--time-limit", solveOptions.timeLimit, "Seconds")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--max-iterations", solveOptions.maxIterations, "Iteration cap (default: none)");
  c->add_option("--threads", solveOptions.threads, "Independently seeded planners racing")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--acm-samples", solveOptions.acmSamples, "Samples of the self-collision matrix")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_flag("--json", solveOptions.json, "Print JSON");
  registerCommand(c, [] { return runSolve(solveOptions); });
  registerCommand(
      app.add_subcommand("planners", "List planner and optimizer plugins with their parameters"),
      [] { return runPlanners(); });
}

}  // namespace afford::cli
