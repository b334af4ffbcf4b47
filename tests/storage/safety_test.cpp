// The project file under hostile conditions: replacing a project never pairs the new content
// with the old one's journal; read-modify-write edits in one locked transaction; read-only
// connections leave no journal behind; runs bound to the cell they solved; objects that are
// not the schema's own, stored values an import would refuse and parts whose meshes are not
// embedded are refused when the file is opened or loaded.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <set>

#include "afford/cell/examples.hpp"
#include "afford/io/urdf.hpp"
#include "afford/storage/cell_hash.hpp"
#include "afford/storage/project_writer.hpp"
#include "storage_test_support.hpp"

namespace afford::storage {
namespace {

using test::TempFolder;
namespace fs = std::filesystem;

std::string messageOf(const std::function<void()>& action) {
  return test::storageErrorOf(action);
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool journalsBeside(const fs::path& file) {
  return fs::exists(file.string() + "-wal") || fs::exists(file.string() + "-shm");
}

/// Leaves beside `file` the -wal of a connection that committed a run and died before its
/// checkpoint: the journal a kill -9 leaves.
void leaveJournalOfADeadWriter(const fs::path& file) {
  const std::string wal = file.string() + "-wal";
  std::string bytes;
  {
    auto db = ProjectDatabase::open(file);
    db.beginRun(SolveSettings(), cellHash(db.loadCell()));
    bytes = readBytes(wal);
  }
  ASSERT_FALSE(bytes.empty());
  ASSERT_FALSE(fs::exists(wal));  // the clean close checkpointed it
  std::ofstream(wal, std::ios::binary) << bytes;
}

TEST(StorageSafety, ReplacingAProjectNeverReplaysItsPredecessorsJournal) {
  TempFolder dir;
  const auto file = dir / "cell.afford";
  writeProject(exampleCell("pick-place"), SolveSettings(), file, false);
  leaveJournalOfADeadWriter(file);
  // The old journal is the file's own: opened, it holds the run.
  ASSERT_EQ(ProjectDatabase::open(file).listRuns().size(), 1u);
  leaveJournalOfADeadWriter(file);

  const CellDescription drawer = exampleCell("drawer");
  writeProject(drawer, SolveSettings(), file, true);
  const auto db = ProjectDatabase::open(file);
  EXPECT_EQ(db.loadCell().name, drawer.name);
  EXPECT_TRUE(db.listRuns().empty());
  EXPECT_TRUE(db.check().empty());

  // A journal beside a file that is no database (or of another file) is never replayed either.
  const auto other = dir / "other.afford";
  std::ofstream(other) << "not a database";
  std::error_code ec;
  fs::copy_file(file.string() + "-wal", other.string() + "-wal", ec);
  std::ofstream(other.string() + "-wal", std::ios::app) << "stale";
  writeProject(drawer, SolveSettings(), other, true);
  EXPECT_EQ(ProjectDatabase::open(other).loadCell().name, drawer.name);
  EXPECT_TRUE(ProjectDatabase::open(other).check().empty());
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
}

TEST(StorageSafety, AReaderKeepsItsSnapshotWhileTheProjectIsReplaced) {
  TempFolder dir;
  const auto file = dir / "cell.afford";
  writeProject(exampleCell("pick-place"), SolveSettings(), file, false);
  OpenOptions ro;
  ro.readOnly = true;
  const auto reader = ProjectDatabase::open(file, ro);
  const std::string before = reader.loadCell().name;
  writeProject(exampleCell("drawer"), SolveSettings(), file, true);
  // The reader's connection sees the new content (same file, SQLite's own locking), whole.
  EXPECT_EQ(reader.loadCell().name, exampleCell("drawer").name);
  EXPECT_NE(before, exampleCell("drawer").name);
  EXPECT_TRUE(reader.check().empty());
}

TEST(StorageSafety, WriteLockedEditsLoseNoUpdate) {
  TempFolder dir;
  const auto file = dir / "cell.afford";
  writeProject(exampleCell("pick-place"), SolveSettings(), file, false);
  // Each of 8 processes appends 10 rules, each a read-modify-write of the whole cell.
  constexpr int kWriters = 8, kEdits = 10;
  std::vector<pid_t> children;
  for (int w = 0; w < kWriters; ++w) {
    const pid_t pid = fork();
    if (pid == 0) {
      int status = 0;
      try {
        OpenOptions o;
        o.busyTimeoutMs = 30000;
        auto db = ProjectDatabase::open(file, o);
        for (int k = 0; k < kEdits; ++k)
          db.writeLocked([&] {
            CellDescription cell = db.loadCell();
            cell.graphRules.push_back(
                {"w" + std::to_string(w) + "e" + std::to_string(k), ".*", true});
            db.saveProject(cell, db.loadSettings(), {});
          });
      } catch (...) {
        status = 1;
      }
      _exit(status);
    }
    children.push_back(pid);
  }
  for (pid_t pid : children) {
    int raw = 0;
    waitpid(pid, &raw, 0);
    EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0);
  }
  const CellDescription cell = ProjectDatabase::open(file).loadCell();
  std::set<std::string> names;
  for (const GraphRule& r : cell.graphRules) names.insert(r.grippers);
  EXPECT_EQ(names.size(), std::size_t(kWriters * kEdits));
  EXPECT_EQ(cell.graphRules.size(),
            exampleCell("pick-place").graphRules.size() + std::size_t(kWriters * kEdits));
}

TEST(StorageSafety, AFailedWriteLockedBodyLeavesTheFileAsItWas) {
  TempFolder dir;
  const auto file = dir / "cell.afford";
  writeProject(exampleCell("pick-place"), SolveSettings(), file, false);
  auto db = ProjectDatabase::open(file);
  const std::string before = test::dumpContents(file);
  EXPECT_THROW(db.writeLocked([&] {
    CellDescription cell = db.loadCell();
    cell.name = "changed";
    db.saveCell(cell);
    EXPECT_EQ(db.loadCell().name, "changed");  // the body reads its own writes
    throw std::runtime_error("the edit failed");
  }),
               std::runtime_error);
  EXPECT_EQ(test::dumpContents(file), before);
  // The connection is usable afterwards.
  db.writeLocked([&] { db.saveSettings(db.loadSettings()); });
  OpenOptions ro;
  ro.readOnly = true;
  auto reader = ProjectDatabase::open(file, ro);
  EXPECT_THROW(reader.writeLocked([] {}), std::logic_error);
}

TEST(StorageSafety, ReadOnlyConnectionsLeaveNoJournalBehind) {
  TempFolder dir;
  const auto file = dir / "cell.afford";
  writeProject(exampleCell("pick-place"), SolveSettings(), file, false);
  ASSERT_FALSE(journalsBeside(file));
  OpenOptions ro;
  ro.readOnly = true;
  {
    const auto db = ProjectDatabase::open(file, ro);
    EXPECT_FALSE(db.loadCell().parts.empty());
    EXPECT_TRUE(db.check().empty());
  }
  EXPECT_FALSE(journalsBeside(file));
  // With a writer open, its journals stay: they are the writer's.
  {
    auto writer = ProjectDatabase::open(file);
    {
      const auto db = ProjectDatabase::open(file, ro);
      EXPECT_FALSE(db.listRuns().size());
    }
    EXPECT_TRUE(fs::exists(file.string() + "-wal"));
    writer.beginRun(SolveSettings(), cellHash(writer.loadCell()));
  }
  EXPECT_FALSE(journalsBeside(file));
  EXPECT_EQ(ProjectDatabase::open(file, ro).listRuns().size(), 1u);
  EXPECT_FALSE(journalsBeside(file));
}

TEST(StorageSafety, RunsAreBoundToTheCellTheySolved) {
  TempFolder dir;
  const auto file = dir / "cell.afford";
  CellDescription cell = exampleCell("pick-place");
  writeProject(cell, SolveSettings(), file, false);
  auto db = ProjectDatabase::open(file);
  const CellDescription stored = db.loadCell();
  // Saving and loading keeps the fingerprint (what check compares); name and summary do not
  // count, anything a solve uses does.
  EXPECT_EQ(cellHash(stored), db.storedCellHash());
  CellDescription renamed = stored;
  renamed.name = "another name";
  renamed.summary = "another summary";
  EXPECT_EQ(cellHash(renamed), cellHash(stored));
  CellDescription moved = stored;
  moved.parts[0].basePose.t.x() += 1e-9;
  EXPECT_NE(cellHash(moved), cellHash(stored));
  CellDescription ruled = stored;
  ruled.graphRules.push_back({"a", "b", false});
  EXPECT_NE(cellHash(ruled), cellHash(stored));
  CellDescription less = stored;
  less.parts.pop_back();
  EXPECT_NE(cellHash(less), cellHash(stored));

  const RunId run = db.beginRun(SolveSettings(), cellHash(stored));
  EXPECT_EQ(db.loadRun(run).cellHash, cellHash(stored));
  EXPECT_EQ(db.listRuns().at(0).cellHash, cellHash(stored));
  db.saveCell(less);
  EXPECT_NE(db.loadRun(run).cellHash, db.storedCellHash());
  EXPECT_THROW(db.beginRun(SolveSettings(), "not a hash"), std::invalid_argument);
}

TEST(StorageSafety, ObjectsThatAreNotTheSchemasOwnAreRefused) {
  TempFolder dir;
  const std::vector<std::pair<std::string, std::string>> hostile = {
      {"CREATE TRIGGER evil AFTER INSERT ON runs BEGIN DELETE FROM parts; END;",
       "a trigger 'evil'"},
      {"CREATE VIEW everything AS SELECT * FROM parts;", "a view 'everything'"},
      {"CREATE TABLE extra (x);", "a table 'extra'"},
      {"CREATE INDEX sneaky ON parts(urdf);", "an index 'sneaky'"},
  };
  for (const auto& [sql, what] : hostile) {
    const auto file = dir / "hostile.afford";
    writeProject(exampleCell("pick-place"), SolveSettings(), file, true);
    test::rawSql(file, sql);
    for (const bool readOnly : {false, true}) {
      OpenOptions o;
      o.readOnly = readOnly;
      const std::string m = messageOf([&] { ProjectDatabase::open(file, o); });
      EXPECT_NE(m.find(file.string()), std::string::npos) << m;
      EXPECT_NE(m.find("holds " + what), std::string::npos) << m;
      EXPECT_NE(m.find("refused"), std::string::npos) << m;
    }
  }
}

TEST(StorageSafety, StoredValuesAreCheckedAsAnImportChecksThem) {
  TempFolder dir;
  const auto file = dir / "values.afford";
  const std::string nan = "x'000000000000f87f'";
  const std::vector<std::pair<std::string, std::string>> damaged = {
      {"UPDATE parts SET base_pose = x'" + std::string(192, '0') + "' WHERE position = 0",
       "base pose has a rotation that is not one"},
      {"UPDATE parts SET root_lower = x'000000000000f03f000000000000f03f000000000000f03f', "
       "root_upper = zeroblob(24) WHERE kind = 'object'",
       "root bounds: lower x = 1 is above upper x = 0"},
      {"UPDATE handles SET clearance = -1", "clearance -1 is negative"},
      {"UPDATE handles SET approach_x = 0, approach_y = 0, approach_z = 0",
       "approaching direction is zero"},
      {"UPDATE contact_polygons SET vertices = x'63000000010000000200000000000000'",
       "point index 99 is out of range"},
      {"UPDATE joint_values SET vals = " + nan, "is nan, not a finite number"},
      {"INSERT INTO graph_weights VALUES ('transit', -2)", "is negative"},
      {"UPDATE handles SET name = CAST(x'ff41' AS TEXT)", "a byte that is not UTF-8"},
      {"UPDATE contact_polygons SET vertices = x'0000000001000000'",
       "a polygon needs at least 3 point indices, got 2"},
      {"UPDATE solve_settings SET threads = 0", "solve settings"},
  };
  for (const auto& [sql, fragment] : damaged) {
    writeProject(exampleCell("pick-place"), SolveSettings(), file, true);
    test::rawSql(file, sql);
    const auto db = ProjectDatabase::open(file);
    const std::string m = messageOf([&] {
      db.loadCell();
      db.loadSettings();
    });
    EXPECT_NE(m.find("is damaged"), std::string::npos) << sql << ": " << m;
    EXPECT_NE(m.find(fragment), std::string::npos) << sql << ": " << m;
  }
}

TEST(StorageSafety, APartWhoseMeshesAreNotEmbeddedIsRefusedNotReadFromDisk) {
  TempFolder dir;
  test::writeCubeStl(dir / "cube.stl", 0.2);
  CellDescription cell;
  CellPart part;
  part.prefix = "fixture";
  part.kind = PartKind::Environment;
  part.source.urdfName = "fixture.urdf";
  part.source.urdf = test::meshUrdf("fixture", "cube.stl");
  part.source.baseDirectory = dir.path().string();
  embedMeshes(part.source, ImportOptions());
  cell.parts.push_back(part);
  const auto file = dir / "meshes.afford";
  writeProject(cell, SolveSettings(), file, false);
  ASSERT_EQ(ProjectDatabase::open(file).loadCell().parts.size(), 1u);
  // The mesh file is still there beside the stored base directory; the project must not use it.
  test::rawSql(file, "DELETE FROM part_meshes; DELETE FROM meshes;");
  const std::string m = messageOf([&] { ProjectDatabase::open(file).loadCell(); });
  EXPECT_NE(m.find("is damaged"), std::string::npos) << m;
  EXPECT_NE(m.find("part 'fixture'"), std::string::npos) << m;
  EXPECT_NE(m.find("not embedded"), std::string::npos) << m;
}

}  // namespace
}  // namespace afford::storage
