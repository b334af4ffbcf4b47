// The task diagnostics through the real `afford` executable: `afford check` and `afford solve`
// on projects broken in one way (written with `afford example -o` and modified through the
// storage API, since the CLI has no edit command).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "afford/storage/project_database.hpp"

namespace afford {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status = -1;
  std::string out;  // stdout and stderr
};

CliRun afford(const std::string& args, bool withStderr = true) {
  const std::string cmd = std::string(AFFORD_CLI) + " " + args + (withStderr ? " 2>&1" : "");
  CliRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

class DiagnosticsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("afford_diag_cli_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  /// The pick-place example as a project, with its cell changed by `edit`.
  std::string project(const std::function<void(CellDescription&)>& edit) {
    const std::string file = (dir_ / "cell.afford").string();
    const CliRun r = afford("example pick-place -o " + file);
    EXPECT_EQ(r.status, 0) << r.out;
    auto db = storage::ProjectDatabase::open(file);
    CellDescription cell = db.loadCell();
    edit(cell);
    db.saveCell(cell);
    return file;
  }
  std::size_t runs(const std::string& file) {
    const CliRun r = afford("runs " + file + " --json", false);
    EXPECT_EQ(r.status, 0) << r.out;
    return nlohmann::json::parse(r.out).size();
  }
  fs::path dir_;
};

void liftBox(CellDescription& cell) {
  cell.initialJointValues.at("box/root_joint")[2] += 0.3;
}

TEST_F(DiagnosticsCli, CheckReportsAFloatingBoxWithStatus2) {
  const std::string file = project(liftBox);
  const CliRun r = afford("check " + file);
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("error initial-floating: 'box'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("table/top"), std::string::npos) << r.out;

  const CliRun j = afford("check " + file + " --json", false);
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
  const CliRun r = afford("check " + file);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("warning rule-matches-nothing: rule 0"), std::string::npos) << r.out;
}

TEST_F(DiagnosticsCli, CheckOfTheExampleIsOk) {
  const std::string file = project([](CellDescription&) {});
  const CliRun r = afford("check " + file);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.find("  error "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ok (the cell builds, no error diagnostic)"), std::string::npos) << r.out;
}

TEST_F(DiagnosticsCli, SolveRefusesAnErrorAndStoresNoRun) {
  const std::string file = project(liftBox);
  const CliRun r = afford("solve " + file + " --time-limit 5");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("not solved: the task diagnostics found errors"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("initial-floating"), std::string::npos) << r.out;
  EXPECT_EQ(runs(file), 0u);

  const CliRun j = afford("solve " + file + " --json", false);
  EXPECT_EQ(j.status, 2) << j.out;
  const nlohmann::json out = nlohmann::json::parse(j.out);
  EXPECT_EQ(out["status"], "refused");
  EXPECT_FALSE(out["diagnostics"].empty());
}

TEST_F(DiagnosticsCli, NoDiagnosticsLetsTheSolveRun) {
  const std::string file = project(liftBox);
  const CliRun r = afford("solve " + file + " --no-diagnostics --time-limit 2 --json", false);
  // The planner runs and finds the start invalid (the box is in no state): not solved, 3.
  EXPECT_EQ(r.status, 3) << r.out;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_NE(out["status"], "refused");
  EXPECT_TRUE(out["diagnostics"].empty());
  EXPECT_EQ(runs(file), 1u);
}

TEST_F(DiagnosticsCli, SolveOfAGoodCellCarriesItsInfo) {
  const CliRun r = afford("solve --example pick-place --json", false);
  EXPECT_EQ(r.status, 0) << r.out;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  ASSERT_FALSE(out["diagnostics"].empty());
  for (const auto& d : out["diagnostics"]) EXPECT_EQ(d["severity"], "info") << d.dump();
}

}  // namespace
}  // namespace afford
