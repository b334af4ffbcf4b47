// The project-file commands of the real `afford` executable on real .afford files: example,
// info, solve (stored runs), runs, export, render, check, bench, import; exit statuses; a
// solve cancelled with Ctrl-C; and writers killed with SIGKILL while solving or writing.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "afford/io/srdf.hpp"
#include "afford/storage/project_database.hpp"
#include "cli_runner.hpp"

namespace afford {
namespace {

namespace fs = std::filesystem;

using test::CliRun;

CliRun afford(const std::string& args) {
  return test::runAfford(args);
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// A fresh folder per test, removed at the end.
class ProjectCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("afford_cli_") + info->name() + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  /// A project of a built-in example (exit status checked).
  std::string project(const std::string& example) {
    const std::string file = path(example + ".afford");
    const CliRun r = afford("example " + example + " -o " + file);
    EXPECT_EQ(r.status, 0) << r.out;
    return file;
  }
  nlohmann::json runsOf(const std::string& file) {
    const CliRun r = afford("runs " + file + " --json");
    EXPECT_EQ(r.status, 0) << r.out;
    return nlohmann::json::parse(r.out);
  }
  fs::path dir_;
};

TEST_F(ProjectCli, ExampleWritesAProjectThatInfoDescribes) {
  const std::string file = project("pick-place");
  const CliRun info = afford("info " + file + " --json");
  ASSERT_EQ(info.status, 0) << info.out;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["cell"]["name"], "pick-place");
  ASSERT_EQ(j["models"].size(), 3u);
  EXPECT_EQ(j["graph"]["states"], 25);
  EXPECT_EQ(j["graph"]["transitions"], 61);
  EXPECT_TRUE(j["runs"].empty());
  EXPECT_EQ(j["settings"]["planner"], "mrrt");
  // The text form names every model; an existing file is not overwritten without --force.
  const CliRun text = afford("info " + file);
  EXPECT_NE(text.out.find("arm"), std::string::npos) << text.out;
  const CliRun again = afford("example pick-place -o " + file);
  EXPECT_EQ(again.status, 2) << again.out;
  EXPECT_NE(again.out.find(file), std::string::npos) << again.out;
  EXPECT_EQ(afford("example pick-place -o " + file + " --force").status, 0);
}

TEST_F(ProjectCli, SolveStoresEveryRunAndLeavesEarlierOnesUntouched) {
  const std::string file = project("pick-place");
  const CliRun first = afford("solve " + file + " --seed 1 --acm-samples 300 --json");
  ASSERT_EQ(first.status, 0) << first.out;
  EXPECT_EQ(nlohmann::json::parse(first.out)["run"], 1);
  const std::string json1 = path("run1.json");
  ASSERT_EQ(afford("export " + file + " --run 1 --format json -o " + json1).status, 0);
  const std::string before = readFile(json1);

  const CliRun second = afford("solve " + file + " --seed 2 --acm-samples 300");
  ASSERT_EQ(second.status, 0) << second.out;
  EXPECT_NE(second.out.find("stored as run 2"), std::string::npos) << second.out;
  const CliRun unsolved = afford("solve " + file + " --max-iterations 1 --acm-samples 100");
  EXPECT_EQ(unsolved.status, 3) << unsolved.out;

  const auto runs = runsOf(file);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0]["status"], "solved");
  EXPECT_EQ(runs[1]["status"], "solved");
  EXPECT_EQ(runs[1]["seed"], 2);
  EXPECT_EQ(runs[2]["status"], "iteration-limit");
  EXPECT_FALSE(runs[2]["has_trajectory"].get<bool>());
  ASSERT_EQ(afford("export " + file + " --run 1 --format json -o " + json1).status, 0);
  EXPECT_EQ(readFile(json1), before);
  EXPECT_EQ(afford("check " + file).status, 0);
}

// A raced solve records which planner and seed won; solving with those on one thread gives
// the same path (the stored trajectories are equal).
TEST_F(ProjectCli, ARacedRunRecordsItsWinnerAndIsReplayedByIt) {
  const std::string file = project("pick-place");
  const CliRun raced = afford("solve " + file +
                              " --planner auto --threads 3 --seed 5 --max-iterations 3000 "
                              "--acm-samples 300 --json");
  ASSERT_EQ(raced.status, 0) << raced.out;
  const auto j = nlohmann::json::parse(raced.out);
  ASSERT_TRUE(j.contains("winner")) << raced.out;
  const std::string planner = j["winner"]["planner"];
  const std::uint64_t seed = j["winner"]["seed"];
  EXPECT_GE(seed, 5u);
  EXPECT_LE(seed, 7u);
  ASSERT_EQ(j["race"].size(), 3u);
  const auto runs = runsOf(file);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]["planner"], "auto");
  EXPECT_EQ(runs[0]["winner"]["planner"], planner);
  EXPECT_EQ(runs[0]["winner"]["seed"], seed);

  const CliRun replay =
      afford("solve " + file + " --planner " + planner + " --seed " + std::to_string(seed) +
             " --threads 1 --max-iterations 3000 --acm-samples 300");
  ASSERT_EQ(replay.status, 0) << replay.out;
  const auto db = storage::ProjectDatabase::open(file);
  const storage::RunRecord a = db.loadRun(1), b = db.loadRun(2);
  ASSERT_TRUE(a.trajectory && b.trajectory);
  ASSERT_EQ(a.trajectory->size(), b.trajectory->size());
  for (std::size_t k = 0; k < a.trajectory->size(); ++k)
    ASSERT_TRUE(a.trajectory->configurations[k].isApprox(b.trajectory->configurations[k], 1e-9))
        << "sample " << k;
  EXPECT_EQ(b.winningPlanner, planner);
  EXPECT_EQ(b.winningSeed, std::optional<std::uint64_t>(seed));
}

TEST_F(ProjectCli, ExportWritesEachFormat) {
  const std::string file = project("pick-place");
  ASSERT_EQ(afford("solve " + file + " --acm-samples 300").status, 0);

  const std::string json = path("t.json");
  ASSERT_EQ(afford("export " + file + " --format json -o " + json).status, 0);
  const auto j = nlohmann::json::parse(readFile(json));
  EXPECT_EQ(j["format"], "afford-trajectory");
  const std::size_t nq = j["coordinates"].size();
  EXPECT_EQ(nq, 14u);
  ASSERT_FALSE(j["samples"].empty());
  double last = -1.0;
  for (const auto& s : j["samples"]) {
    EXPECT_GE(s["time"].get<double>(), last);
    last = s["time"].get<double>();
    EXPECT_EQ(s["q"].size(), nq);
  }
  EXPECT_NEAR(last, j["duration"].get<double>(), 1e-9);
  EXPECT_GE(j["events"].size(), 2u);

  const std::string csv = path("t.csv");
  ASSERT_EQ(afford("export " + file + " --format csv -o " + csv).status, 0);
  std::istringstream lines(readFile(csv));
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(std::count(header.begin(), header.end(), ',') + 1, static_cast<long>(nq + 3)) << header;
  EXPECT_TRUE(fs::exists(path("t.events.csv")));

  const std::string srdf = path("box.srdf");
  ASSERT_EQ(afford("export " + file + " --format srdf --part box -o " + srdf).status, 0);
  const SemanticDescription box = parseSrdfString(readFile(srdf), srdf);
  EXPECT_EQ(box.handles.size(), 6u);
  const CliRun ambiguous = afford("export " + file + " --format srdf -o " + srdf);
  EXPECT_EQ(ambiguous.status, 2) << ambiguous.out;
  EXPECT_NE(ambiguous.out.find("--part"), std::string::npos) << ambiguous.out;

  const std::string dot = path("g.dot");
  ASSERT_EQ(afford("export " + file + " --format dot -o " + dot).status, 0);
  EXPECT_NE(readFile(dot).find("digraph"), std::string::npos);

  const CliRun noRun = afford("export " + file + " --run 99 --format json -o " + json);
  EXPECT_EQ(noRun.status, 2) << noRun.out;
  EXPECT_NE(noRun.out.find("99"), std::string::npos) << noRun.out;
  const CliRun badFormat = afford("export " + file + " --format xml -o " + json);
  EXPECT_EQ(badFormat.status, 2) << badFormat.out;
}

TEST_F(ProjectCli, RenderShowsTheSolutionMoving) {
  const std::string file = project("pick-place");
  const CliRun noRun = afford("render " + file + " --at 1 -o " + path("x.png"));
  EXPECT_EQ(noRun.status, 2) << noRun.out;
  EXPECT_NE(noRun.out.find("no solved run"), std::string::npos) << noRun.out;
  ASSERT_EQ(afford("solve " + file + " --acm-samples 300").status, 0);
  const std::string start = path("start.png"), middle = path("middle.png"),
                    sheet = path("sheet.png");
  ASSERT_EQ(afford("render " + file + " --at 0 --size 160x120 -o " + start).status, 0);
  const CliRun mid = afford("render " + file + " --at 8 --size 160x120 -o " + middle);
  ASSERT_EQ(mid.status, 0) << mid.out;
  EXPECT_NE(mid.out.find("run 1 at 8"), std::string::npos) << mid.out;
  EXPECT_EQ(readFile(start).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_NE(readFile(start), readFile(middle));  // the arm moved
  const CliRun frames = afford("render " + file + " --frames 4 --size 320x240 -o " + sheet);
  ASSERT_EQ(frames.status, 0) << frames.out;
  EXPECT_NE(frames.out.find("4 frames of run 1"), std::string::npos) << frames.out;
}

TEST_F(ProjectCli, BadFilesGetAClearMessageAndStatusTwo) {
  const std::string garbage = path("garbage.afford");
  {
    std::ofstream out(garbage, std::ios::binary);
    std::mt19937 rng(5);
    for (int i = 0; i < 8192; ++i) out.put(static_cast<char>(rng() & 0xff));
  }
  for (const std::string command : {"info", "runs", "check", "solve"}) {
    const CliRun r = afford(command + " " + garbage);
    EXPECT_EQ(r.status, 2) << command << ": " << r.out;
    EXPECT_NE(r.out.find(garbage), std::string::npos) << command << ": " << r.out;
  }
  const std::string file = project("drawer");
  const std::string content = readFile(file);
  const std::string truncated = path("truncated.afford");
  std::ofstream(truncated, std::ios::binary) << content.substr(0, content.size() / 3);
  const CliRun t = afford("check " + truncated);
  EXPECT_EQ(t.status, 2) << t.out;
  const CliRun missing = afford("info " + path("none.afford"));
  EXPECT_EQ(missing.status, 2) << missing.out;
  EXPECT_NE(missing.out.find("none.afford"), std::string::npos) << missing.out;
  const CliRun neither = afford("solve");
  EXPECT_EQ(neither.status, 2) << neither.out;
}

TEST_F(ProjectCli, BenchReportsTheTableAndWritesCsv) {
  const std::string csv = path("bench.csv");
  const CliRun r =
      afford("bench --example drawer --seeds 3 --time-limit 20 --acm-samples 300 --csv " + csv);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("success"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("e_foliation"), std::string::npos) << r.out;
  std::istringstream lines(readFile(csv));
  int rows = 0;
  for (std::string line; std::getline(lines, line);) ++rows;
  EXPECT_EQ(rows, 4);  // header + 3 seeds
}

TEST_F(ProjectCli, PluginsAndHelpForEveryCommand) {
  const CliRun plugins = afford("plugins --json");
  ASSERT_EQ(plugins.status, 0) << plugins.out;
  const auto j = nlohmann::json::parse(plugins.out);
  bool mrrt = false;
  for (const auto& p : j["planners"])
    if (p["name"] == "mrrt") mrrt = !p["parameters"].empty();
  EXPECT_TRUE(mrrt) << plugins.out;
  for (const char* command : {"example", "import", "info", "graph", "solve", "runs", "export",
                              "render", "bench", "plugins", "check", "inspect"}) {
    const CliRun help = afford(std::string(command) + " --help");
    EXPECT_EQ(help.status, 0) << command << ": " << help.out;
  }
}

pid_t spawn(const std::vector<std::string>& args) {
  return test::spawnAfford(args);
}

TEST_F(ProjectCli, CtrlCCancelsTheSolveAndStoresTheRunAsCancelled) {
  const std::string file = project("flip-crossed");
  const pid_t pid = spawn({"solve", file, "--time-limit", "120", "--acm-samples", "300", "--param",
                           "leaf_tracking=false"});
  ASSERT_GT(pid, 0);
  // Let it get into the solve (its run is then recorded as running).
  for (int k = 0; k < 200; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto runs = runsOf(file);
    if (!runs.empty()) break;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGINT);
  int raw = 0;
  waitpid(pid, &raw, 0);
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 3);
  const auto runs = runsOf(file);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]["status"], "cancelled");
  EXPECT_EQ(afford("check " + file).status, 0);
}

// DESIGN §5: a run being written when the process dies is seen as interrupted, never
// half-stored; earlier runs stay intact. 20 writers killed at seeded random moments between
// their start and the end of their write.
TEST_F(ProjectCli, KilledWritersLeaveACheckedFileWithEarlierRunsIntact) {
  // flip-crossed seed 3 solves in about 2 s (no optimizer), so kills land before, during and
  // after its solve and write; without leaf tracking it never solves: those land mid-solve.
  const std::string file = project("flip-crossed");
  ASSERT_EQ(afford("solve " + file + " --seed 3 --acm-samples 300 --optimizer none").status, 0);
  const std::string reference = path("run1.json"), now = path("now.json");
  const CliRun exported = afford("export " + file + " --run 1 --format json -o " + reference);
  ASSERT_EQ(exported.status, 0) << exported.out;
  const std::string run1 = readFile(reference);
  ASSERT_EQ(test::exportedRunJson(file, 1), run1);  // the same bytes as the command writes

  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> delayMs(0, 3000);
  int interrupted = 0, completed = 0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::string> args = {"solve",         file,  "--seed",      "3",
                                     "--acm-samples", "300", "--optimizer", "none"};
    if (trial % 2) args.insert(args.end(), {"--param", "leaf_tracking=false"});
    const pid_t pid = spawn(args);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delayMs(rng)));
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    // The storage checks of `afford check` after every kill (its task diagnostics take
    // seconds; the whole command runs at the end).
    ASSERT_EQ(test::storageFindings(file), "") << "trial " << trial;
    ASSERT_EQ(test::exportedRunJson(file, 1), run1) << "trial " << trial;
  }
  ASSERT_EQ(afford("export " + file + " --run 1 --format json -o " + now).status, 0);
  EXPECT_EQ(readFile(now), run1);
  // Opening read-write marks the dead writers' runs; every run is either complete or
  // interrupted, none half-stored.
  ASSERT_EQ(afford("solve " + file + " --acm-samples 300 --seed 3 --optimizer none").status, 0);
  const auto runs = runsOf(file);
  for (const auto& r : runs) {
    const std::string status = r["status"];
    EXPECT_TRUE(status == "solved" || status == "interrupted") << r.dump();
    if (status == "interrupted") ++interrupted;
    if (status == "solved") {
      ++completed;
      EXPECT_TRUE(r["has_trajectory"].get<bool>()) << r.dump();
    }
  }
  std::cout << "20 killed writers: " << interrupted << " runs interrupted, " << completed - 2
            << " completed before the kill\n";
  EXPECT_EQ(afford("check " + file).status, 0);
}

TEST_F(ProjectCli, ImportsASceneOfThirdPartyModels) {
  AFFORD_REQUIRE_SHARED_DATA(data);
  const std::string scene = std::string(AFFORD_SOURCE_DIR) + "/docs/examples/ur5-box.yaml";
  const std::string file = path("ur5-box.afford");
  const CliRun r = afford("import " + scene + " -o " + file + " --package-path " + data.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const CliRun info = afford("info " + file + " --json");
  ASSERT_EQ(info.status, 0) << info.out;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["models"].size(), 3u);
  int meshes = 0;
  for (const auto& m : j["models"]) meshes += m["meshes"].get<int>();
  EXPECT_GT(meshes, 0);  // the UR5's meshes are stored in the file
  EXPECT_EQ(afford("check " + file).status, 0);
}

TEST_F(ProjectCli, ImportNamesAMissingModelFile) {
  const std::string scene = path("bad.yaml");
  std::ofstream(scene) << "name: bad\nrobots:\n  - name: arm\n    urdf: missing/arm.urdf\n";
  const CliRun r = afford("import " + scene + " -o " + path("bad.afford"));
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("missing/arm.urdf"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("bad.afford")));
}

}  // namespace
}  // namespace afford
