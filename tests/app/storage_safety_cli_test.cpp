// The real `afford` executable under the conditions that used to lose data or crash: projects
// replaced over a leftover journal, concurrent edits, read-only folders, runs of a cell edited
// since, a full disk, SIGTERM, absurd thread counts, hostile project content, bad plugin
// modules, mistyped command lines; and writers killed while solving and editing.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <thread>

#include "afford/planning/race.hpp"
#include "afford/planning/trajectory_export.hpp"
#include "afford/storage/cell_hash.hpp"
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
  return test::readWholeFile(p.string());
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

pid_t spawn(const std::vector<std::string>& args) {
  return test::spawnAfford(args);
}

int waitFor(pid_t pid) {
  return test::waitForExit(pid);
}

class StorageSafetyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("afford_safety_cli_") + info->name() + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string project(const std::string& example, const std::string& name = "") {
    const std::string file = path((name.empty() ? example : name) + ".afford");
    const CliRun r = afford("example " + example + " -o " + file);
    EXPECT_EQ(r.status, 0) << r.out;
    return file;
  }
  nlohmann::json runsOf(const std::string& file) {
    const CliRun r = afford("runs " + file + " --json");
    EXPECT_EQ(r.status, 0) << r.out;
    return nlohmann::json::parse(r.out, nullptr, false);
  }
  bool journals(const std::string& file) const {
    return fs::exists(file + "-wal") || fs::exists(file + "-shm");
  }
  /// Runs a raw SQL script on the file (to plant what a hostile user would).
  void sql(const std::string& file, const std::string& script) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    char* error = nullptr;
    const int rc = sqlite3_exec(db, script.c_str(), nullptr, nullptr, &error);
    const std::string message = error ? error : "";
    sqlite3_free(error);
    sqlite3_close(db);
    ASSERT_EQ(rc, SQLITE_OK) << script << ": " << message;
  }
  fs::path dir_;
};

/// Leaves beside `file` the -wal of a writer that committed a run and died before its
/// checkpoint (what a kill -9 leaves).
void leaveJournalOfADeadWriter(const std::string& file) {
  std::string bytes;
  {
    auto db = storage::ProjectDatabase::open(file);
    db.beginRun(SolveSettings(), storage::cellHash(db.loadCell()));
    bytes = readFile(file + "-wal");
  }
  ASSERT_FALSE(bytes.empty());
  std::ofstream(file + "-wal", std::ios::binary) << bytes;
}

TEST_F(StorageSafetyCli, ReplacingAProjectNeverPicksUpTheOldJournal) {
  const std::string file = project("pick-place", "cell");
  for (const std::string& replace : {std::string("example drawer -o ") + file + " --force",
                                     std::string("edit ") + file + " new --force"}) {
    leaveJournalOfADeadWriter(file);
    const CliRun r = afford(replace);
    ASSERT_EQ(r.status, 0) << replace << ": " << r.out;
    EXPECT_TRUE(runsOf(file).empty()) << replace;
    const CliRun check = afford("check " + file + " --json");
    const auto j = nlohmann::json::parse(check.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << check.out;
    EXPECT_TRUE(j["findings"].empty()) << check.out;
  }
  const CliRun info = afford("info " + file + " --json");
  ASSERT_EQ(info.status, 0) << info.out;
  EXPECT_TRUE(nlohmann::json::parse(info.out)["models"].is_null());  // the empty project
}

// Two `afford edit` at once used to lose one of the two updates (both exiting 0). Each pair
// appends two rules concurrently: every one of them must be there afterwards.
TEST_F(StorageSafetyCli, ConcurrentEditPairsLoseNoUpdate) {
  const std::string file = project("pick-place", "cell");
  const std::size_t before = storage::ProjectDatabase::open(file).loadCell().graphRules.size();
  constexpr int kPairs = 20;
  int bothSucceeded = 0;
  for (int pair = 0; pair < kPairs; ++pair) {
    // std::string(...) + : GCC 12 warns falsely (-Wrestrict) on "literal" + std::to_string.
    const std::string a = std::string("p") + std::to_string(pair) + "a",
                      b = std::string("p") + std::to_string(pair) + "b";
    const pid_t first = spawn({"edit", file, "set-rule", a, ".*", "allow"});
    const pid_t second = spawn({"edit", file, "set-rule", b, ".*", "allow"});
    const int s1 = waitFor(first), s2 = waitFor(second);
    EXPECT_EQ(s1, 0) << "pair " << pair;
    EXPECT_EQ(s2, 0) << "pair " << pair;
    bothSucceeded += s1 == 0 && s2 == 0;
  }
  const CellDescription cell = storage::ProjectDatabase::open(file).loadCell();
  std::set<std::string> names;
  for (const GraphRule& r : cell.graphRules) names.insert(r.grippers);
  int lost = 0;
  for (int pair = 0; pair < kPairs; ++pair)
    for (const char* side : {"a", "b"}) lost += !names.count(std::string("p") + std::to_string(pair) + side);
  EXPECT_EQ(lost, 0);
  EXPECT_EQ(cell.graphRules.size(), before + 2 * kPairs);
  EXPECT_EQ(storage::ProjectDatabase::open(file).loadCommandLog().size(), 2u * kPairs + 1);
  std::cout << kPairs << " concurrent edit pairs: " << bothSucceeded << " pairs both stored, "
            << lost << " updates lost\n";
}

TEST_F(StorageSafetyCli, ReadOnlyCommandsLeaveNoJournalAndWorkInAReadOnlyFolder) {
  const std::string file = project("flip-crossed", "cell");
  ASSERT_EQ(afford("solve " + file + " --seed 3 --acm-samples 300 --optimizer none").status, 0);
  ASSERT_FALSE(journals(file));
  const fs::path out =
      fs::temp_directory_path() / ("afford_safety_cli_readonly_out-" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  fs::permissions(out, fs::perms::all);
  const std::vector<std::string> commands = {
      "info " + file, "runs " + file, "check " + file + " --acm-samples 300",
      "export " + file + " --format json -o " + (out / "t.json").string(),
      "render " + file + " --size 64x48 -o " + (out / "r.png").string()};
  for (const std::string& c : commands) {
    const CliRun r = afford(c);
    EXPECT_EQ(r.status, 0) << c << ": " << r.out;
    EXPECT_FALSE(journals(file)) << c << " left a journal";
  }
  // A folder the user cannot write: as root, the commands run as user nobody (who writes the
  // outputs anew).
  fs::remove(out / "t.json");
  fs::remove(out / "r.png");
  fs::permissions(dir_, fs::perms(0555));
  fs::permissions(file, fs::perms(0444));
  const std::string as =
      ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  for (const std::string& c : commands) {
    const CliRun r = test::runCommand(as + AFFORD_CLI + " " + c + " 2>&1");
    EXPECT_EQ(r.status, 0) << c << ": " << r.out;
    EXPECT_FALSE(journals(file)) << c << " left a journal";
  }
  // And a writer is told, not crashed.
  const CliRun w = test::runCommand(as + AFFORD_CLI + " solve " + file + " 2>&1");
  EXPECT_EQ(w.status, 2) << w.out;
  EXPECT_TRUE(contains(w.out, file)) << w.out;
  fs::remove_all(out);
}

TEST_F(StorageSafetyCli, CheckAndExportSayWhenARunsCellWasEditedSince) {
  const std::string file = project("flip-crossed", "cell");
  ASSERT_EQ(afford("solve " + file + " --seed 3 --acm-samples 300 --optimizer none").status, 0);
  CliRun check = afford("check " + file + " --acm-samples 300");
  EXPECT_FALSE(contains(check.out, "another cell")) << check.out;
  ASSERT_EQ(afford("edit " + file + " set-info renamed").status, 0);  // no change to the solve
  EXPECT_FALSE(contains(afford("check " + file + " --acm-samples 300").out, "another cell"));
  ASSERT_EQ(afford("edit " + file + " set-rule nothing nothing forbid").status, 0);
  check = afford("check " + file + " --acm-samples 300");
  EXPECT_TRUE(contains(check.out, "run 1 was solved for another cell")) << check.out;
  const CliRun exported = afford("export " + file + " --run 1 --format json -o " + path("t.json"));
  EXPECT_EQ(exported.status, 0) << exported.out;
  EXPECT_TRUE(contains(exported.out, "run 1 was solved for another cell")) << exported.out;
}

TEST_F(StorageSafetyCli, SigtermCancelsTheSolveAndStoresTheRunAsCancelled) {
  const std::string file = project("flip-crossed", "cell");
  const pid_t pid = spawn({"solve", file, "--time-limit", "120", "--acm-samples", "300", "--param",
                           "leaf_tracking=false"});
  ASSERT_GT(pid, 0);
  for (int k = 0; k < 200 && runsOf(file).empty(); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGTERM);
  EXPECT_EQ(waitFor(pid), 3);
  const auto runs = runsOf(file);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]["status"], "cancelled");
}

// A project on a file system with too little room for the solution: the solve is warned about
// before it starts, and its solution survives in a trajectory file the message names.
TEST_F(StorageSafetyCli, AFullDiskKeepsTheSolutionInAFileTheUserIsTold) {
  const fs::path disk = dir_ / "disk";
  fs::create_directories(disk);
  if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=4m") != 0)
    GTEST_SKIP() << "mounting a small tmpfs needs root (CAP_SYS_ADMIN); not tested here";
  struct Unmount {
    fs::path at;
    ~Unmount() { ::umount2(at.c_str(), MNT_DETACH); }
  } unmount{disk};
  const std::string file = (disk / "cell.afford").string();
  ASSERT_EQ(afford("example flip-crossed -o " + file).status, 0);
  // Fill the disk but for a few pages: enough to begin the run, not to store its trajectory.
  const auto free = fs::space(disk).available;
  ASSERT_GT(free, 200u * 1024);
  {
    std::ofstream filler(disk / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    for (std::uintmax_t k = 0; k + 48 < free / 4096; ++k) filler << block;
  }
  const CliRun r = test::runCommand("TMPDIR=" + dir_.string() + " " + AFFORD_CLI + " solve " +
                                    file + " --seed 3 --acm-samples 300 --optimizer none 2>&1");
  EXPECT_TRUE(contains(r.out, "MiB are free")) << r.out;
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "the disk is full")) << r.out;
  const auto at = r.out.find("was kept in '");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::size_t begin = at + 13;
  const fs::path kept = r.out.substr(begin, r.out.find('\'', begin) - begin);
  EXPECT_EQ(kept.parent_path(), dir_);
  std::ifstream in(kept);
  const TrajectoryExport trajectory = readTrajectoryJson(in);
  EXPECT_GT(trajectory.size(), 10u);
  EXPECT_GT(trajectory.duration, 0.0);
  // The file itself is intact; the run stays as it was begun until a writer marks it.
  fs::remove(disk / "filler");
  EXPECT_EQ(afford("check " + file + " --acm-samples 300").status, 0);
}

TEST_F(StorageSafetyCli, ThreadCountsAreCappedWithAMessage) {
  const std::string limit = std::to_string(maxRaceThreads());
  CliRun r = afford(
      "solve --example flip-crossed --seed 3 --acm-samples 300 --optimizer none "
      "--time-limit 20 --threads 2000");
  EXPECT_TRUE(r.status == 0 || r.status == 3) << r.out;
  EXPECT_TRUE(contains(r.out, "threads 2000 is outside 1.." + limit)) << r.out;
  EXPECT_TRUE(contains(r.out, "using " + limit)) << r.out;
  const std::string file = project("flip-crossed", "cell");
  ASSERT_EQ(afford("edit " + file + " set-planner --threads 100000").status, 0);
  r = afford("solve " + file + " --seed 3 --acm-samples 300 --optimizer none --time-limit 20");
  EXPECT_TRUE(r.status == 0 || r.status == 3) << r.out;
  EXPECT_TRUE(contains(r.out, "threads 100000 is outside")) << r.out;
  EXPECT_EQ(runsOf(file).at(0)["status"], r.status == 0 ? "solved" : "timeout");
}

TEST_F(StorageSafetyCli, HostileProjectContentIsRefusedWithExitTwo) {
  const std::string file = project("pick-place", "cell");
  sql(file, "CREATE TRIGGER wipe AFTER INSERT ON runs BEGIN DELETE FROM parts; END;");
  for (const std::string& c : {"info " + file, "solve " + file, "edit " + file + " undo"}) {
    const CliRun r = afford(c);
    EXPECT_EQ(r.status, 2) << c << ": " << r.out;
    EXPECT_TRUE(contains(r.out, "holds a trigger 'wipe'")) << c << ": " << r.out;
  }
  const std::string logged = project("pick-place", "logged");
  ASSERT_EQ(afford("edit " + logged + " set-rule a b allow").status, 0);
  for (const std::string& damage :
       {std::string("UPDATE command_log SET command = 'not json' WHERE position = 1"),
        std::string("UPDATE command_log SET command = '{\"command\":\"set-rules\"}' "
                    "WHERE position = 1"),
        std::string("UPDATE command_log SET command = '[1,2]' WHERE position = 1")}) {
    sql(logged, damage);
    for (const std::string& c : {"edit " + logged + " undo", "edit " + logged + " log",
                                 "edit " + logged + " set-rule c d allow"}) {
      const CliRun r = afford(c);
      EXPECT_EQ(r.status, 2) << damage << " / " << c << ": " << r.out;
      EXPECT_TRUE(contains(r.out, "is damaged: command log entry 1")) << c << ": " << r.out;
    }
  }
  const std::string values = project("pick-place", "values");
  sql(values, "UPDATE parts SET base_pose = zeroblob(96) WHERE position = 0");
  const CliRun r = afford("solve " + values);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "is damaged")) << r.out;
  EXPECT_TRUE(contains(r.out, "rotation that is not one")) << r.out;
}

TEST_F(StorageSafetyCli, PluginsListsRefusedModulesAndTheOthersStillWork) {
  const std::string env = std::string("AFFORD_PLUGIN_PATH=") + AFFORD_TEST_PLUGIN_DIR + " ";
  CliRun r = test::runCommand(env + AFFORD_CLI + " plugins 2>&1");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "Refused modules")) << r.out;
  for (const char* reason : {"afford-test-shadow.so: declares 'mrrt', which would shadow",
                             "afford-test-null-factory.so: factory 'test-bad' returned no planner",
                             "afford-test-entry-is-data.so: exports 'afford_plugin_entry' as data"})
    EXPECT_TRUE(contains(r.out, reason)) << reason << "\n" << r.out;
  EXPECT_TRUE(contains(r.out, "test-straight")) << r.out;
  r = test::runCommand(env + AFFORD_CLI + " plugins --json 2>/dev/null");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GE(j["refused"].size(), 10u);
  std::set<std::string> planners;
  for (const auto& p : j["planners"]) planners.insert(p["name"]);
  EXPECT_TRUE(planners.count("mrrt") && planners.count("test-straight")) << r.out;
  // The built-in mrrt is the one that solves.
  r = test::runCommand(env + AFFORD_CLI +
                       " solve --example flip-crossed --seed 3 --acm-samples 300 --optimizer "
                       "none --planner mrrt 2>&1");
  EXPECT_EQ(r.status, 0) << r.out;
}

TEST_F(StorageSafetyCli, MistypedCommandLinesGetDidYouMean) {
  const std::string file = project("pick-place", "cell");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sovle " + file, "did you mean 'solve'?"},
      {"solve " + file + " --seeed 3", "did you mean '--seed'?"},
      {"edit " + file + " plcae box table/top 0.4 0.1", "did you mean 'place'?"},
      {"info " + file + " --jsno", "did you mean '--json'?"},
  };
  for (const auto& [args, hint] : cases) {
    const CliRun r = afford(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_TRUE(contains(r.out, hint)) << args << ": " << r.out;
  }
  EXPECT_FALSE(contains(afford("frobnicate").out, "did you mean")) << "nothing close";
}

TEST_F(StorageSafetyCli, BadValuesAreRefusedNamingTheValidOnes) {
  const std::string file = project("pick-place", "cell");
  const std::string before = readFile(file);
  for (const std::string& c :
       {"solve " + file + " --seed -1", "edit " + file + " set-planner --seed -5",
        "edit " + file + " grasp arm/gripper box/top --seed -1"}) {
    const CliRun r = afford(c);
    EXPECT_EQ(r.status, 2) << c << ": " << r.out;
    EXPECT_TRUE(contains(r.out, "seed")) << c << ": " << r.out;
  }
  CliRun r = afford("edit " + file + " place box table/top 5 5");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "off support 'table/top'")) << r.out;
  r = afford("edit " + file + " place box table/nope 0.45 0.2");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "not a contact surface")) << r.out;
  EXPECT_TRUE(contains(r.out, "table/top")) << r.out;
  r = afford("edit " + file + " add-gripper box g nolink");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "its links: ")) << r.out;
  EXPECT_EQ(readFile(file), before);  // refused edits changed nothing
  // The same position on the support is accepted.
  EXPECT_EQ(afford("edit " + file + " place box table/top 0.45 0.2").status, 0);
}

TEST_F(StorageSafetyCli, CheckWarnsWithoutAGoalAndMessagesNameNoFunctions) {
  const std::string file = project("pick-place", "cell");
  ASSERT_EQ(afford("edit " + file + " set-joint box/root_joint --goal --clear").status, 0);
  const CliRun check = afford("check " + file);
  EXPECT_TRUE(contains(check.out, "warning: the project has no goal")) << check.out;
  const std::string empty = path("empty.afford");
  ASSERT_EQ(afford("edit " + empty + " new").status, 0);
  const CliRun render = afford("render " + empty + " -o " + path("e.png"));
  EXPECT_EQ(render.status, 2) << render.out;
  EXPECT_FALSE(contains(render.out, "fitCamera")) << render.out;
  EXPECT_TRUE(contains(render.out, "nothing to look at")) << render.out;
}

TEST_F(StorageSafetyCli, EditImportsResolvePackagePaths) {
  const fs::path package = dir_ / "pkgs" / "fixture_description";
  fs::create_directories(package / "meshes");
  {
    std::ofstream stl(package / "meshes" / "tri.stl");
    stl << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\n"
           "vertex 0 0.1 0\nendloop\nendfacet\nendsolid t\n";
  }
  const std::string urdf = path("fixture.urdf");
  std::ofstream(urdf) << "<robot name=\"fixture\"><link name=\"base\"><collision><geometry>"
                         "<mesh filename=\"package://fixture_description/meshes/tri.stl\"/>"
                         "</geometry></collision></link></robot>";
  const std::string file = path("cell.afford");
  ASSERT_EQ(afford("edit " + file + " new").status, 0);
  CliRun r = afford("edit " + file + " import-environment env " + urdf);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_TRUE(contains(r.out, "fixture_description")) << r.out;
  r = afford("edit " + file + " import-environment env " + urdf + " --package-path " +
             (dir_ / "pkgs").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const CellDescription cell = storage::ProjectDatabase::open(file).loadCell();
  ASSERT_EQ(cell.parts.size(), 1u);
  EXPECT_EQ(cell.parts[0].source.meshes.size(), 1u);
}

// Writers killed with SIGKILL at seeded random moments, alternating edits and solves (with
// ProjectCli.KilledWritersLeaveACheckedFileWithEarlierRunsIntact's 20 solves: 50 kills): the
// file always checks, the first run exports the same, no rule is stored twice and the edits
// that exited before their kill are all there.
TEST_F(StorageSafetyCli, KilledEditsAndSolvesLoseNothingCommitted) {
  const std::string file = project("flip-crossed", "cell");
  ASSERT_EQ(afford("solve " + file + " --seed 3 --acm-samples 300 --optimizer none").status, 0);
  const std::string reference = path("run1.json"), now = path("now.json");
  ASSERT_EQ(afford("export " + file + " --run 1 --format json -o " + reference).status, 0);
  const std::string run1 = readFile(reference);
  ASSERT_EQ(test::exportedRunJson(file, 1), run1);  // the same bytes as the command writes
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> delayMs(0, 900);
  constexpr int kKills = 30;
  std::set<std::string> finished;
  int killedMidway = 0;
  for (int trial = 0; trial < kKills; ++trial) {
    const bool editing = trial % 2 == 0;
    const std::string rule = std::string("k") + std::to_string(trial);
    const pid_t pid =
        editing
            ? spawn({"edit", file, "set-rule", rule, ".*", "allow"})
            : spawn({"solve", file, "--seed", "3", "--acm-samples", "300", "--optimizer", "none"});
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delayMs(rng)));
    const bool alive = kill(pid, SIGKILL) == 0;
    int raw = 0;
    waitpid(pid, &raw, 0);
    if (WIFEXITED(raw) && WEXITSTATUS(raw) == 0 && editing) finished.insert(rule);
    killedMidway += alive && WIFSIGNALED(raw);
    // The storage checks of `afford check` (its task diagnostics take seconds; they run at
    // the end).
    ASSERT_EQ(test::storageFindings(file), "") << "trial " << trial;
    ASSERT_EQ(test::exportedRunJson(file, 1), run1) << "trial " << trial;
  }
  const CliRun check = afford("check " + file + " --acm-samples 300");
  EXPECT_EQ(check.status, 0) << check.out;
  ASSERT_EQ(afford("export " + file + " --run 1 --format json -o " + now).status, 0);
  EXPECT_EQ(readFile(now), run1);
  const CellDescription cell = storage::ProjectDatabase::open(file).loadCell();
  std::multiset<std::string> rules;
  for (const GraphRule& r : cell.graphRules) rules.insert(r.grippers);
  for (const std::string& r : finished) EXPECT_EQ(rules.count(r), 1u) << r;
  for (const std::string& r : rules) EXPECT_LE(rules.count(r), 1u) << r;
  for (const auto& r : runsOf(file)) {
    const std::string status = r["status"];
    EXPECT_TRUE(status == "solved" || status == "interrupted" || status == "running") << r.dump();
    if (status == "solved") {
      EXPECT_TRUE(r["has_trajectory"].get<bool>()) << r.dump();
    }
  }
  std::cout << kKills << " kills during edits and solves (" << killedMidway
            << " while running): 0 integrity failures, run 1 intact, " << finished.size()
            << " finished edits all kept\n";
}

}  // namespace
}  // namespace afford
