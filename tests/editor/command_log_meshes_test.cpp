// The command log keeps a part's meshes by content hash (schema 8): the bytes are stored once
// in the project file however many entries carry the part, stay there while the log refers to
// them (undo of a removal), and logs printed for replay elsewhere carry them inline.
#include <gtest/gtest.h>

#include "afford/editor/commands.hpp"
#include "afford/editor/import.hpp"
#include "afford/editor/serialization.hpp"
#include "afford/storage/sha256.hpp"
#include "editor_test_support.hpp"
#include "sqlite_scalar.hpp"

namespace afford::editor {
namespace {

using test::TempFolder;

// A project with two mesh objects imported from STL files, one of them twice as big.
struct MeshProject {
  TempFolder dir;
  Project project;
  std::string crateBytes, binBytes;
  MeshProject() {
    test::writeBoxStl(dir / "crate.stl", Vector3(0.3, 0.2, 0.1));
    test::writeBoxStl(dir / "bin.stl", Vector3(0.6, 0.4, 0.2));
    project.execute(importPart(
        meshObjectPart("crate", dir / "crate.stl", Vector3(-1, -1, 0), Vector3(1, 1, 1))));
    project.execute(
        importPart(meshObjectPart("bin", dir / "bin.stl", Vector3(-1, -1, 0), Vector3(1, 1, 1))));
    crateBytes = project.cell().parts[0].source.meshes.begin()->second;
    binBytes = project.cell().parts[1].source.meshes.begin()->second;
  }
  std::filesystem::path file() const { return dir / "p.afford"; }
};

std::size_t logBytes(const std::filesystem::path& file) {
  return std::size_t(
      afford::test::sqliteFileScalar(file, "SELECT sum(length(command)) FROM command_log"));
}

TEST(CommandLogMeshes, TheLogNamesMeshesByHashAndTheFileHoldsTheirBytesOnce) {
  MeshProject m;
  ASSERT_EQ(m.project.cell().parts[0].source.meshes.size(), 1u);
  const std::string hash = storage::sha256Hex(m.crateBytes);
  {
    auto db = storage::ProjectDatabase::create(m.file());
    m.project.save(db);
  }
  const auto log = m.project.commandLog();
  ASSERT_EQ(log.size(), 2u);
  EXPECT_NE(log[0].command.find(hash), std::string::npos) << log[0].command;
  EXPECT_EQ(log[0].command.find(base64Encode(m.crateBytes)), std::string::npos);
  // Small entries: the mesh (hundreds of bytes of STL) is not in them.
  EXPECT_LT(log[0].command.size(), 2000u + m.project.cell().parts[0].source.urdf.size());
  const auto db = storage::ProjectDatabase::open(m.file());
  const MeshStore stored = db.loadCommandLogMeshes();
  ASSERT_EQ(stored.size(), 2u);
  EXPECT_EQ(stored.at(hash), m.crateBytes);
  // One copy of each mesh: shared by the parts and the log.
  EXPECT_EQ(afford::test::sqliteFileScalar(m.file(), "SELECT count(*) FROM meshes"), 2.0);
  EXPECT_TRUE(db.check().empty());
}

TEST(CommandLogMeshes, UndoingARemovalAfterReloadingGetsTheMeshBack) {
  MeshProject m;
  m.project.execute(removePart("crate"));
  {
    auto db = storage::ProjectDatabase::create(m.file());
    m.project.save(db);
  }
  // No part holds the crate's mesh now; the log does.
  auto db = storage::ProjectDatabase::open(m.file());
  EXPECT_EQ(afford::test::sqliteFileScalar(m.file(), "SELECT count(*) FROM part_meshes"), 1.0);
  EXPECT_EQ(afford::test::sqliteFileScalar(m.file(), "SELECT count(*) FROM meshes"), 2.0);
  Project loaded = Project::load(db);
  ASSERT_EQ(loaded.cell().parts.size(), 1u);
  loaded.undo();  // a stored entry: rebuilt by replaying the imports from the log's meshes
  ASSERT_EQ(loaded.cell().parts.size(), 2u);
  EXPECT_EQ(loaded.cell().parts[0].prefix, "crate");
  EXPECT_EQ(loaded.cell().parts[0].source.meshes.begin()->second, m.crateBytes);
  loaded.save(db);
  const CellDescription cell = storage::ProjectDatabase::open(m.file()).loadCell();
  EXPECT_EQ(cell.parts.at(0).source.meshes.begin()->second, m.crateBytes);
  // A new edit discards the redo branch (the removal); then the imports still refer to both.
  Project again = Project::load(storage::ProjectDatabase::open(m.file()));
  again.execute(setCellInfo("cell", "two mesh objects"));
  again.save(db);
  EXPECT_EQ(storage::ProjectDatabase::open(m.file()).loadCommandLogMeshes().size(), 2u);
}

TEST(CommandLogMeshes, MeshesNoEntryRefersToAnyMoreLeaveTheFile) {
  MeshProject m;
  auto db = storage::ProjectDatabase::create(m.file());
  m.project.save(db);
  m.project.undo();  // the bin's import becomes the redo branch: still logged, still kept
  m.project.save(db);
  EXPECT_EQ(db.loadCommandLogMeshes().size(), 2u);
  m.project.execute(setCellInfo("cell", "the crate only"));  // discards the branch
  m.project.save(db);
  EXPECT_EQ(db.loadCommandLogMeshes().size(), 1u);
  EXPECT_EQ(afford::test::sqliteFileScalar(m.file(), "SELECT count(*) FROM meshes"), 1.0);
  EXPECT_TRUE(db.check().empty());
}

TEST(CommandLogMeshes, PrintedLogsCarryTheBytesAndReplayInAnotherProject) {
  MeshProject m;
  const nlohmann::json done = m.project.doneCommands();
  ASSERT_EQ(done.size(), 2u);
  EXPECT_EQ(done[0]["parameters"]["part"]["source"]["meshes"].begin()->get<std::string>(),
            base64Encode(m.crateBytes));
  Project elsewhere;
  elsewhere.replay(done);
  EXPECT_SAME_STATE(elsewhere.state(), m.project.state());
  // A log entry by hash needs the bytes: without them it is refused, naming the hash.
  nlohmann::json byHash = done[0];
  MeshStore store;
  storeMeshesByHash(byHash, store);
  const std::string hash = storage::sha256Hex(m.crateBytes);
  try {
    commandFromJson(byHash);
    FAIL() << "a mesh by hash without the bytes was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(hash), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(commandFromJson(byHash, &store));
  inlineMeshes(byHash, store);
  EXPECT_EQ(byHash, done[0]);
}

TEST(CommandLogMeshes, LogsWithInlineMeshesAreReadAndStoredByHashWhenSaved) {
  MeshProject m;
  std::vector<storage::CommandLogEntry> inlineLog;
  for (const auto& e : m.project.doneCommands()) inlineLog.push_back({e.dump(), false});
  {
    auto db = storage::ProjectDatabase::create(m.file());
    db.saveProject(m.project.cell(), m.project.settings(), inlineLog);  // as schema 4–7 did
  }
  const std::size_t before = logBytes(m.file());
  auto db = storage::ProjectDatabase::open(m.file());
  Project loaded = Project::load(db);
  // The stored cell has every part's annotations set (storage keeps them as rows).
  ProjectState expected = m.project.state();
  for (CellPart& p : expected.cell.parts) p.annotations = annotationsOf(p);
  EXPECT_SAME_STATE(loaded.state(), expected);
  loaded.undo();
  loaded.redo();
  loaded.save(db);
  EXPECT_LT(logBytes(m.file()), before);
  EXPECT_EQ(db.loadCommandLogMeshes().size(), 2u);
}

TEST(CommandLogMeshes, AMissingMeshIsADamagedFileNamingTheEntry) {
  MeshProject m;
  {
    auto db = storage::ProjectDatabase::create(m.file());
    m.project.execute(removePart("bin"));
    m.project.save(db);
  }
  // The bin's bytes only the log referred to; remove them behind the project's back.
  const std::string bin = storage::sha256Hex(m.binBytes);
  afford::test::sqliteFileExec(m.file(), "DELETE FROM command_log_meshes WHERE hash = '" + bin +
                                             "'; DELETE FROM meshes WHERE hash = '" + bin + "'");
  const auto db = storage::ProjectDatabase::open(m.file());
  try {
    Project::load(db);
    FAIL() << "a log whose mesh bytes are missing was loaded";
  } catch (const storage::StorageError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("command log entry 1"), std::string::npos) << what;
    EXPECT_NE(what.find("does not hold"), std::string::npos) << what;
    EXPECT_NE(what.find(bin), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace afford::editor
