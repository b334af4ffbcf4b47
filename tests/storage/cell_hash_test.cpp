// The cell hash a run is bound to: every edit of the task model changes it (a run solved
// before is then stale), the fields that change no solve leave it, a cell with the default
// task hashes as the documented byte stream without any task field, and a round trip
// through the project file keeps it.
#include <gtest/gtest.h>

#include <functional>
#include <set>

#include "afford/cell/examples.hpp"
#include "afford/storage/cell_hash.hpp"
#include "afford/storage/sha256.hpp"
#include "storage_test_support.hpp"

namespace afford::storage {
namespace {

struct Edit {
  const char* name;
  std::function<void(CellDescription&)> apply;
};

/// One edit of each field of the task model (and of each part of a compound field).
std::vector<Edit> taskEdits() {
  return {
      {"initial grasp",
       [](auto& c) {
         c.task.initialGrasps.push_back({"arm/gripper", "box/h1"});
       }},
      {"goal grasp",
       [](auto& c) {
         c.task.goalGrasps.push_back({"arm/gripper", "box/h1"});
       }},
      {"goal configuration", [](auto& c) { c.task.goalConfiguration["arm/joint1"] = {0.5}; }},
      {"locked joint",
       [](auto& c) {
         c.task.lockedJoints.push_back({"arm/joint1", {0.1}, {}});
       }},
      {"locked joint's states",
       [](auto& c) {
         c.task.lockedJoints.push_back({"arm/joint1", {0.1}, {"free"}});
       }},
      {"locked joint's value",
       [](auto& c) {
         c.task.lockedJoints.push_back({"arm/joint1", {0.2}, {}});
       }},
      {"state rule",
       [](auto& c) {
         c.task.stateRules.push_back({{"arm/.*"}, {""}, false});
       }},
      {"state rule allowing",
       [](auto& c) {
         c.task.stateRules.push_back({{"arm/.*"}, {""}, true});
       }},
      {"balance",
       [](auto& c) {
         c.task.balance.push_back({"arm", "arm/joint1", "arm/joint2", {}});
       }},
      {"balance's centre-of-mass mask",
       [](auto& c) {
         c.task.balance.push_back({"arm", "arm/joint1", "arm/joint2", {}, {true, true, false}});
       }},
      {"balance's centre-of-mass joints",
       [](auto& c) {
         c.task.balance.push_back({"arm", "arm/joint1", "arm/joint2", {"arm/joint3"}});
       }},
      {"pair type margin", [](auto& c) { c.task.pairTypeMargins.robotObject = 0.01; }},
      {"another pair type margin",
       [](auto& c) { c.task.pairTypeMargins.objectEnvironment = 0.01; }},
      {"margin override",
       [](auto& c) {
         c.task.marginOverrides.push_back({"arm", "", 0.01});
       }},
      {"margin override of a pair",
       [](auto& c) {
         c.task.marginOverrides.push_back({"arm", "box", 0.01});
       }},
      {"margin override of another size",
       [](auto& c) {
         c.task.marginOverrides.push_back({"arm", "", 0.02});
       }},
      {"disabled pair",
       [](auto& c) {
         c.task.disabledPairs.push_back({"arm/link1", "box/body"});
       }},
      {"preplacement distance",
       [](auto& c) {
         c.task.preplacementDistances.push_back({"box", "", 0.1});
       }},
      {"preplacement distance of a contact",
       [](auto& c) {
         c.task.preplacementDistances.push_back({"box", "box/bottom", 0.1});
       }},
      {"projection tolerance", [](auto& c) { c.task.projectionTolerance = 2e-3; }},
      {"error threshold", [](auto& c) { c.task.errorThreshold = 1e-5; }},
      {"projection iterations", [](auto& c) { c.task.maxProjectionIterations = 40; }},
      {"joint position bounds",
       [](auto& c) {
         c.task.jointLimits.push_back({"arm/elbow_joint", {-1.0}, {1.0}, {}, {}});
       }},
      {"joint velocity limit",
       [](auto& c) {
         c.task.jointLimits.push_back({"arm/shoulder_pan_joint", {}, {}, {1.0}, {}});
       }},
      {"joint acceleration limit",
       [](auto& c) {
         c.task.jointLimits.push_back({"arm/wrist_1_joint", {}, {}, {}, {1.0}});
       }},
      {"velocity scaling", [](auto& c) { c.task.velocityScaling = 0.5; }},
      {"acceleration scaling", [](auto& c) { c.task.accelerationScaling = 0.5; }},
      {"finger joints",
       [](auto& c) {
         for (CellPart& part : c.parts) {
           PartAnnotations a = annotationsOf(part);
           if (a.grippers.empty()) continue;
           a.grippers[0].fingers.push_back({"arm/finger", 0.04, 0.0});
           part.annotations = a;
           return;
         }
       }},
  };
}

TEST(StorageCellHash, EveryTaskEditChangesTheHash) {
  const CellDescription base = exampleCell("pick-place");
  std::set<std::string> hashes{cellHash(base)};
  for (const Edit& edit : taskEdits()) {
    SCOPED_TRACE(edit.name);
    CellDescription edited = base;
    edit.apply(edited);
    const std::string hash = cellHash(edited);
    EXPECT_NE(hash, cellHash(base));
    // No two edits collide either: each field has its own place in the stream.
    EXPECT_TRUE(hashes.insert(hash).second);
  }
}

TEST(StorageCellHash, FieldsThatChangeNoSolveLeaveTheHash) {
  const CellDescription base = exampleCell("pick-place");
  CellDescription renamed = base;
  renamed.name = "another name";
  renamed.summary = "another summary";
  for (CellPart& part : renamed.parts) {
    part.source.urdfName = "elsewhere/" + part.source.urdfName;
    part.source.srdfName = "elsewhere/" + part.source.srdfName;
    part.source.baseDirectory = "/elsewhere";
  }
  EXPECT_EQ(cellHash(renamed), cellHash(base));
}

/// The fingerprint's encoding of one integer: 8 bytes, little-endian.
std::string le64(std::uint64_t v) {
  std::string out(8, '\0');
  for (int b = 0; b < 8; ++b) out[std::size_t(b)] = char((v >> (8 * b)) & 0xff);
  return out;
}

TEST(StorageCellHash, TheDefaultTaskAddsNothingToTheStream) {
  // An empty cell: the version tag, then the counts of parts, initial values, goal values,
  // graph rules and weights, each zero, and no task field.
  const std::string tag = "afford cell 1";
  std::string stream = le64(tag.size()) + tag;
  for (int k = 0; k < 5; ++k) stream += le64(0);
  CellDescription empty;
  empty.name = "named";
  EXPECT_EQ(cellHash(empty), sha256Hex(stream));
  empty.task.errorThreshold = 1e-6;
  EXPECT_NE(cellHash(empty), sha256Hex(stream));
}

TEST(StorageCellHash, ARoundTripKeepsTheHashAndATaskEditMakesARunStale) {
  test::TempFolder dir;
  auto db = ProjectDatabase::create(dir / "hash.afford");
  CellDescription cell = exampleCell("pick-place");
  for (const Edit& edit : taskEdits())
    if (std::string(edit.name).find("balance") == std::string::npos) edit.apply(cell);
  cell.task.balance.push_back({"arm", "arm/joint1", "arm/joint2", {"arm/joint3"}, {1, 1, 0}});
  db.saveCell(cell);
  const CellDescription loaded = ProjectDatabase::open(dir / "hash.afford").loadCell();
  EXPECT_EQ(loaded.task, cell.task);
  EXPECT_EQ(cellHash(loaded), cellHash(cell));
  EXPECT_EQ(db.storedCellHash(), cellHash(cell));

  const RunId run = db.beginRun(SolveSettings(), db.storedCellHash());
  CellDescription unlocked = loaded;
  unlocked.task.lockedJoints.clear();
  db.saveCell(unlocked);
  EXPECT_NE(db.loadRun(run).cellHash, db.storedCellHash());
}

}  // namespace
}  // namespace afford::storage
