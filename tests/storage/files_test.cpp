// The project file itself: migrations from every earlier schema keep the data, newer files are
// refused, bad files (random bytes, not a project, missing table, truncated, damaged) give a
// StorageError naming the file, read-only opens, and concurrent readers and writers.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <random>

#include "afford/cell/examples.hpp"
#include "afford/io/urdf.hpp"
#include "afford/storage/cell_hash.hpp"
#include "schema.hpp"
#include "storage_test_support.hpp"

namespace afford::storage {
namespace {

using test::TempFolder;

std::string messageOf(const std::function<void()>& action) {
  return test::storageErrorOf(action);
}

#define EXPECT_STORAGE_ERROR(action, file, fragment)                          \
  do {                                                                        \
    const std::string message_ = messageOf([&] { action; });                  \
    EXPECT_NE(message_.find((file).string()), std::string::npos) << message_; \
    EXPECT_NE(message_.find(fragment), std::string::npos) << message_;        \
  } while (false)

/// A version-1 file as an Afford of that schema wrote it: a cell, a rule, settings, a solved
/// run with transition counts and a run left running.
void writeVersion1(const std::filesystem::path& file) {
  test::rawSql(file, std::string(detail::kCreateVersion1) +
                         "PRAGMA application_id = 1095124548; PRAGMA user_version = 1;"
                         "INSERT INTO cell VALUES (1, 'old cell', 'from schema 1');"
                         "INSERT INTO graph_rules VALUES (0, 'arm/.*', 'box/.*', 0);"
                         "INSERT INTO joint_values VALUES ('goal', 'box/root', "
                         "  x'000000000000f03f');"
                         "INSERT INTO solve_settings VALUES (1, 'mrrt', '[\"range=0.3\"]', "
                         "  'none', '[]', 9, 20.0, 1000, 2);"
                         "INSERT INTO runs (id, planner, planner_parameters, optimizer, "
                         "  optimizer_parameters, seed, time_limit, max_iterations, threads, "
                         "  afford_version, started_at, ended_at, status, path_length) VALUES "
                         "  (1, 'mrrt', '[]', 'shortcut', '[]', 1, 60, -1, 1, '0.0.9', "
                         "   '2024-01-01T00:00:00.000Z', '2024-01-01T00:00:01.000Z', "
                         "   'solved', 2.5),"
                         "  (2, 'mrrt', '[]', 'shortcut', '[]', 2, 60, -1, 1, '0.0.9', "
                         "   '2024-01-02T00:00:00.000Z', NULL, 'running', NULL);"
                         "INSERT INTO run_transitions VALUES (1, 0, 'transit', 5, 1, 1, 1, 2);");
}

/// The version-1 file of writeVersion1, upgraded by hand through the migrations to `version`
/// (what an Afford of that schema would have left).
void writeVersion(const std::filesystem::path& file, int version) {
  writeVersion1(file);
  std::string steps;
  for (int k = 0; k + 1 < version; ++k) steps += detail::migrations()[std::size_t(k)];
  test::rawSql(file, steps + "PRAGMA user_version = " + std::to_string(version) + ";");
}

void expectVersion1Data(const ProjectDatabase& db) {
  const CellDescription cell = db.loadCell();
  EXPECT_EQ(cell.name, "old cell");
  EXPECT_EQ(cell.summary, "from schema 1");
  ASSERT_EQ(cell.graphRules.size(), 1u);
  EXPECT_EQ(cell.graphRules[0].grippers, "arm/.*");
  EXPECT_FALSE(cell.graphRules[0].allow);
  EXPECT_EQ(cell.goalJointValues.at("box/root"), std::vector<double>{1.0});
  EXPECT_EQ(db.loadSettings().plannerParameters, std::vector<std::string>{"range=0.3"});
  EXPECT_EQ(db.loadSettings().seed, 9u);
  const RunRecord solved = db.loadRun(1);
  EXPECT_EQ(solved.status, RunStatus::Solved);
  EXPECT_EQ(solved.statistics.pathLength, 2.5);
  ASSERT_EQ(solved.statistics.transitions.size(), 1u);
  EXPECT_EQ(solved.statistics.transitions[0].successes, 2);
  EXPECT_FALSE(solved.trajectory.has_value());
  // Runs completed before schema 8 did not record which planner and seed won.
  EXPECT_TRUE(solved.winningPlanner.empty());
  EXPECT_FALSE(solved.winningSeed.has_value());
  // Schema 1 recorded no writer: a run it left running cannot still be written.
  EXPECT_EQ(db.loadRun(2).status, RunStatus::Interrupted);
}

/// The file of writeVersion(file, version), opened read-write (so upgraded): at the current
/// schema, with the version-1 data and nothing check() reports.
ProjectDatabase openUpgraded(const std::filesystem::path& file, int version) {
  writeVersion(file, version);
  auto db = ProjectDatabase::open(file);
  EXPECT_EQ(db.schemaVersion(), kSchemaVersion);
  expectVersion1Data(db);
  EXPECT_TRUE(db.check().empty());
  return db;
}

TEST(StorageFiles, Version1FilesAreUpgradedAndKeepTheirData) {
  TempFolder dir;
  const auto file = dir / "v1.afford";
  writeVersion1(file);
  {
    OpenOptions readOnly;
    readOnly.readOnly = true;
    EXPECT_STORAGE_ERROR(ProjectDatabase::open(file, readOnly), file, "open it read-write once");
  }
  auto db = ProjectDatabase::open(file);
  EXPECT_EQ(db.schemaVersion(), kSchemaVersion);
  expectVersion1Data(db);
  EXPECT_TRUE(db.check().empty());
  // New runs go on after the old ones, with trajectories.
  const RunId run = db.beginRun(SolveSettings(), cellHash(CellDescription()));
  EXPECT_EQ(run, 3);
  RunResult result;
  result.trajectory = test::syntheticTrajectory(10, 0);
  db.completeRun(run, result);
  EXPECT_TRUE(ProjectDatabase::open(file).loadRun(run).trajectory.has_value());
}

TEST(StorageFiles, Version2FilesAreUpgradedAndTheirDeadWritersRunsInterrupted) {
  TempFolder dir;
  const auto file = dir / "v2.afford";
  writeVersion(file, 2);
  // A process that existed and is gone, on this host; and this process.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) _exit(0);
  ASSERT_EQ(waitpid(child, nullptr, 0), child);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  test::rawSql(file,
               "INSERT INTO runs (id, planner, planner_parameters, optimizer, "
               "optimizer_parameters, seed, time_limit, max_iterations, threads, afford_version, "
               "started_at, status, writer_host, writer_pid) VALUES "
               "(3, 'mrrt', '[]', 'none', '[]', 1, 60, -1, 1, '0.0.9', "
               "'2024-02-01T00:00:00.000Z', 'running', '" +
                   std::string(host) + "', " + std::to_string(child) +
                   "), (4, 'mrrt', '[]', 'none', '[]', 1, 60, -1, 1, '0.0.9', "
                   "'2024-02-01T00:00:00.000Z', 'running', '" +
                   std::string(host) + "', " + std::to_string(getpid()) +
                   "), (5, 'mrrt', '[]', 'none', '[]', 1, 60, -1, 1, '0.0.9', "
                   "'2024-02-01T00:00:00.000Z', 'running', 'another-host.example', 1);");
  auto db = ProjectDatabase::open(file);
  EXPECT_EQ(db.schemaVersion(), kSchemaVersion);
  expectVersion1Data(db);
  EXPECT_EQ(db.loadRun(3).status, RunStatus::Interrupted);
  EXPECT_EQ(db.loadRun(4).status, RunStatus::Running);  // this process is alive
  EXPECT_EQ(db.loadRun(5).status, RunStatus::Running);  // cannot be checked from here
  EXPECT_EQ(db.loadRun(3).writerPid, child);
  EXPECT_TRUE(db.check().empty());
}

TEST(StorageFiles, Version4FilesAreUpgradedWithAnEmptyExportListAndRecordExports) {
  TempFolder dir;
  const auto file = dir / "v4.afford";
  writeVersion(file, 4);
  auto db = ProjectDatabase::open(file);
  EXPECT_EQ(db.schemaVersion(), kSchemaVersion);
  expectVersion1Data(db);
  EXPECT_TRUE(db.listExports().empty());
  ExportRecord record;
  record.run = 1;
  record.postProcessor = "krl";
  record.robot = "arm";
  record.parameters = {"motion=ptp"};
  record.files = {"arm.src", "arm.dat"};
  record.outputHash = std::string(64, 'a');
  const std::int64_t id = db.recordExport(record);
  const auto exports = ProjectDatabase::open(file).listExports();
  ASSERT_EQ(exports.size(), 1u);
  EXPECT_EQ(exports[0].id, id);
  EXPECT_EQ(exports[0].files, record.files);
  EXPECT_EQ(exports[0].parameters, record.parameters);
  EXPECT_EQ(exports[0].affordVersion, AFFORD_VERSION_STRING);
  EXPECT_FALSE(exports[0].exportedAt.empty());
  EXPECT_TRUE(db.check().empty());
  // Refused without writing: no such run, a malformed hash.
  record.run = 99;
  EXPECT_STORAGE_ERROR(db.recordExport(record), file, "has no run 99");
  record.run = 1;
  record.outputHash = "xyz";
  EXPECT_THROW(db.recordExport(record), std::invalid_argument);
  EXPECT_EQ(db.listExports().size(), 1u);
}

TEST(StorageFiles, Version7FilesAreUpgradedAndRecordTheWinnerOfLaterRuns) {
  TempFolder dir;
  const auto file = dir / "v7.afford";
  writeVersion(file, 7);
  auto db = ProjectDatabase::open(file);
  EXPECT_EQ(db.schemaVersion(), kSchemaVersion);
  expectVersion1Data(db);
  SolveSettings raced;
  raced.planner = "auto";
  raced.threads = 4;
  raced.seed = 20;
  const RunId run = db.beginRun(raced, std::string(64, 'b'));
  RunResult result;
  result.status = RunStatus::Solved;
  result.trajectory = test::syntheticTrajectory(10, 0.0);
  result.winningPlanner = "mrrt";
  result.winningSeed = 23;
  db.completeRun(run, result);
  const RunRecord record = ProjectDatabase::open(file).loadRun(run);
  EXPECT_EQ(record.settings, raced);
  EXPECT_EQ(record.winningPlanner, "mrrt");
  EXPECT_EQ(record.winningSeed, std::optional<std::uint64_t>(23));
  EXPECT_TRUE(db.check().empty());
}

TEST(StorageFiles, Version3FilesAreUpgradedWithoutWeightsOrCommandLog) {
  TempFolder dir;
  const auto file = dir / "v3.afford";
  writeVersion(file, 3);
  auto db = ProjectDatabase::open(file);
  EXPECT_EQ(db.schemaVersion(), kSchemaVersion);
  expectVersion1Data(db);
  EXPECT_TRUE(db.loadCell().graphWeights.empty());
  EXPECT_TRUE(db.loadCommandLog().empty());
  EXPECT_TRUE(db.check().empty());
  // The upgraded file stores weights and a log, in one transaction with the cell.
  CellDescription cell = db.loadCell();
  cell.graphWeights["transit"] = 2.5;
  const std::vector<CommandLogEntry> log = {{R"({"command":"new"})", false},
                                            {R"({"command":"set-weight"})", true}};
  db.saveProject(cell, db.loadSettings(), log);
  const auto reopened = ProjectDatabase::open(file);
  EXPECT_EQ(reopened.loadCell().graphWeights, cell.graphWeights);
  EXPECT_EQ(reopened.loadCommandLog(), log);
  // An undone entry before a done one is refused, and nothing is written.
  EXPECT_THROW(db.saveProject(CellDescription(), db.loadSettings(), {{"{}", true}, {"{}", false}}),
               std::invalid_argument);
  EXPECT_EQ(ProjectDatabase::open(file).loadCommandLog(), log);
}

TEST(StorageFiles, NewerSchemasAreRefused) {
  TempFolder dir;
  const auto file = dir / "newer.afford";
  ProjectDatabase::create(file);
  test::rawSql(file, "PRAGMA user_version = " + std::to_string(kSchemaVersion + 1));
  EXPECT_STORAGE_ERROR(ProjectDatabase::open(file), file,
                       "was written by a newer Afford (schema " +
                           std::to_string(kSchemaVersion + 1) + ", this build reads up to " +
                           std::to_string(kSchemaVersion) + "); upgrade Afford");
}

TEST(StorageFiles, FilesThatAreNotProjects) {
  TempFolder dir;
  const auto random = dir / "random.afford";
  {
    std::mt19937 rng(7);
    std::ofstream out(random, std::ios::binary);
    for (int k = 0; k < 8192; ++k) out.put(char(rng()));
  }
  EXPECT_STORAGE_ERROR(ProjectDatabase::open(random), random, "is not an Afford project");
  EXPECT_STORAGE_ERROR(ProjectDatabase::open(random), random, "not an SQLite database");

  const auto other = dir / "other.sqlite";
  test::rawSql(other, "CREATE TABLE notes (text TEXT); INSERT INTO notes VALUES ('hello');");
  EXPECT_STORAGE_ERROR(ProjectDatabase::open(other), other,
                       "is not an Afford project: an SQLite database without Afford's tables");

  const auto missing = dir / "missing.afford";
  EXPECT_STORAGE_ERROR(ProjectDatabase::open(missing), missing, "does not exist");

  const auto dropped = dir / "dropped.afford";
  ProjectDatabase::create(dropped).saveCell(exampleCell("flip"));
  test::rawSql(dropped, "DROP TABLE contact_points;");
  EXPECT_STORAGE_ERROR(ProjectDatabase::open(dropped), dropped,
                       "is damaged: table 'contact_points' is missing");
}

/// The first problem a full read of `file` meets: a StorageError message, or check()'s
/// findings; empty when everything reads and checks clean.
std::string firstProblem(const std::filesystem::path& file) {
  std::string findings;
  const std::string error = messageOf([&] {
    auto db = ProjectDatabase::open(file);
    db.loadCell();
    db.loadSettings();
    for (const RunSummary& run : db.listRuns()) db.loadRun(run.id);
    for (const CheckFinding& f : db.check()) findings += f.subject + ": " + f.problem + "\n";
  });
  return error.empty() ? findings : error;
}

/// A project with a cell, meshes and runs with trajectories, closed (no -wal left).
std::filesystem::path fullProject(const TempFolder& dir) {
  const auto file = dir / "full.afford";
  auto db = ProjectDatabase::create(file);
  db.saveCell(exampleCell("handover"));
  for (int k = 0; k < 3; ++k) {
    const RunId run = db.beginRun(SolveSettings(), cellHash(CellDescription()));
    RunResult result;
    result.trajectory = test::syntheticTrajectory(3000, k);
    db.completeRun(run, result);
  }
  return file;
}

TEST(StorageFiles, TruncatedCopiesAreReportedNeverCrash) {
  TempFolder dir;
  const auto file = fullProject(dir);
  EXPECT_EQ(firstProblem(file), "");
  const auto size = std::filesystem::file_size(file);
  ASSERT_FALSE(std::filesystem::exists(file.string() + "-wal"));
  for (std::uintmax_t cut : {std::uintmax_t(50), std::uintmax_t(1000), std::uintmax_t(4096),
                             size / 2 / 4096 * 4096, size - 4096}) {
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(size));
    const auto copy = dir / ("cut-" + std::to_string(cut) + ".afford");
    std::filesystem::copy_file(file, copy);
    std::filesystem::resize_file(copy, cut);
    const std::string problem = firstProblem(copy);
    EXPECT_NE(problem, "");
    if (problem.rfind("project file", 0) == 0) {
      EXPECT_NE(problem.find(copy.string()), std::string::npos) << problem;
      EXPECT_TRUE(problem.find("is damaged") != std::string::npos ||
                  problem.find("is not an Afford project") != std::string::npos)
          << problem;
    }
  }
}

TEST(StorageFiles, DamagedBytesAreReportedNeverCrash) {
  TempFolder dir;
  const auto file = fullProject(dir);
  // Garbage over b-tree and overflow page headers (SQLite keeps no checksum of row payloads,
  // so garbage inside a BLOB's bytes is only caught where Afford hashes them: meshes).
  const auto pages = std::filesystem::file_size(file) / 4096;
  std::mt19937 rng(11);
  for (std::uintmax_t page :
       {std::uintmax_t(1), std::uintmax_t(2), pages / 3, pages / 2, pages - 1}) {
    const std::uintmax_t at = page * 4096;
    SCOPED_TRACE("garbage at " + std::to_string(at));
    const auto copy = dir / ("damaged-" + std::to_string(at) + ".afford");
    std::filesystem::copy_file(file, copy);
    {
      std::fstream io(copy, std::ios::in | std::ios::out | std::ios::binary);
      io.seekp(std::streamoff(at));
      for (int k = 0; k < 16; ++k) io.put(char(rng()));
    }
    EXPECT_NE(firstProblem(copy), "");
  }
  // A mesh whose bytes changed under its hash is caught by Afford's own check.
  const auto meshes = dir / "meshes.afford";
  {
    CellDescription cell;
    CellPart part;
    part.prefix = "block";
    part.kind = PartKind::Environment;
    std::filesystem::create_directories(dir / "m");
    test::writeCubeStl(dir / "m" / "cube.stl", 0.1);
    part.source.urdfName = "block.urdf";
    part.source.urdf = test::meshUrdf("block", "cube.stl");
    part.source.baseDirectory = (dir / "m").string();
    embedMeshes(part.source, ImportOptions());
    cell.parts.push_back(part);
    ProjectDatabase::create(meshes).saveCell(cell);
  }
  test::rawSql(meshes,
               "UPDATE meshes SET bytes = x'00' || bytes; "
               "UPDATE runs SET status = 'exploded';");
  const auto findings = ProjectDatabase::open(meshes).check();
  ASSERT_EQ(findings.size(), 2u);
  EXPECT_NE(findings[0].problem.find("do not hash to its key"), std::string::npos);
  EXPECT_NE(findings[1].problem.find("size"), std::string::npos);
}

TEST(StorageFiles, ReadOnlyOpensReadAndRefuseWrites) {
  TempFolder dir;
  const auto file = dir / "ro.afford";
  ProjectDatabase::create(file).saveCell(exampleCell("swap"));
  OpenOptions readOnly;
  readOnly.readOnly = true;
  auto db = ProjectDatabase::open(file, readOnly);
  EXPECT_TRUE(db.readOnly());
  EXPECT_EQ(db.loadCell().name, exampleCell("swap").name);
  EXPECT_STORAGE_ERROR(db.saveCell(exampleCell("flip")), file, "cannot be written");
  EXPECT_STORAGE_ERROR(db.beginRun(SolveSettings(), cellHash(CellDescription())), file,
                       "cannot be written");
}

TEST(StorageFiles, ReadersDoNotWaitForAWriterAndWritersTimeOut) {
  TempFolder dir;
  const auto file = dir / "shared.afford";
  ProjectDatabase::create(file).saveCell(exampleCell("pick-place"));
  const std::string name = exampleCell("pick-place").name;

  sqlite3* writer = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &writer), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(writer,
                         "BEGIN IMMEDIATE; UPDATE cell SET name = 'being edited'; "
                         "INSERT INTO graph_rules VALUES (99, 'a', 'b', 1);",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  OpenOptions impatient;
  impatient.busyTimeoutMs = 100;
  {
    auto reader = ProjectDatabase::open(file, impatient);
    EXPECT_EQ(reader.loadCell().name, name);  // the last committed state, at once
    EXPECT_TRUE(reader.loadCell().graphRules.empty());
    EXPECT_STORAGE_ERROR(reader.saveSettings(SolveSettings()), file,
                         "is locked by another writer for more than 100 ms; close the other "
                         "program or try again");
    EXPECT_STORAGE_ERROR(reader.beginRun(SolveSettings(), cellHash(CellDescription())), file,
                         "is locked by another writer");
    OpenOptions readOnly = impatient;
    readOnly.readOnly = true;
    EXPECT_EQ(ProjectDatabase::open(file, readOnly).loadCell().name, name);
  }
  ASSERT_EQ(sqlite3_exec(writer, "COMMIT", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(writer);
  auto db = ProjectDatabase::open(file, impatient);
  EXPECT_EQ(db.loadCell().name, "being edited");
  EXPECT_NO_THROW(db.saveSettings(SolveSettings()));
}

TEST(StorageFiles, Version4FilesAreUpgradedWithTheDefaultTaskAndStoreTheTaskModel) {
  TempFolder dir;
  const auto file = dir / "v4.afford";
  writeVersion(file, 4);
  auto db = ProjectDatabase::open(file);
  EXPECT_EQ(db.schemaVersion(), kSchemaVersion);
  expectVersion1Data(db);
  EXPECT_TRUE(db.check().empty());
  CellDescription cell = db.loadCell();
  EXPECT_EQ(cell.task, TaskModel());  // a version-4 task: both ends grasp-free, nothing locked
  // Every field of the task model survives a save and a reopen.
  cell.task.initialGrasps = {{"pr2/l_gripper", "box/handle"}};
  cell.task.goalGrasps = {{"pr2/l_gripper", "box/handle"}, {"pr2/r_gripper", "box/handle2"}};
  cell.task.goalConfiguration["box/root_joint"] = {1, 2, 3, 0, 0, 0, 1};
  cell.task.lockedJoints = {
      {"pr2/torso_lift_joint", {0.2}, {}},
      {"pr2/head_pan_joint", {0.1}, {"free", "pr2/l_gripper grasps box/handle"}}};
  cell.task.stateRules = {{{"romeo/l_hand", "romeo/r_hand"}, {"placard/low", ""}, true},
                          {{""}, {""}, false}};
  cell.task.projectionTolerance = 0.25;
  cell.task.errorThreshold = 1e-4;
  cell.task.maxProjectionIterations = 40;
  db.saveCell(cell);
  EXPECT_EQ(ProjectDatabase::open(file).loadCell().task, cell.task);
  // Unset settings read back unset.
  cell.task.errorThreshold.reset();
  cell.task.maxProjectionIterations.reset();
  db.saveCell(cell);
  EXPECT_EQ(ProjectDatabase::open(file).loadCell().task, cell.task);
}

// Version 9 added the balance of legged robots: a version-7 file opens with none, and a
// balance survives a save and a reopen (a version-4 file, upgraded through every step, too).
TEST(StorageFiles, Version7And4FilesAreUpgradedWithoutBalanceAndStoreIt) {
  for (int version : {7, 4}) {
    SCOPED_TRACE(version);
    TempFolder dir;
    const auto file = dir / ("v" + std::to_string(version) + ".afford");
    auto db = openUpgraded(file, version);
    CellDescription cell = db.loadCell();
    EXPECT_TRUE(cell.task.balance.empty());
    cell.task.balance = {{"romeo", "romeo/LAnkleRoll", "romeo/RAnkleRoll", {}, {true, true, true}},
                         {"talos",
                          "talos/leg_left_6_joint",
                          "talos/leg_right_6_link",
                          {"talos/root_joint", "box/root_joint"},
                          {true, true, false}}};
    db.saveCell(cell);
    EXPECT_EQ(ProjectDatabase::open(file).loadCell().task.balance, cell.task.balance);
    // A mask keeping nothing is refused, and the stored balance stays as it was.
    CellDescription bad = cell;
    bad.task.balance[0].comMask = {false, false, false};
    EXPECT_THROW(db.saveCell(bad), std::invalid_argument);
    EXPECT_EQ(ProjectDatabase::open(file).loadCell().task.balance, cell.task.balance);
  }
}

/// What versions 12 and 11 added, taken out again: a file of today made into a version-10 one.
constexpr const char* kVersions12And11Undone =
    "DROP TABLE margin_overrides; DROP TABLE disabled_pairs; DROP TABLE preplacement_distances; "
    "ALTER TABLE task_settings DROP COLUMN margin_robot_robot; "
    "ALTER TABLE task_settings DROP COLUMN margin_robot_object; "
    "ALTER TABLE task_settings DROP COLUMN margin_robot_environment; "
    "ALTER TABLE task_settings DROP COLUMN margin_object_object; "
    "ALTER TABLE task_settings DROP COLUMN margin_object_environment; "
    "DROP TABLE joint_limits; "
    "ALTER TABLE task_settings DROP COLUMN velocity_scaling; "
    "ALTER TABLE task_settings DROP COLUMN acceleration_scaling; ";

// A version-9 file had no finger joints: its annotated grippers open with none, and once
// edited their fingers are stored and read back (the fingers an SRDF derives are not stored:
// the SRDF is, and derives them again).
TEST(StorageFiles, Version9FilesAreUpgradedAndStoreGripperFingers) {
  TempFolder dir;
  const auto file = dir / "v9.afford";
  CellDescription cell = exampleCell("pick-place");
  CellPart& arm = cell.parts[0];
  arm.annotations = annotationsOf(arm);
  ASSERT_EQ(arm.annotations->grippers.size(), 1u);
  arm.annotations->grippers[0].fingers.clear();
  ProjectDatabase::create(file).saveCell(cell);
  // What versions 10, 11 and 12 added, taken away again.
  test::rawSql(file, std::string(kVersions12And11Undone) +
                         "DROP TABLE gripper_fingers; PRAGMA user_version = 9;");
  auto db = ProjectDatabase::open(file);
  EXPECT_EQ(db.schemaVersion(), kSchemaVersion);
  EXPECT_TRUE(db.check().empty());
  CellDescription loaded = db.loadCell();
  EXPECT_TRUE(loaded.parts[0].annotations->grippers[0].fingers.empty());
  loaded.parts[0].annotations->grippers[0].fingers = {{"left_finger_joint", 0.045, 0.0125},
                                                      {"wrist_3_joint", -0.5, 0.25}};
  db.saveCell(loaded);
  const CellDescription back = ProjectDatabase::open(file).loadCell();
  EXPECT_EQ(back.parts[0].annotations->grippers[0].fingers,
            loaded.parts[0].annotations->grippers[0].fingers);
  EXPECT_NE(cellHash(back), cellHash(cell));  // fingers are part of what a run was solved on
}

// Version 11 added joint limit overrides and the speed scaling: a version-10 file (and a
// version-4 one, upgraded through every step) opens with none and full speed, and both survive
// a save and a reopen; a scaling outside (0, 1] is refused and the stored task stays.
TEST(StorageFiles, Version10And4FilesAreUpgradedWithoutLimitsAndStoreThem) {
  for (int version : {10, 4}) {
    SCOPED_TRACE(version);
    TempFolder dir;
    const auto file = dir / ("v" + std::to_string(version) + ".afford");
    auto db = openUpgraded(file, version);
    CellDescription cell = db.loadCell();
    EXPECT_TRUE(cell.task.jointLimits.empty());
    EXPECT_EQ(cell.task.velocityScaling, 1.0);
    EXPECT_EQ(cell.task.accelerationScaling, 1.0);
    cell.task.jointLimits = {{"arm/elbow_joint", {-1.5}, {1.25}, {0.5}, {2.0}},
                             {"box/root_joint", {}, {}, {0.1, 0.2, 0.3, 1, 1, 1}, {}}};
    cell.task.velocityScaling = 0.5;
    cell.task.accelerationScaling = 0.125;
    db.saveCell(cell);
    EXPECT_EQ(ProjectDatabase::open(file).loadCell().task, cell.task);
    for (double bad : {0.0, 1.5}) {
      CellDescription refused = cell;
      refused.task.velocityScaling = bad;
      EXPECT_ANY_THROW(db.saveCell(refused));
      EXPECT_EQ(ProjectDatabase::open(file).loadCell().task, cell.task);
    }
  }
}

// Version 12 added the task's collision statements and preplacement distances: a version-11
// file (and a version-4 one, through every step) opens with none, and every field survives a
// save and a reopen; a negative margin or distance is refused and the file keeps its task.
TEST(StorageFiles, Version11And4FilesAreUpgradedWithoutCollisionStatementsAndStoreThem) {
  for (int version : {11, 4}) {
    SCOPED_TRACE(version);
    TempFolder dir;
    const auto file = dir / ("v" + std::to_string(version) + ".afford");
    auto db = openUpgraded(file, version);
    CellDescription cell = db.loadCell();
    EXPECT_EQ(cell.task, TaskModel());
    cell.task.pairTypeMargins.robotObject = 0.01;
    cell.task.pairTypeMargins.objectEnvironment = 0.002;
    cell.task.marginOverrides = {{"pr2", "", 0.02}, {"pr2/l_gripper_palm_link", "box", 0.0}};
    cell.task.disabledPairs = {{"pr2/base_link", "floor/floor"}, {"pr2/r_finger", "box/handle"}};
    cell.task.preplacementDistances = {{"box", "", 0.1}, {"box", "box/bottom", 0.03}};
    db.saveCell(cell);
    EXPECT_EQ(ProjectDatabase::open(file).loadCell().task, cell.task);
    for (const auto& spoil : std::vector<std::function<void(TaskModel&)>>{
             [](TaskModel& t) { t.marginOverrides[0].margin = -1; },
             [](TaskModel& t) { t.pairTypeMargins.robotRobot = std::nan(""); },
             [](TaskModel& t) { t.preplacementDistances[1].distance = -0.5; }}) {
      CellDescription bad = cell;
      spoil(bad.task);
      EXPECT_THROW(db.saveCell(bad), std::invalid_argument);
      EXPECT_EQ(ProjectDatabase::open(file).loadCell().task, cell.task);
    }
  }
}

}  // namespace
}  // namespace afford::storage
