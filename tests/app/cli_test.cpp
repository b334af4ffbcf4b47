// Runs the real `afford` executable and checks its output and exit status.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/io/urdf.hpp"
#include "afford/planning/problem_builder.hpp"
#include "cli_runner.hpp"

namespace afford {
namespace {

using test::CliRun;

CliRun run(const std::string& args) {
  return test::runAfford(args);
}

TEST(Cli, InspectExampleAsJsonDescribesTheBuiltModel) {
  const CliRun r = run("inspect --example pick-place --json --acm-samples 200 --samples 100");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const Cell cell = buildCell(exampleCell("pick-place"), ImportOptions());
  EXPECT_EQ(j["nq"].get<int>(), cell.model->nq);
  EXPECT_EQ(j["nv"].get<int>(), cell.model->nv);
  EXPECT_EQ(j["parts"].size(), cell.model->parts.size());
  EXPECT_EQ(j["joints"].size(), cell.model->joints.size() - 1);
  EXPECT_EQ(j["collision"]["geometries"].get<int>(),
            static_cast<int>(cell.model->collisionGeometries.size()));
  EXPECT_FALSE(j["collision"]["initial"]["collision"].get<bool>())
      << j["collision"]["initial"].dump();
  const auto& random = j["collision"]["random"];
  EXPECT_EQ(random["samples"].get<int>(), 100);
  EXPECT_LE(random["collision_free"].get<int>(), 100);
}

TEST(Cli, InspectIsDeterministicForASeed) {
  const CliRun a = run("inspect --example pick-place --json --acm-samples 300 --seed 4");
  const CliRun b = run("inspect --example pick-place --json --acm-samples 300 --seed 4");
  ASSERT_EQ(a.status, 0) << a.out;
  EXPECT_EQ(a.out, b.out);
}

TEST(Cli, TextSummaryNamesEveryPart) {
  const CliRun r = run("inspect --example pick-place --acm-samples 100 --samples 10");
  ASSERT_EQ(r.status, 0) << r.out;
  const Cell cell = buildCell(exampleCell("pick-place"), ImportOptions());
  for (const Part& p : cell.model->parts)
    EXPECT_NE(r.out.find(p.prefix), std::string::npos) << p.prefix;
  EXPECT_NE(r.out.find("Collision"), std::string::npos);
}

TEST(Cli, ExampleListMatchesTheLibrary) {
  const CliRun r = run("example --list");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const auto& e : listExamples()) EXPECT_NE(r.out.find(e.name), std::string::npos);
}

TEST(Cli, BadInputExitsWithStatusTwoAndNamesIt) {
  const CliRun unknown = run("inspect --example no-such-cell");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.out.find("no-such-cell"), std::string::npos) << unknown.out;
  EXPECT_NE(unknown.out.find("pick-place"), std::string::npos) << unknown.out;

  const CliRun missing = run("inspect /nonexistent/robot.urdf");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.out.find("/nonexistent/robot.urdf"), std::string::npos) << missing.out;

  const auto dir = std::filesystem::temp_directory_path() / "afford_cli_test";
  std::filesystem::create_directories(dir);
  const auto bad = dir / "broken.urdf";
  std::ofstream(bad) << "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n";
  const CliRun malformed = run("inspect " + bad.string());
  EXPECT_EQ(malformed.status, 2);
  EXPECT_NE(malformed.out.find(bad.string()), std::string::npos) << malformed.out;

  const CliRun noArgs = run("inspect");
  EXPECT_EQ(noArgs.status, 2) << noArgs.out;
  const CliRun badRoot = run("inspect " + bad.string() + " --root sideways");
  EXPECT_EQ(badRoot.status, 2) << badRoot.out;
}

TEST(Cli, InspectsARealRobotFromSharedData) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const auto robots = data / "example-robot-data/robots/ur_description";
  const CliRun r = run("inspect " + (robots / "urdf/ur5_gripper.urdf").string() + " --srdf " +
                       (robots / "srdf/ur5_gripper.srdf").string() + " --package-path " +
                       data.string() + " --json --acm-samples 200 --samples 50");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["nq"].get<int>(), 6);
  ASSERT_EQ(j["grippers"].size(), 1u);
  EXPECT_EQ(j["grippers"][0]["name"].get<std::string>(), "ur5/gripper");
}

TEST(Cli, GraphPrintsEveryStateAndWritesDot) {
  ProblemOptions o;
  o.computeAcm = false;
  const auto problem = buildProblem(exampleCell("pick-place"), ImportOptions(), o);
  const CliRun r = run("graph --example pick-place");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const State& s : problem->graph->states())
    EXPECT_NE(r.out.find(s.name), std::string::npos) << s.name;

  const auto dir = std::filesystem::temp_directory_path() / "afford_cli_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "pick-place.dot";
  std::filesystem::remove(file);
  const CliRun dot = run("graph --example pick-place --dot " + file.string());
  ASSERT_EQ(dot.status, 0) << dot.out;
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("digraph", 0), 0u) << text.substr(0, 80);

  const CliRun unknown = run("graph --example no-such-cell");
  EXPECT_EQ(unknown.status, 2) << unknown.out;
  EXPECT_NE(unknown.out.find("no-such-cell"), std::string::npos) << unknown.out;
  EXPECT_EQ(run("graph").status, 2);
}

}  // namespace
}  // namespace afford

namespace afford {
namespace {

TEST(Cli, SolvesTheMainJobAndReportsIt) {
  const CliRun r = run("solve --example pick-place --seed 1 --acm-samples 300 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["solved"].get<bool>());
  EXPECT_EQ(j["planner"].get<std::string>(), "mrrt");
  EXPECT_GT(j["statistics"]["iterations"].get<int>(), 0);
  const auto& path = j["path"];
  EXPECT_LE(path["optimized_length"].get<double>(), path["length"].get<double>() + 1e-9);
  EXPECT_GT(path["duration"].get<double>(), 0.0);
  ASSERT_FALSE(path["states"].empty());
  EXPECT_EQ(path["states"].front().get<std::string>(), "free");
  EXPECT_EQ(path["states"].back().get<std::string>(), "free");
  // A grasp and a release at least.
  EXPECT_GE(path["gripper_events"].get<int>(), 2);
}

TEST(Cli, NotSolvedWithinTheLimitExitsThree) {
  const CliRun r = run("solve --example stack --max-iterations 1 --acm-samples 100");
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find("iteration limit"), std::string::npos) << r.out;
}

TEST(Cli, PlannersListsThePluginsAndTheirParameters) {
  const CliRun r = run("planners");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("mrrt"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shortcut"), std::string::npos) << r.out;
  const CliRun bad = run("solve --example pick-place --planner nope");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("mrrt"), std::string::npos) << bad.out;
  const CliRun badParam = run("solve --example pick-place --param nonsense=1");
  EXPECT_EQ(badParam.status, 2) << badParam.out;
  EXPECT_NE(badParam.out.find("nonsense"), std::string::npos) << badParam.out;
}

TEST(Cli, RenderWritesAPngOfTheExample) {
  const auto out = std::filesystem::temp_directory_path() / "afford-cli-render-test.png";
  std::filesystem::remove(out);
  const CliRun r = run("render --example pick-place --size 160x120 --view top -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  ASSERT_TRUE(std::filesystem::exists(out)) << r.out;
  std::ifstream in(out, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 33u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  // Width and height, big-endian, right after the IHDR type.
  EXPECT_EQ(bytes.substr(16, 8), std::string("\0\0\0\xa0\0\0\0\x78", 8));
  std::filesystem::remove(out);
}

TEST(Cli, RenderRejectsABadSizeOrOutputWithStatusTwo) {
  const CliRun size = run("render --example pick-place --size 800by600 -o /tmp/afford-unused.png");
  EXPECT_EQ(size.status, 2) << size.out;
  EXPECT_NE(size.out.find("800by600"), std::string::npos) << size.out;
  const CliRun zero = run("render --example pick-place --size 0x600 -o /tmp/afford-unused.png");
  EXPECT_EQ(zero.status, 2) << zero.out;
  const CliRun output = run("render --example pick-place --size 32x32 -o /nonexistent-dir/x.png");
  EXPECT_EQ(output.status, 2) << output.out;
  EXPECT_NE(output.out.find("/nonexistent-dir/x.png"), std::string::npos) << output.out;
  const CliRun view = run("render --example pick-place --view diagonal -o /tmp/afford-unused.png");
  EXPECT_EQ(view.status, 2) << view.out;
  EXPECT_NE(view.out.find("diagonal"), std::string::npos) << view.out;
  EXPECT_FALSE(std::filesystem::exists("/tmp/afford-unused.png"));
}

}  // namespace
}  // namespace afford
