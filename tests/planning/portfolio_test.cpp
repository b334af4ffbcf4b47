// Planner portfolios (portfolio.hpp) against the real modules: which planners race, where
// parameters go, and that a raced run is replayed exactly from its winner's planner and seed.
#include "afford/planning/portfolio.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "afford/cell/examples.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/planning/solve_pipeline.hpp"

namespace afford {
namespace {

const std::filesystem::path kFixtures = AFFORD_TEST_PLUGIN_DIR;
const std::filesystem::path kBuiltIn = AFFORD_BUILD_PLUGIN_DIR;

// The product's modules as built-in, the straight-planner fixture as a user module.
PluginRegistry& registry() {
  static PluginRegistry r;
  static const bool loaded = [] {
    r.loadFolders({kBuiltIn}, nullptr, ModuleOrigin::BuiltIn);
    r.loadModule(kFixtures / "afford-test-straight.so", ModuleOrigin::User);
    return true;
  }();
  EXPECT_TRUE(loaded);
  return r;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(Portfolio, AutoIsEveryBuiltInPlannerInNameOrder) {
  std::vector<std::string> builtIn;
  for (const PluginInfo& p : registry().planners())
    if (p.origin == ModuleOrigin::BuiltIn) builtIn.push_back(p.name);
  std::sort(builtIn.begin(), builtIn.end());
  const std::vector<std::string> members = portfolioMembers(registry(), "auto");
  EXPECT_EQ(members, builtIn);
  EXPECT_NE(std::find(members.begin(), members.end(), "mrrt"), members.end());
  EXPECT_EQ(std::find(members.begin(), members.end(), "test-straight"), members.end());
  EXPECT_TRUE(isPortfolio("auto"));
  EXPECT_TRUE(isPortfolio("mrrt,test-straight"));
  EXPECT_FALSE(isPortfolio("mrrt"));
  EXPECT_EQ(portfolioMembers(registry(), "test-straight, mrrt"),
            (std::vector<std::string>{"test-straight", "mrrt"}));
}

TEST(Portfolio, BadListsAreRefusedNamingTheItem) {
  const PluginRegistry& r = registry();
  EXPECT_NE(messageOf([&] { portfolioMembers(r, "mrrt,,test-straight"); }).find("empty name"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { portfolioMembers(r, "mrrt,mrrt"); }).find("names 'mrrt' twice"),
            std::string::npos);
  const std::string unknown = messageOf([&] { portfolioMembers(r, "mrrt,nope"); });
  EXPECT_NE(unknown.find("'nope' is not loaded"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("mrrt"), std::string::npos) << unknown;
  EXPECT_NE(messageOf([&] { portfolioMembers(r, "auto,mrrt"); }).find("'auto' already"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { portfolioMembers(r, "mrrt,"); }).find("ends with a comma"),
            std::string::npos);
  PluginRegistry empty;
  EXPECT_NE(messageOf([&] { portfolioMembers(empty, "auto"); }).find("none is loaded"),
            std::string::npos);
}

TEST(Portfolio, ParametersGoToThePlannersThatDeclareThem) {
  SolveSettings s;
  s.planner = "mrrt,test-straight";
  s.seed = 40;
  s.threads = 3;
  s.plannerParameters = {"validation_step=0.02", "mrrt.range=0.5",
                         "test-straight.validation_step=0.03"};
  const std::vector<RaceEntrant> e = raceEntrants(registry(), s);
  ASSERT_EQ(e.size(), 3u);
  const std::vector<std::string> mrrt = {"range=0.5"};
  const std::vector<std::string> straight = {"validation_step=0.02", "validation_step=0.03"};
  EXPECT_EQ(e[0], (RaceEntrant{"mrrt", mrrt, 40}));
  EXPECT_EQ(e[1], (RaceEntrant{"test-straight", straight, 41}));
  EXPECT_EQ(e[2], (RaceEntrant{"mrrt", mrrt, 42}));

  s.plannerParameters = {"no_such_key=1"};
  const std::string none = messageOf([&] { raceEntrants(registry(), s); });
  EXPECT_NE(none.find("'no_such_key' is declared by no planner"), std::string::npos) << none;
  EXPECT_NE(none.find("validation_step"), std::string::npos) << none;  // lists what exists
  s.planner = "mrrt";
  s.plannerParameters = {"test-straight.validation_step=0.1"};
  EXPECT_NE(messageOf([&] { raceEntrants(registry(), s); }).find("does not race in 'mrrt'"),
            std::string::npos);
  // A single planner gets every unprefixed assignment; its own checks name a bad one later.
  s.plannerParameters = {"range=0.4", "mrrt.goal_bias=0.1"};
  s.threads = 2;
  const auto single = raceEntrants(registry(), s);
  ASSERT_EQ(single.size(), 2u);
  EXPECT_EQ(single[1], (RaceEntrant{"mrrt", {"range=0.4", "goal_bias=0.1"}, 41}));
}

TEST(Portfolio, APortfolioRunsAtLeastOneThreadPerPlanner) {
  SolveSettings s;
  s.planner = "test-straight,mrrt";
  s.threads = 1;
  const auto e = raceEntrants(registry(), s);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].planner, "test-straight");
  EXPECT_EQ(e[1].planner, "mrrt");
  EXPECT_EQ(e[1].seed, s.seed + 1);
}

// Whoever wins a race, solving again with the winner's planner and seed on one thread gives
// the same path: the record of a raced run is enough to replay it.
TEST(Portfolio, ARacedRunIsReplayedByItsWinnersPlannerAndSeed) {
  const auto problem = buildSolveProblem(exampleCell("pick-place"), 300, 3);
  for (const std::string planner : {"auto", "mrrt"}) {
    SolveSettings raced;
    raced.planner = planner;
    raced.threads = 3;
    raced.seed = 11;
    raced.optimizer = "none";
    raced.maxIterations = 3000;
    const SolveOutcome a = solveWithSettings(registry(), problem, raced);
    ASSERT_EQ(a.status, PlannerStatus::Solved) << planner;
    ASSERT_GE(a.race.winner, 0);
    EXPECT_EQ(a.winningPlanner, a.race.entrants[a.race.winner].planner);
    EXPECT_EQ(a.winningSeed, a.race.entrants[a.race.winner].seed);

    SolveSettings replay = raced;
    replay.planner = a.winningPlanner;
    replay.seed = a.winningSeed;
    replay.threads = 1;
    const SolveOutcome b = solveWithSettings(registry(), problem, replay);
    ASSERT_EQ(b.status, PlannerStatus::Solved);
    ASSERT_EQ(b.path->numSegments(), a.path->numSegments()) << planner;
    for (std::size_t k = 0; k < a.path->numSegments(); ++k) {
      EXPECT_EQ(b.path->segment(k)->transition(), a.path->segment(k)->transition());
      EXPECT_TRUE(b.path->segment(k)->end().isApprox(a.path->segment(k)->end(), 1e-12)) << k;
    }
  }
}

}  // namespace
}  // namespace afford
