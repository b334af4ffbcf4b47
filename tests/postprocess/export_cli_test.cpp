// `afford export --format <post-processor>` and `afford post-processors` run as real processes
// on a real project file: a program is written and recorded; bad input (an unknown robot or
// format, a run that was not solved, a parameter out of range) exits 2 with a message naming
// the value and writes nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "afford/session/program_export.hpp"
#include "afford/storage/project_database.hpp"
#include "test_support.hpp"

namespace afford {
namespace {

test::CommandRun afford(const std::string& args) {
  return test::runCommand(std::string(AFFORD_CLI) + " " + args + " 2>&1");
}

class ExportCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = std::filesystem::temp_directory_path() /
              ("afford-export-cli-" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder_);
    project_ = (folder_ / "cell.afford").string();
    const auto made = afford("example pick-place -o " + project_);
    ASSERT_EQ(made.status, 0) << made.out;
    solve_ = afford("solve " + project_ + " --seed 3 --max-iterations 20000 --acm-samples 500");
    unsolved_ = afford("solve " + project_ + " --seed 3 --max-iterations 1 --acm-samples 100");
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    std::filesystem::remove_all(folder_, ec);
  }
  static inline std::filesystem::path folder_;
  static inline std::string project_;
  static inline test::CommandRun solve_, unsolved_;
};

bool emptyOrAbsent(const std::filesystem::path& dir) {
  return !std::filesystem::exists(dir) || std::filesystem::is_empty(dir);
}

TEST_F(ExportCli, WritesAProgramAndRecordsIt) {
  ASSERT_EQ(solve_.status, 0) << solve_.out;
  const auto out = folder_ / "ur";
  const auto run = afford("export " + project_ + " --run 1 --format urscript --robot arm --param " +
                          "gripper_output=2 --out " + out.string());
  ASSERT_EQ(run.status, 0) << run.out;
  EXPECT_TRUE(std::filesystem::exists(out / "arm.script")) << run.out;
  EXPECT_NE(run.out.find("recorded as export"), std::string::npos) << run.out;
  storage::OpenOptions ro;
  ro.readOnly = true;
  const auto db = storage::ProjectDatabase::open(project_, ro);
  const auto exports = db.listExports();
  ASSERT_FALSE(exports.empty());
  EXPECT_EQ(exports.back().postProcessor, "urscript");
  EXPECT_EQ(exports.back().parameters, std::vector<std::string>{"gripper_output=2"});
  EXPECT_EQ(exports.back().files, std::vector<std::string>{"arm.script"});
  EXPECT_EQ(db.schemaVersion(), storage::kSchemaVersion);
}

TEST_F(ExportCli, RefusesBadInputWithExitTwoAndWritesNothing) {
  ASSERT_EQ(solve_.status, 0) << solve_.out;
  const auto out = folder_ / "refused";
  struct Case {
    std::string args, expected;
  };
  const std::vector<Case> cases = {
      {"--run 1 --format krl --robot nobody", "robots: arm"},
      {"--run 1 --format krl", "needs --robot NAME (robots: arm)"},
      {"--run 1 --format fanuc --robot arm", "urscript"},
      {"--run 1 --format urscript --robot arm --param period=5", "period"},
      {"--run 1 --format rapid --robot arm --param max_zone=-1", "max_zone"},
      {"--run 2 --format rapid --robot arm", "run 2"},
      {"--run 1 --format json --robot arm -o x.json", "--robot"},
  };
  for (const Case& c : cases) {
    const auto run = afford("export " + project_ + " " + c.args + " --out " + out.string());
    EXPECT_EQ(run.status, 2) << c.args << "\n" << run.out;
    EXPECT_NE(run.out.find(c.expected), std::string::npos) << c.args << "\n" << run.out;
    EXPECT_TRUE(emptyOrAbsent(out)) << c.args;
  }
  // Run 2 stopped after one iteration: not solved.
  EXPECT_NE(unsolved_.status, 0) << unsolved_.out;
}

TEST_F(ExportCli, ListsThePostProcessorsWithTheirParameters) {
  const auto text = afford("post-processors");
  ASSERT_EQ(text.status, 0) << text.out;
  for (const char* piece : {"urscript", "rapid", "krl", "joint-trajectory", "blend_radius",
                            "sync_names", "6 robot axes + 6 external axes"})
    EXPECT_NE(text.out.find(piece), std::string::npos) << piece;
  const auto json = afford("post-processors --json");
  ASSERT_EQ(json.status, 0) << json.out;
  const auto parsed = nlohmann::json::parse(json.out);
  std::set<std::string> names;
  for (const auto& p : parsed["post_processors"]) {
    names.insert(p["name"].get<std::string>());
    EXPECT_FALSE(p["parameters"].empty());
  }
  for (const char* n : {"urscript", "rapid", "krl", "joint-trajectory"})
    EXPECT_TRUE(names.count(n));
}

}  // namespace
}  // namespace afford
