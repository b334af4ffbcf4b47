// Cells in the project file: every built-in example round-trips field by field and builds the
// same problem; meshes are stored once by content and reloaded cells build without the files;
// a save that fails half-way leaves the file as it was; saving the cell leaves runs alone;
// saving parses each part's URDF at most once, and not at all when it was stored before.
#include <gtest/gtest.h>

#include <fstream>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/io/urdf.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/storage/cell_hash.hpp"
#include "project_database_impl.hpp"
#include "storage_test_support.hpp"

namespace afford::storage {
namespace {

using test::TempFolder;

std::shared_ptr<const Problem> problemOf(const CellDescription& cell) {
  ProblemOptions options;
  options.computeAcm = false;  // graph sizes and the start do not depend on it
  return buildProblem(cell, ImportOptions(), options);
}

TEST(StorageCell, EveryExampleRoundTripsAndBuildsTheSameProblem) {
  TempFolder dir;
  auto db = ProjectDatabase::create(dir / "examples.afford");
  for (const ExampleInfo& info : listExamples()) {
    SCOPED_TRACE(info.name);
    CellDescription cell = exampleCell(info.name);
    for (CellPart& part : cell.parts) embedMeshes(part.source, ImportOptions());
    db.saveCell(cell);
    const CellDescription loaded = ProjectDatabase::open(dir / "examples.afford").loadCell();
    test::expectSameCell(cell, loaded);
    const auto original = problemOf(cell);
    const auto reloaded = problemOf(loaded);
    EXPECT_EQ(original->graph->states().size(), reloaded->graph->states().size());
    EXPECT_EQ(original->graph->transitions().size(), reloaded->graph->transitions().size());
    EXPECT_EQ(original->initial, reloaded->initial);
    EXPECT_EQ(original->goalJointValues, reloaded->goalJointValues);
  }
}

TEST(StorageCell, EmptyCellOfANewProject) {
  TempFolder dir;
  auto db = ProjectDatabase::create(dir / "new.afford");
  const CellDescription cell = db.loadCell();
  EXPECT_TRUE(cell.name.empty());
  EXPECT_TRUE(cell.parts.empty());
  EXPECT_EQ(db.loadSettings(), SolveSettings());
  EXPECT_TRUE(db.check().empty());
  EXPECT_THROW(ProjectDatabase::create(dir / "new.afford"), StorageError);
  OpenOptions overwrite;
  overwrite.overwrite = true;
  EXPECT_NO_THROW(ProjectDatabase::create(dir / "new.afford", overwrite));
}

/// Two environment parts whose URDFs use the same cube mesh, from two folders.
CellDescription meshCell(const TempFolder& dir) {
  CellDescription cell;
  cell.name = "meshes";
  for (const char* name : {"left", "right"}) {
    std::filesystem::create_directories(dir / name);
    test::writeCubeStl(dir / name / "cube.stl", 0.2);
    CellPart part;
    part.prefix = name;
    part.kind = PartKind::Environment;
    part.basePose = SE3::translation(Vector3(name[0] == 'l' ? -1.0 : 1.0, 0.0, 0.0));
    part.source.urdfName = std::string(name) + "/block.urdf";
    part.source.urdf = test::meshUrdf(name, "cube.stl");
    part.source.baseDirectory = (dir / name).string();
    embedMeshes(part.source, ImportOptions());
    cell.parts.push_back(part);
  }
  return cell;
}

std::int64_t meshRows(const std::filesystem::path& file) {
  const std::string dump = test::dumpContents(file);
  const auto from = dump.find("table meshes\n") + 13;
  const auto to = dump.find("table ", from);
  return std::count(dump.begin() + long(from), dump.begin() + long(to), '\n');
}

TEST(StorageCell, MeshesAreStoredOnceAndReloadedCellsNeedNoFile) {
  TempFolder dir;
  const CellDescription cell = meshCell(dir);
  ASSERT_EQ(cell.parts[0].source.meshes.size(), 1u);
  {
    auto db = ProjectDatabase::create(dir / "meshes.afford");
    db.saveCell(cell);
  }
  EXPECT_EQ(meshRows(dir / "meshes.afford"), 1);
  std::filesystem::remove_all(dir / "left");
  std::filesystem::remove_all(dir / "right");
  auto db = ProjectDatabase::open(dir / "meshes.afford");
  const CellDescription loaded = db.loadCell();
  test::expectSameCell(cell, loaded);
  const Cell built = buildCell(loaded, ImportOptions());
  ASSERT_EQ(built.model->collisionGeometries.size(), 2u);
  const auto* mesh = std::get_if<MeshShape>(&built.model->collisionGeometries[0].shape);
  ASSERT_NE(mesh, nullptr);
  ASSERT_TRUE(mesh->mesh);
  EXPECT_EQ(mesh->mesh->triangles.size(), 12u);
  EXPECT_TRUE(db.check().empty());
  // A new cell without the mesh drops the bytes no part uses any more.
  CellDescription empty;
  db.saveCell(empty);
  EXPECT_EQ(meshRows(dir / "meshes.afford"), 0);
}

TEST(StorageCell, MeshesNotEmbeddedAreRefused) {
  TempFolder dir;
  CellDescription cell = meshCell(dir);
  cell.parts[1].source.meshes.clear();
  auto db = ProjectDatabase::create(dir / "refused.afford");
  try {
    db.saveCell(cell);
    FAIL() << "saved a part whose meshes are not embedded";
  } catch (const StorageError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("refused.afford"), std::string::npos) << what;
    EXPECT_NE(what.find("part 'right'"), std::string::npos) << what;
    EXPECT_NE(what.find("embedMeshes"), std::string::npos) << what;
  }
}

TEST(StorageCell, AFailedSaveLeavesTheFileAsItWas) {
  TempFolder dir;
  const auto file = dir / "atomic.afford";
  auto db = ProjectDatabase::create(file);
  CellDescription first = exampleCell("pick-place");
  db.saveCell(first);
  const RunId run = db.beginRun(SolveSettings(), cellHash(CellDescription()));
  const std::string before = test::dumpContents(file);
  const CellDescription loadedBefore = db.loadCell();

  // The second part is refused after the first was written (its mesh map lacks the URDF's
  // collision mesh), and a third case fails on the database's own constraint (a repeated
  // prefix) after two parts were written.
  CellDescription badMeshes = meshCell(dir);
  badMeshes.parts[1].source.meshes = {{"other.stl", "not the cube"}};
  EXPECT_THROW(db.saveCell(badMeshes), StorageError);
  EXPECT_EQ(test::dumpContents(file), before);

  CellDescription repeated = exampleCell("swap");
  repeated.parts.push_back(repeated.parts[0]);
  try {
    db.saveCell(repeated);
    FAIL() << "saved a repeated prefix";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("part '" + repeated.parts[0].prefix + "'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(test::dumpContents(file), before);
  test::expectSameCell(loadedBefore, db.loadCell());
  EXPECT_EQ(db.loadRun(run).status, RunStatus::Running);
}

TEST(StorageCell, SavingTheCellLeavesRunsAndSettingsAlone) {
  TempFolder dir;
  auto db = ProjectDatabase::create(dir / "runs.afford");
  SolveSettings settings;
  settings.planner = "mrrt";
  settings.plannerParameters = {"range=0.2", "goal-bias=0.1"};
  settings.optimizer = "none";
  settings.seed = 0xfedcba9876543210ull;  // above 2^63: stored bit-cast
  settings.timeLimit = 12.5;
  settings.maxIterations = 400;
  settings.threads = 3;
  db.saveSettings(settings);
  db.saveCell(exampleCell("drawer"));
  const RunId run = db.beginRun(settings, cellHash(CellDescription()));
  RunResult result;
  result.status = RunStatus::Timeout;
  result.statistics.iterations = 7;
  db.completeRun(run, result);
  const auto runsBefore = db.listRuns();
  db.saveCell(exampleCell("stack"));
  EXPECT_EQ(db.loadSettings(), settings);
  const auto runsAfter = db.listRuns();
  ASSERT_EQ(runsAfter.size(), 1u);
  EXPECT_EQ(runsAfter[0].endedAt, runsBefore[0].endedAt);
  EXPECT_EQ(db.loadRun(run).settings, settings);
  EXPECT_EQ(db.loadCell().name, exampleCell("stack").name);
  SolveSettings bad;
  bad.threads = 0;
  EXPECT_THROW(db.saveSettings(bad), std::invalid_argument);
}

/// The URDF parses saving `cell` takes.
std::size_t parsesSaving(ProjectDatabase& db, const CellDescription& cell) {
  const std::size_t before = detail::storedUrdfParseCount();
  db.saveCell(cell);
  return detail::storedUrdfParseCount() - before;
}

TEST(StorageCell, SavingParsesEachPartsUrdfAtMostOnce) {
  TempFolder dir;
  auto db = ProjectDatabase::create(dir / "parses.afford");
  const CellDescription cell = exampleCell("pick-place");
  // The arm's grippers come from its SRDF with finger joints derived from its kinematic tree:
  // that tree and the check of its sources are one parse, not two.
  std::size_t derived = 0;
  for (const CellPart& part : cell.parts)
    if (part.kind == PartKind::Robot && !part.annotations && !annotationsOf(part).grippers.empty())
      ++derived;
  ASSERT_GT(derived, 0u);
  EXPECT_EQ(parsesSaving(db, cell), cell.parts.size());
  const CellDescription loaded = db.loadCell();
  test::expectSameCell(cell, loaded);
  EXPECT_EQ(cellHash(loaded), cellHash(cell));
  // Loaded parts carry their annotations and their sources are stored: nothing to parse.
  EXPECT_EQ(parsesSaving(db, loaded), 0u);
  test::expectSameCell(cell, db.loadCell());
  // As built again, only the parts whose finger joints need the tree are parsed.
  EXPECT_EQ(parsesSaving(db, cell), derived);
  test::expectSameCell(cell, db.loadCell());
}

TEST(StorageCell, SourcesChangedSinceTheyWereStoredAreCheckedAgain) {
  TempFolder dir;
  auto db = ProjectDatabase::create(dir / "changed.afford");
  const CellDescription cell = meshCell(dir);
  EXPECT_EQ(parsesSaving(db, cell), 2u);
  EXPECT_EQ(parsesSaving(db, cell), 0u);
  // The same URDF with other mesh bytes, then another URDF with the same bytes: each is
  // parsed again, and refused when its collision mesh does not load.
  CellDescription otherBytes = cell;
  otherBytes.parts[1].source.meshes.begin()->second = "not an STL file";
  EXPECT_THROW(db.saveCell(otherBytes), StorageError);
  CellDescription otherUrdf = cell;
  otherUrdf.parts[1].source.urdf = test::meshUrdf("right", "elsewhere.stl");
  EXPECT_THROW(db.saveCell(otherUrdf), StorageError);
  CellDescription renamedRobot = cell;
  renamedRobot.parts[1].source.urdf = test::meshUrdf("right-renamed", "cube.stl");
  EXPECT_EQ(parsesSaving(db, renamedRobot), 1u);
  test::expectSameCell(renamedRobot, db.loadCell());
}

}  // namespace
}  // namespace afford::storage
