// The graph-search planner plugin (plugins/graph-search): every built-in example solved within
// bounded iterations on a small seed range and accepted by the independent solution checker,
// determinism, cancel and the statistics it reports. pr2-two-hand is not solved by this planner
// yet (plugins/graph-search/README.md, "Limits"), so it has no test here.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <map>
#include <thread>

#include "afford/cell/examples.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/planning/solution_checker.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

std::shared_ptr<const Problem> exampleProblem(const std::string& name) {
  return test::cachedExampleProblem(name, 500);
}

PluginRegistry& registry() {
  static PluginRegistry r;
  static bool loaded = false;
  if (!loaded) {
    std::vector<std::string> errors;
    r.loadFolders({AFFORD_GRAPH_SEARCH_PLUGIN_DIR}, &errors);
    for (const auto& e : errors) std::cerr << e << "\n";
    loaded = true;
  }
  return r;
}

struct SolveRun {
  PlannerStatus status = PlannerStatus::IterationLimit;
  PlannerStatistics stats;
  std::shared_ptr<const PathVector> path;
  double seconds = 0.0;
};

SolveRun solveProblem(const std::shared_ptr<const Problem>& problem, std::uint64_t seed,
                      std::int64_t iterations, double timeLimit = 50.0) {
  auto planner = registry().createPlanner("graph-search");
  planner->setup(problem, seed);
  StopCondition stop;
  stop.maxIterations = iterations;
  stop.timeLimit = timeLimit;  // a cap only (loaded machines): the iteration count decides
  const auto t0 = std::chrono::steady_clock::now();
  const PlannerStatus s = planner->solve(stop);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {s, planner->statistics(), planner->solution(), dt};
}

std::int64_t counter(const PlannerStatistics& st, const std::string& name) {
  for (const auto& [n, v] : st.counters)
    if (n == name) return v;
  ADD_FAILURE() << "no counter " << name;
  return -1;
}

void print(const std::string& what, std::uint64_t seed, const SolveRun& r) {
  std::cout << what << " seed " << seed << ": " << toString(r.status) << " in " << r.seconds
            << " s, " << r.stats.iterations << " iterations, " << r.stats.nodes << " nodes";
  for (const auto& [n, v] : r.stats.counters) std::cout << ", " << n << " " << v;
  std::cout << "\n";
}

TEST(GraphSearch, PluginIsLoadedWithItsParameters) {
  ASSERT_TRUE(registry().hasPlanner("graph-search"));
  const auto p = registry().createPlanner("graph-search");
  EXPECT_TRUE(p->specs().crossedFoliation);
  EXPECT_TRUE(p->specs().deterministic);
  for (const char* name : {"waypoint_solutions", "restarts", "leg_iterations", "level_sets",
                           "failure_penalty", "max_transition_failures"})
    EXPECT_TRUE(p->parameters().has(name)) << name;
}

// Per example: seeds 1..3, each within the iteration cap; a success count, not a list of seeds
// that happen to work. The examples whose shortest sequences are infeasible for reasons the
// waypoint solve does not see (swap and handover: waypoints that collide; flip, flip-crossed
// and stack: discrete contact faces and leg failures) are out of reach of this planner within
// a test's time today: plugins/graph-search/README.md, "Limits".
struct ExampleCase {
  std::string name;
  std::int64_t iterations;
  int minimumSolved;
};

class GraphSearchExample : public ::testing::TestWithParam<ExampleCase> {};

TEST_P(GraphSearchExample, SolvedAndAcceptedByTheChecker) {
  const ExampleCase c = GetParam();
  const auto problem = exampleProblem(c.name);
  const int seeds = 3;
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const SolveRun r = solveProblem(problem, seed, c.iterations, 15.0);
    print(c.name, seed, r);
    if (r.status != PlannerStatus::Solved) continue;
    ++solved;
    SCOPED_TRACE(c.name + " seed " + std::to_string(seed));
    ASSERT_TRUE(r.path);
    const SolutionReport report = checkSolution(*problem, *r.path, SolutionCheckOptions());
    EXPECT_TRUE(report.valid()) << report.toString();
    EXPECT_GE(counter(r.stats, "sequences_tried"), 1);
    EXPECT_GE(counter(r.stats, "waypoint_solves"), 1);
  }
  EXPECT_GE(solved, c.minimumSolved) << c.name << ": " << solved << "/" << seeds;
}

std::vector<ExampleCase> exampleCases() {
  return {{"pick-place", 5000, 3}, {"drawer", 5000, 3}};
}

INSTANTIATE_TEST_SUITE_P(Examples, GraphSearchExample, ::testing::ValuesIn(exampleCases()),
                         [](const auto& info) {
                           std::string n = info.param.name;  // a copy: made safe below
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

TEST(GraphSearch, SameSeedSamePath) {
  const auto problem = exampleProblem("pick-place");
  const SolveRun a = solveProblem(problem, 7, 20000), b = solveProblem(problem, 7, 20000);
  ASSERT_EQ(a.status, PlannerStatus::Solved);
  ASSERT_EQ(b.status, PlannerStatus::Solved);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.nodes, b.stats.nodes);
  EXPECT_EQ(a.stats.counters, b.stats.counters);
  ASSERT_EQ(a.path->length(), b.path->length());
  Vector qa, qb;
  for (int i = 0; i <= 50; ++i) {
    a.path->evalNormalized(i / 50.0, qa);
    b.path->evalNormalized(i / 50.0, qb);
    EXPECT_EQ(qa, qb) << i;
  }
}

TEST(GraphSearch, IterationLimit) {
  const SolveRun r = solveProblem(exampleProblem("stack"), 1, 3);
  EXPECT_EQ(r.status, PlannerStatus::IterationLimit);
  EXPECT_LE(r.stats.iterations, 4);
  EXPECT_FALSE(r.path);
}

TEST(GraphSearch, CancelAndProgress) {
  auto planner = registry().createPlanner("graph-search");
  // Legs that cannot be planned keep the planner busy until cancelled.
  planner->editParameters().set("leg_iterations", std::int64_t{1000000000});
  planner->setup(exampleProblem("stack"), 3);
  std::atomic<bool> cancel{false};
  StopCondition stop;
  stop.cancel = &cancel;
  std::vector<Progress> reports;
  std::chrono::steady_clock::time_point cancelledAt;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    cancelledAt = std::chrono::steady_clock::now();
    cancel = true;
  });
  const PlannerStatus s = planner->solve(stop, [&](const Progress& p) { reports.push_back(p); });
  const auto end = std::chrono::steady_clock::now();
  canceller.join();
  // Solved before the cancel is possible on a fast machine; otherwise it must be Cancelled.
  if (s != PlannerStatus::Solved) {
    EXPECT_EQ(s, PlannerStatus::Cancelled) << toString(s);
  }
  if (s == PlannerStatus::Cancelled) {
    std::cout << "cancel honoured after "
              << std::chrono::duration<double, std::milli>(end - cancelledAt).count() << " ms, "
              << reports.size() << " progress reports\n";
  }
  ASSERT_FALSE(reports.empty());
  for (std::size_t k = 1; k < reports.size(); ++k) {
    EXPECT_GE(reports[k].iterations, reports[k - 1].iterations);
    EXPECT_GE(reports[k].nodes, reports[k - 1].nodes);
  }
}

TEST(GraphSearch, StatisticsCountLegsPerTransition) {
  const SolveRun r = solveProblem(exampleProblem("pick-place"), 2, 20000);
  ASSERT_EQ(r.status, PlannerStatus::Solved);
  std::int64_t tries = 0, successes = 0, failures = 0;
  for (const TransitionStatistics& t : r.stats.transitions) {
    tries += t.tries;
    successes += t.successes;
    failures += t.collisionFailures;
    EXPECT_EQ(t.tries, t.successes + t.collisionFailures) << t.name;
  }
  EXPECT_EQ(tries, counter(r.stats, "legs_planned"));
  EXPECT_EQ(failures, counter(r.stats, "leg_failures"));
  // The solution's legs all succeeded: at least one success per segment.
  EXPECT_GE(successes, static_cast<std::int64_t>(r.path->numSegments()));
  EXPECT_GE(counter(r.stats, "waypoint_solves"),
            counter(r.stats, "waypoint_solve_failures") + counter(r.stats, "waypoint_rejections"));
}

}  // namespace
}  // namespace afford
