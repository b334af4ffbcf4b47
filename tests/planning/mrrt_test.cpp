// The mrrt planner plugin (plugins/mrrt): solves built-in examples, checks the solutions
// (start, goal, transition labels, legal transitions, collision-free at fine resolution),
// determinism, cancel, iteration limit and the crossed-foliation ablation on `flip`.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>
#include <thread>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/collision_filter.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/planning/solution_checker.hpp"
#include "afford/planning/validation.hpp"

namespace afford {
namespace {

std::shared_ptr<const Problem> exampleProblem(const std::string& name) {
  static std::map<std::string, std::shared_ptr<const Problem>> cache;
  auto& p = cache[name];
  if (!p) {
    ProblemOptions o;
    o.acm.samples = 500;
    p = buildProblem(exampleCell(name), ImportOptions(), o);
  }
  return p;
}

PluginRegistry& registry() {
  static PluginRegistry r;
  static bool loaded = false;
  if (!loaded) {
    std::vector<std::string> errors;
    r.loadFolders({AFFORD_MRRT_PLUGIN_DIR}, &errors);
    for (const auto& e : errors) std::cerr << e << "\n";
    loaded = true;
  }
  return r;
}

std::shared_ptr<Planner> makePlanner() {
  return registry().createPlanner("mrrt");
}

struct SolveRun {
  PlannerStatus status = PlannerStatus::IterationLimit;
  PlannerStatistics stats;
  std::shared_ptr<const PathVector> path;
  double seconds;
};

SolveRun solveProblem(const std::shared_ptr<const Problem>& problem, std::uint64_t seed,
                      std::int64_t iterations,
                      const std::map<std::string, ParameterValue>& params = {},
                      double timeLimit = 30.0) {
  auto planner = makePlanner();
  for (const auto& [k, v] : params) planner->editParameters().set(k, v);
  planner->setup(problem, seed);
  StopCondition stop;
  stop.maxIterations = iterations;
  stop.timeLimit = timeLimit;
  const auto t0 = std::chrono::steady_clock::now();
  const PlannerStatus s = planner->solve(stop);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {s, planner->statistics(), planner->solution(), dt};
}

SolveRun solve(const std::string& example, std::uint64_t seed, std::int64_t iterations,
               const std::map<std::string, ParameterValue>& params = {}) {
  return solveProblem(exampleProblem(example), seed, iterations, params);
}

void print(const std::string& example, std::uint64_t seed, const SolveRun& r) {
  std::cout << example << " seed " << seed << ": " << toString(r.status) << " "
            << r.stats.iterations << " it, " << r.stats.nodes << " nodes, "
            << r.stats.connectedComponents << " cc, " << r.stats.statesReached << " states, "
            << r.stats.leaves << " leaves, e_distri " << r.stats.eDistribution << ", e_foliation "
            << r.stats.eFoliation << ", " << (r.path ? r.path->numSegments() : 0)
            << " segments, length " << r.stats.pathLength << ", " << r.seconds << " s\n";
  if (std::getenv("AFFORD_MRRT_VERBOSE"))
    for (const auto& t : r.stats.transitions)
      if (t.tries > 0)
        std::cout << "  " << t.name << ": " << t.tries << " tries, " << t.projectionFailures
                  << " projection, " << t.continuityFailures << " continuity, "
                  << t.collisionFailures << " collision, " << t.successes << " successes\n";
}

bool goalSatisfied(const Problem& p, const Vector& q) {
  const Model& m = *p.model;
  for (const auto& [joint, values] : p.goalJointValues) {
    Vector g = q;
    setJointConfiguration(m, m.jointIndex(joint), values, g);
    if (distance(m, q, g) > 1e-5) return false;
  }
  return true;
}

/// Start, goal, labels, legal transitions (Graph::contains at both ends of each segment: a
/// configuration at the end of a release may be in several states, stateOf returns the one of
/// highest priority; a level-set segment ends grasped and placed, in its target state and in
/// the grasp-while-placed waypoint the next segment leaves from), continuity at joins,
/// collision-free every 5 mm of path parameter (with the transition's collision filter: objects
/// touch their supports when placed).
void expectSolutionValid(const Problem& p, const PathVector& path) {
  const Graph& g = *p.graph;
  const Model& m = *p.model;
  EXPECT_LT(distance(m, path.initial(), p.initial), 1e-6);
  EXPECT_TRUE(goalSatisfied(p, path.end()));
  const auto flat = path.flatten();
  ValidationModel vm(p.collision);
  ValidationData vd(vm);
  const CollisionFilters filters(g, *p.collision);
  for (std::size_t k = 0; k < flat->numSegments(); ++k) {
    const Path& seg = *flat->segment(k);
    const int t = seg.transition();
    ASSERT_GE(t, 0) << "segment " << k;
    ASSERT_LT(t, static_cast<int>(g.transitions().size())) << "segment " << k;
    const Transition& tr = g.transition(t);
    EXPECT_TRUE(g.contains(tr.from, seg.initial())) << "segment " << k << " " << tr.name;
    EXPECT_TRUE(g.contains(tr.to, seg.end())) << "segment " << k << " " << tr.name;
    const int samples = std::max(2, static_cast<int>(seg.length() / 0.005));
    Vector q;
    ConfigurationValidationResult res;
    for (int i = 0; i <= samples; ++i) {
      ASSERT_TRUE(seg.evalNormalized(static_cast<double>(i) / samples, q)) << "segment " << k;
      EXPECT_TRUE(g.contains(tr.containingState, q, 1e-5)) << "segment " << k;
      if (!validateConfiguration(vm, vd, q, res, 1e-9, &filters.transition(t))) {
        ADD_FAILURE() << "segment " << k << " (" << tr.name << ") at " << i << "/" << samples
                      << ": " << toString(res.status) << " " << res.pair.bodyName1 << " / "
                      << res.pair.bodyName2 << " " << res.message << "; previous "
                      << (k > 0 ? g.transition(flat->segment(k - 1)->transition()).name : "-")
                      << ", stateOf " << g.state(g.stateOf(q).value_or(0)).name;
        return;
      }
    }
  }
}

/// The test's own checks (expectSolutionValid) and core's independent solution checker (its
/// own code paths, stricter on contacts).
void expectValidByBothCheckers(const Problem& p, const PathVector& path) {
  expectSolutionValid(p, path);
  const SolutionReport report = afford::checkSolution(p, path, SolutionCheckOptions());
  EXPECT_TRUE(report.valid()) << report.toString();
}

TEST(Mrrt, PluginIsLoadedWithItsParameters) {
  ASSERT_TRUE(registry().hasPlanner("mrrt"));
  auto planner = makePlanner();
  EXPECT_TRUE(planner->specs().crossedFoliation);
  for (const char* name : {"range", "goal_bias", "max_nodes", "leaf_tracking", "leaf_first",
                           "goal_leaf_bias", "resting_objects", "follow_level_sets", "waypoints",
                           "projector", "validation", "connect_attempts"})
    EXPECT_TRUE(planner->parameters().has(name)) << name;
  for (const auto& spec : planner->parameters().specs()) EXPECT_FALSE(spec.help.empty());
}

class MrrtExample : public ::testing::TestWithParam<std::string> {};

TEST_P(MrrtExample, SolvesWithValidSolution) {
  const std::string example = GetParam();
  const auto problem = exampleProblem(example);
  int solved = 0;
  const int seeds = 3;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const SolveRun r = solve(example, seed, 3000);
    print(example, seed, r);
    if (r.status != PlannerStatus::Solved) continue;
    ++solved;
    ASSERT_TRUE(r.path);
    SCOPED_TRACE(example + " seed " + std::to_string(seed));
    expectValidByBothCheckers(*problem, *r.path);
  }
  EXPECT_GE(solved, 2) << example;
}

INSTANTIATE_TEST_SUITE_P(Examples, MrrtExample,
                         ::testing::Values("pick-place", "hold-above", "drawer"),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// HPP's problems project to 1e-3 (setErrorThreshold): the examples solve with that threshold
// as with the default, and their paths pass the checker at the precision the problem states.
TEST(Mrrt, HppsCoarseErrorThresholdStillGivesValidSolutions) {
  for (const std::string example : {"pick-place", "hold-above"}) {
    CellDescription cell = exampleCell(example);
    cell.task.errorThreshold = 1e-3;
    cell.task.maxProjectionIterations = 40;
    ProblemOptions o;
    o.acm.samples = 500;
    const auto problem = buildProblem(cell, ImportOptions(), o);
    ASSERT_EQ(problem->projection.errorThreshold, 1e-3);
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const SolveRun r = solveProblem(problem, seed, 3000);
      print(example + " (1e-3)", seed, r);
      if (r.status != PlannerStatus::Solved) continue;
      ++solved;
      SCOPED_TRACE(example + " seed " + std::to_string(seed));
      expectValidByBothCheckers(*problem, *r.path);
    }
    EXPECT_GE(solved, 2) << example;
  }
}

// The search options that change how q_near is chosen and how resting objects are treated
// along motions: each setting still gives checker-valid solutions of the examples with
// unheld objects (pick-place, swap's boxes stay on their pads while the other is carried).
TEST(Mrrt, LeafFirstAndRestingObjectSettingsGiveValidSolutions) {
  const std::vector<std::pair<std::string, std::map<std::string, ParameterValue>>> settings = {
      {"pick-place", {{"leaf_first", 1.0}}},
      {"pick-place",
       {{"resting_objects", std::string("constrained")}, {"follow_level_sets", false}}},
      {"swap", {{"resting_objects", std::string("locked")}, {"leaf_first", 0.5}}}};
  for (const auto& [example, params] : settings) {
    const auto problem = exampleProblem(example);
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 3 && solved == 0; ++seed) {
      const SolveRun r = solve(example, seed, example == "swap" ? 4000 : 1500, params);
      print(example, seed, r);
      if (r.status != PlannerStatus::Solved) continue;
      ++solved;
      SCOPED_TRACE(example + " seed " + std::to_string(seed));
      expectValidByBothCheckers(*problem, *r.path);
    }
    EXPECT_EQ(solved, 1) << example;
  }
}

// `flip` needs a regrasp on an end face, but its handles have full masks: each holding state
// is one leaf, so the two sides meet there without level sets (measured, not a crossed
// foliation). Solved with leaf tracking on (the default).
TEST(Mrrt, FlipIsSolved) {
  const auto problem = exampleProblem("flip");
  const int seeds = 3;
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const SolveRun r = solve("flip", seed, 3000);
    print("flip", seed, r);
    if (r.status != PlannerStatus::Solved) continue;
    ++solved;
    SCOPED_TRACE("flip seed " + std::to_string(seed));
    expectSolutionValid(*problem, *r.path);
  }
  EXPECT_GE(solved, 2);
}

// Crossed foliation (ICRA 2017) on flip-crossed: grasps with a free angle, so start and goal
// sides reach holding leaves at random angles; only a level-set grasp towards the other side's
// leaf (or a level-set release onto its placement) makes them meet. goal_bias is 0 on both
// sides of the ablation: a goal-biased sample is another component's configuration, and its
// projection into the node's leaf occasionally lands in that component's leaf too, which
// would blur what is ablated. Four consecutive seeds each side, run two at a time (each seed is
// independent and seeded); the 20-seed ablation is measured in
// tests/bench (planner_bench, docs/benchmarks.md).
std::vector<SolveRun> solveSeeds(const std::string& example, int seeds, std::int64_t cap,
                                 const std::map<std::string, ParameterValue>& params) {
  // The problem and the plugin registry are set up before the threads share them.
  const auto problem = exampleProblem(example);
  registry();
  std::vector<SolveRun> runs(seeds);
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int k = next++; k < seeds; k = next++)
      // The iteration cap decides (deterministic); the time limit only guards a stuck run.
      runs[k] = solveProblem(problem, static_cast<std::uint64_t>(k + 1), cap, params, 600.0);
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  return runs;
}

// The crossed-foliation ablation (its 20-seed form is in tests/bench/planner_bench.cpp), in
// two tests so that each stays well under a minute: with leaf tracking flip-crossed is solved
// on consecutive seeds within the cap, without it on none.
constexpr std::int64_t kCrossedCap = 3000;

TEST(Mrrt, CrossedFoliationIsSolvedWithLeafTracking) {
  const auto problem = exampleProblem("flip-crossed");
  const int seeds = 4;
  const auto on = solveSeeds("flip-crossed", seeds, kCrossedCap, {{"goal_bias", 0.0}});
  int solvedOn = 0;
  for (int k = 0; k < seeds; ++k) {
    print("flip-crossed (leaf tracking)", k + 1, on[k]);
    if (on[k].status != PlannerStatus::Solved) continue;
    SCOPED_TRACE("flip-crossed seed " + std::to_string(k + 1));
    expectSolutionValid(*problem, *on[k].path);
    // Counted only when the independent checker accepts it too.
    const SolutionReport report = checkSolution(*problem, *on[k].path, SolutionCheckOptions());
    if (report.valid())
      ++solvedOn;
    else
      std::cout << "seed " << k + 1 << " rejected by the checker: " << report.toString() << "\n";
  }
  std::cout << "flip-crossed at " << kCrossedCap << " iterations, leaf tracking on: " << solvedOn
            << "/" << seeds << "\n";
  // A success rate, not a list of seeds: at most one of the four may miss the cap.
  EXPECT_GE(solvedOn, seeds - 1);
}

TEST(Mrrt, CrossedFoliationIsNotSolvedWithoutLeafTracking) {
  // Every seed runs to the cap (about 15 s each on this machine's core).
  const int seeds = 2;
  const auto off = solveSeeds("flip-crossed", seeds, kCrossedCap,
                              {{"goal_bias", 0.0}, {"leaf_tracking", false}});
  int solvedOff = 0;
  for (int k = 0; k < seeds; ++k) {
    print("flip-crossed (no leaf tracking)", k + 1, off[k]);
    if (off[k].status == PlannerStatus::Solved) ++solvedOff;
  }
  std::cout << "flip-crossed at " << kCrossedCap << " iterations, leaf tracking off: " << solvedOff
            << "/" << seeds << "\n";
  EXPECT_EQ(solvedOff, 0);
}

// stack (four exact placements in sequence, found through goal agreement) needs hundreds to
// thousands of iterations per seed: its success rate over 20 seeds, with and without
// goal_leaf_bias, is measured by tests/bench/planner_bench.cpp (docs/benchmarks.md); the
// scoring it relies on is tested in mrrt_lib_test.cpp (MrrtGoalAgreement).

TEST(Mrrt, SameSeedSamePath) {
  const SolveRun a = solve("pick-place", 7, 3000), b = solve("pick-place", 7, 3000);
  ASSERT_EQ(a.status, PlannerStatus::Solved);
  ASSERT_EQ(b.status, PlannerStatus::Solved);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.nodes, b.stats.nodes);
  ASSERT_EQ(a.path->length(), b.path->length());
  Vector qa, qb;
  for (int i = 0; i <= 50; ++i) {
    a.path->evalNormalized(i / 50.0, qa);
    b.path->evalNormalized(i / 50.0, qb);
    EXPECT_EQ(qa, qb) << i;
  }
}

TEST(Mrrt, IterationLimit) {
  const SolveRun r = solve("flip", 1, 5, {{"leaf_tracking", false}});
  EXPECT_EQ(r.status, PlannerStatus::IterationLimit);
  EXPECT_EQ(r.stats.iterations, 5);
  EXPECT_FALSE(r.path);
}

TEST(Mrrt, CancelAndProgress) {
  auto planner = makePlanner();
  planner->editParameters().set("leaf_tracking", false);
  planner->setup(exampleProblem("flip"), 3);
  std::atomic<bool> cancel{false};
  StopCondition stop;
  stop.cancel = &cancel;
  std::vector<Progress> reports;
  std::chrono::steady_clock::time_point cancelledAt;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    cancelledAt = std::chrono::steady_clock::now();
    cancel = true;
  });
  const PlannerStatus s = planner->solve(stop, [&](const Progress& p) { reports.push_back(p); });
  const auto end = std::chrono::steady_clock::now();
  canceller.join();
  EXPECT_EQ(s, PlannerStatus::Cancelled);
  std::cout << "cancel honoured after "
            << std::chrono::duration<double, std::milli>(end - cancelledAt).count() << " ms, "
            << reports.size() << " progress reports\n";
  ASSERT_FALSE(reports.empty());
  for (std::size_t k = 1; k < reports.size(); ++k) {
    EXPECT_GE(reports[k].iterations, reports[k - 1].iterations);
    EXPECT_GE(reports[k].nodes, reports[k - 1].nodes);
  }
}

}  // namespace
}  // namespace afford
