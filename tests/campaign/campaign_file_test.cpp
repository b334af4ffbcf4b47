// The campaign file: task expansion (grids, seeds, optimizers), defaults, and errors that name
// the file, the line and the key, with the closest valid key for a typo.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "afford/campaign/campaign.hpp"
#include "afford/cell/examples.hpp"
#include "afford/io/import_error.hpp"

namespace afford::campaign {
namespace {

Campaign parse(const std::string& text) {
  return parseCampaignString(text, "bench.yaml", std::filesystem::temp_directory_path());
}

// The ImportError of parsing `text`; fails the test when it parses.
ImportError errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const ImportError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return ImportError("", 0, "", "");
}

TEST(CampaignFile, GridExpandsIntoOneConfigurationPerPoint) {
  const Campaign c = parse(
      "problems:\n"
      "  - example: pick-place\n"
      "planners:\n"
      "  - planner: mrrt\n"
      "    parameters: {goal_bias: 0.1}\n"
      "    grid:\n"
      "      range: [0.1, 0.2, 0.3]\n"
      "      level_set_probability: [0.25, 1.0]\n"
      "seeds: 4\n");
  ASSERT_EQ(c.planners.size(), 6u);
  // The first grid key varies slowest; fixed parameters come first.
  EXPECT_EQ(c.planners[0].label, "mrrt[range=0.1,level_set_probability=0.25]");
  EXPECT_EQ(c.planners[1].label, "mrrt[range=0.1,level_set_probability=1.0]");
  EXPECT_EQ(c.planners[5].label, "mrrt[range=0.3,level_set_probability=1.0]");
  EXPECT_EQ(c.planners[5].parameters,
            (std::vector<std::string>{"goal_bias=0.1", "range=0.3", "level_set_probability=1.0"}));
  EXPECT_EQ(c.seeds, (std::vector<std::uint64_t>{1, 2, 3, 4}));
  ASSERT_EQ(c.optimizers.size(), 1u);
  EXPECT_EQ(c.optimizers[0].optimizer, "none");
  EXPECT_EQ(c.taskCount(), 1u * 6u * 1u * 4u);
  EXPECT_EQ(c.name, "bench");
  EXPECT_EQ(c.resultsDir.filename(), "bench.results");
}

TEST(CampaignFile, SeedFormsOptimizersAndLimits) {
  const Campaign c = parse(
      "name: sweep\n"
      "results: out/here\n"
      "problems: [{example: drawer}]\n"
      "planners: [{planner: mrrt, name: base}]\n"
      "optimizers: [none, {optimizer: shortcut, parameters: {passes: 3}}]\n"
      "seeds: {first: 100, count: 3}\n"
      "time_limit: 2.5\n"
      "max_iterations: 500\n"
      "threads: 2\n"
      "acm_samples: 0\n"
      "memory_mb: 1500\n");
  EXPECT_EQ(c.seeds, (std::vector<std::uint64_t>{100, 101, 102}));
  ASSERT_EQ(c.optimizers.size(), 2u);
  EXPECT_EQ(c.optimizers[1].optimizer, "shortcut");
  EXPECT_EQ(c.optimizers[1].parameters, (std::vector<std::string>{"passes=3"}));
  EXPECT_EQ(c.planners[0].label, "base");
  EXPECT_DOUBLE_EQ(c.timeLimit, 2.5);
  EXPECT_EQ(c.maxIterations, 500);
  EXPECT_EQ(c.threads, 2);
  EXPECT_EQ(c.acmSamples, 0);
  EXPECT_EQ(c.memoryMb, 1500);
  EXPECT_EQ(c.resultsDir.filename(), "here");
  EXPECT_EQ(
      parse("problems: [{example: drawer}]\nplanners: [{planner: mrrt}]\nseeds: [7, 3]\n").seeds,
      (std::vector<std::uint64_t>{7, 3}));
}

TEST(CampaignFile, ExampleAllListsEveryBuiltInExample) {
  const Campaign c = parse("problems: [{example: all}]\nplanners: [{planner: mrrt}]\nseeds: 1\n");
  ASSERT_EQ(c.problems.size(), listExamples().size());
  for (std::size_t i = 0; i < c.problems.size(); ++i) {
    EXPECT_EQ(c.problems[i].name, listExamples()[i].name);
    EXPECT_EQ(c.problems[i].kind, ProblemKind::Example);
  }
}

TEST(CampaignFile, ProjectAndSceneProblemsAreHashedByContent) {
  const auto dir = std::filesystem::temp_directory_path() / "afford_campaign_file_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a.afford") << "first bytes";
  std::ofstream(dir / "b.yaml") << "other bytes";
  const std::string text =
      "problems:\n  - project: a.afford\n  - scene: b.yaml\n    name: scene-b\n"
      "planners: [{planner: mrrt}]\nseeds: 1\n";
  const Campaign c = parseCampaignString(text, "c.yaml", dir);
  ASSERT_EQ(c.problems.size(), 2u);
  EXPECT_EQ(c.problems[0].name, "a");
  EXPECT_EQ(c.problems[0].kind, ProblemKind::Project);
  EXPECT_EQ(c.problems[0].source, (dir / "a.afford").string());
  EXPECT_EQ(c.problems[1].name, "scene-b");
  EXPECT_EQ(c.problems[0].contentKey.size(), 64u);
  EXPECT_NE(c.problems[0].contentKey, c.problems[1].contentKey);
  std::ofstream(dir / "a.afford") << "edited bytes";
  EXPECT_NE(parseCampaignString(text, "c.yaml", dir).problems[0].contentKey,
            c.problems[0].contentKey);
  std::filesystem::remove_all(dir);
}

TEST(CampaignFile, TypoNamesLineKeyAndClosestKey) {
  const ImportError e = errorOf(
      "problems: [{example: drawer}]\n"
      "planners: [{planner: mrrt}]\n"
      "tme_limit: 3\n"
      "seeds: 1\n");
  EXPECT_EQ(e.file(), "bench.yaml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.element(), "tme_limit");
  EXPECT_NE(std::string(e.what()).find("did you mean 'time_limit'"), std::string::npos) << e.what();
}

TEST(CampaignFile, BadValuesAreErrorsAtTheirLine) {
  struct Case {
    std::string text;
    int line;
    std::string element, phrase;
  };
  const std::string head = "problems: [{example: drawer}]\nplanners: [{planner: mrrt}]\n";
  const std::vector<Case> cases = {
      {head + "seeds: 0\n", 3, "seeds", "between 1 and"},
      {head + "seeds: [1, 2, 1]\n", 3, "seeds[2]", "listed twice"},
      {head + "seeds: 2\ntime_limit: -1\n", 4, "time_limit", "positive"},
      {head + "seeds: 2\nthreads: 0\n", 4, "threads", "at least 1"},
      {"problems:\n  - example: drawr\nplanners: [{planner: mrrt}]\nseeds: 1\n", 2,
       "problems[0].example", "did you mean 'drawer'"},
      {"problems:\n  - example: drawer\n  - example: drawer\nplanners: [{planner: mrrt}]\n"
       "seeds: 1\n",
       3, "problems[1]", "already listed at line 2"},
      {"problems:\n  - project: no/such/file.afford\nplanners: [{planner: mrrt}]\nseeds: 1\n", 2,
       "problems[0].project", "cannot read"},
      {"problems: [{example: drawer}]\nplanners:\n  - planner: mrrt\n    grid: {goal_bias: []}\n"
       "seeds: 1\n",
       4, "planners[0].grid.goal_bias", "empty"},
      {"problems: [{example: drawer}]\nplanners:\n  - planner: mrrt\n    parameters: {a: 1}\n"
       "    grid: {a: [1, 2]}\nseeds: 1\n",
       5, "planners[0].grid.a", "both in parameters and in grid"},
      {"problems: [{example: drawer}]\nseeds: 1\n", 1, "", "no 'planners'"},
      {head + "seeds: 1\nthreads: [1\n", 5, "", "YAML syntax error"},  // at the end of input
  };
  for (const Case& c : cases) {
    const ImportError e = errorOf(c.text);
    EXPECT_EQ(e.line(), c.line) << c.text << e.what();
    EXPECT_EQ(e.element(), c.element) << c.text << e.what();
    EXPECT_NE(std::string(e.what()).find(c.phrase), std::string::npos) << e.what();
  }
}

TEST(CampaignFile, MissingFileNamesIt) {
  try {
    loadCampaignFile("/no/such/campaign.yaml");
    FAIL() << "no error";
  } catch (const ImportError& e) {
    EXPECT_EQ(e.file(), "/no/such/campaign.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace afford::campaign
