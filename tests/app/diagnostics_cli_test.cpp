// The task diagnostics through the real `afford` executable: `afford check` and `afford solve`
// on projects broken in one way (written with `afford example -o` and modified through the
// storage API, since the CLI has no edit command).
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "afford/storage/project_database.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

namespace fs = std::filesystem;

/// The real afford executable with `args`; stderr joins stdout unless `withStderr` is false.
test::CommandRun afford(const std::string& args, bool withStderr = true) {
  const std::string cmd = std::string(AFFORD_CLI) + " " + args + (withStderr ? " 2>&1" : "");
  return test::runCommand(cmd);
}

/// One project file per test in the temporary folder, removed (with its WAL files) at the end.
class DiagnosticsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    file_ = (fs::temp_directory_path() / (std::string("afford_diag_") + info->name() + ".afford"))
                .string();
    removeFiles();
  }
  void TearDown() override { removeFiles(); }
  void removeFiles() const {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(file_ + suffix, ec);
  }
  /// The pick-place example as a project, with its cell changed by `edit`.
  std::string project(const std::function<void(CellDescription&)>& edit) {
    const test::CommandRun r = afford("example pick-place -o " + file_);
    EXPECT_EQ(r.status, 0) << r.out;
    auto db = storage::ProjectDatabase::open(file_);
    CellDescription cell = db.loadCell();
    edit(cell);
    db.saveCell(cell);
    return file_;
  }
  std::size_t runs(const std::string& file) {
    const test::CommandRun r = afford("runs " + file + " --json", false);
    EXPECT_EQ(r.status, 0) << r.out;
    return nlohmann::json::parse(r.out).size();
  }
  std::string file_;
};

void liftBox(CellDescription& cell) {
  cell.initialJointValues.at("box/root_joint")[2] += 0.3;
}

TEST_F(DiagnosticsCli, CheckReportsAFloatingBoxWithStatus2) {
  const std::string file = project(liftBox);
  const test::CommandRun r = afford("check " + file);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("error initial-floating: 'box'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("table/top"), std::string::npos) << r.out;

  const test::CommandRun j = afford("check " + file + " --json", false);
  EXPECT_EQ(j.status, 2) << j.out;
  const nlohmann::json report = nlohmann::json::parse(j.out);
  EXPECT_FALSE(report["ok"].get<bool>());
  EXPECT_TRUE(report["findings"].empty()) << j.out;  // the file itself is fine
  bool found = false;
  for (const auto& d : report["diagnostics"])
    if (d["code"] == "initial-floating") {
      found = true;
      EXPECT_EQ(d["severity"], "error");
      EXPECT_EQ(d["subjects"][0], "box");
      EXPECT_FALSE(d["fix"].get<std::string>().empty());
    }
  EXPECT_TRUE(found) << j.out;
}

TEST_F(DiagnosticsCli, CheckPrintsWarningsButPasses) {
  const std::string file = project([](CellDescription& cell) {
    cell.graphRules.push_back({"arm/.*", "bxo/.*", false});
  });
  const test::CommandRun r = afford("check " + file);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("warning rule-matches-nothing: rule 0"), std::string::npos) << r.out;
}

TEST_F(DiagnosticsCli, CheckOfTheExampleIsOk) {
  const std::string file = project([](CellDescription&) {});
  const test::CommandRun r = afford("check " + file);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.find("  error "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ok (the cell builds, no error diagnostic)"), std::string::npos) << r.out;
}

TEST_F(DiagnosticsCli, SolveRefusesAnErrorAndStoresNoRun) {
  const std::string file = project(liftBox);
  const test::CommandRun r = afford("solve " + file + " --time-limit 5");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("not solved: the task diagnostics found errors"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("initial-floating"), std::string::npos) << r.out;
  EXPECT_EQ(runs(file), 0u);

  const test::CommandRun j = afford("solve " + file + " --json", false);
  EXPECT_EQ(j.status, 2) << j.out;
  const nlohmann::json out = nlohmann::json::parse(j.out);
  EXPECT_EQ(out["status"], "refused");
  EXPECT_FALSE(out["diagnostics"].empty());
}

TEST_F(DiagnosticsCli, NoDiagnosticsLetsTheSolveRun) {
  const std::string file = project(liftBox);
  const test::CommandRun r =
      afford("solve " + file + " --no-diagnostics --time-limit 2 --json", false);
  // The planner runs and finds the start invalid (the box is in no state): not solved, 3.
  EXPECT_EQ(r.status, 3) << r.out;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_NE(out["status"], "refused");
  EXPECT_TRUE(out["diagnostics"].empty());
  EXPECT_EQ(runs(file), 1u);
}

TEST_F(DiagnosticsCli, SolveOfAGoodCellCarriesItsInfo) {
  const test::CommandRun r = afford("solve --example pick-place --json", false);
  EXPECT_EQ(r.status, 0) << r.out;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  ASSERT_FALSE(out["diagnostics"].empty());
  for (const auto& d : out["diagnostics"]) EXPECT_EQ(d["severity"], "info") << d.dump();
}

}  // namespace
}  // namespace afford
