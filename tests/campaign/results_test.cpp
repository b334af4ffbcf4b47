// Result files (JSON round trip, atomic replacement, damaged files read as failures, task
// states) and their merge into OMPL's benchmark database, read back with SQLite the way
// Planner Arena reads it.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "afford/campaign/collect.hpp"
#include "afford/campaign/report.hpp"
#include "sqlite_scalar.hpp"

namespace afford::campaign {
namespace fs = std::filesystem;
namespace {

class ResultsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("afford_results_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    campaign_ = parseCampaignString(
        "problems: [{example: drawer}, {example: pick-place}]\n"
        "planners:\n  - planner: mrrt\n    grid: {goal_bias: [0.1, 0.3]}\n"
        "seeds: 5\ntime_limit: 4\nresults: out\n",
        "r.yaml", dir_);
    tasks_ = planTasks(campaign_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A plausible finished result for task i: solved when i is not a multiple of 3.
  TaskResult synthetic(std::size_t i) const {
    TaskResult r = resultSkeleton(campaign_, tasks_[i]);
    r.outcome = i % 3 == 0 ? Outcome::TimeLimit : Outcome::Solved;
    r.planningTime = 0.1 * double(i + 1);
    r.totalTime = r.planningTime + 0.05;
    r.statistics.nodes = 10 + i;
    r.statistics.iterations = 100 + std::int64_t(i);
    r.statistics.leaves = 3;
    r.statistics.eDistribution = 0.01 * double(i);
    r.statistics.eFoliation = 0.5;
    r.statistics.pathLength = 2.0 + double(i);
    r.statistics.optimizedLength = 1.5 + double(i);
    r.statistics.duration = 4.0;
    r.statistics.transitions = {{"grasp", 10, 2, 1, 1, 6}, {"release", 4, 0, 0, 4, 0}};
    r.progress = {{0.0, 0, 1, 1}, {0.05, 10, 5, 2}, {0.1, 20, 9, 3}};
    return r;
  }

  fs::path dir_;
  Campaign campaign_;
  std::vector<Task> tasks_;
};

TEST_F(ResultsTest, JsonRoundTripKeepsEveryField) {
  const TaskResult r = synthetic(4);
  const TaskResult back = resultFromJson(toJson(r), "x.json");
  EXPECT_EQ(back.hash, r.hash);
  EXPECT_EQ(back.index, 4u);
  EXPECT_EQ(back.problem, "drawer");
  EXPECT_EQ(back.configuration, "mrrt[goal_bias=0.1]");
  EXPECT_EQ(back.plannerParameters, r.plannerParameters);
  EXPECT_EQ(back.outcome, Outcome::Solved);
  EXPECT_DOUBLE_EQ(back.planningTime, r.planningTime);
  EXPECT_EQ(back.statistics.nodes, r.statistics.nodes);
  EXPECT_DOUBLE_EQ(back.statistics.eDistribution, r.statistics.eDistribution);
  ASSERT_EQ(back.statistics.transitions.size(), 2u);
  EXPECT_EQ(back.statistics.transitions[0].name, "grasp");
  EXPECT_EQ(back.statistics.transitions[0].projectionFailures, 2);
  ASSERT_EQ(back.progress.size(), 3u);
  EXPECT_EQ(back.progress[2].iterations, 20);
  EXPECT_EQ(back.host, r.host);
  EXPECT_EQ(back.version, r.version);
  try {
    resultFromJson("{\"format\": \"afford-campaign-result\", \"format_version\": 1}", "y.json");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("y.json"), std::string::npos) << e.what();
  }
}

TEST_F(ResultsTest, StatesFollowMarkersAndResults) {
  const ResultStore store(campaign_.resultsDir);
  const Task& t = tasks_[1];
  EXPECT_EQ(store.state(t), TaskState::Pending);
  store.markStarted(t.hash);
  EXPECT_EQ(store.state(t), TaskState::Started);
  TaskResult failed = resultSkeleton(campaign_, t);
  failed.outcome = Outcome::Crashed;
  failed.message = "killed by signal 9";
  store.write(failed);
  EXPECT_EQ(store.state(t), TaskState::Failed);
  EXPECT_FALSE(fs::exists(store.startedPath(t.hash)));
  store.write(synthetic(1));  // the retry replaces the failure
  EXPECT_EQ(store.state(t), TaskState::Finished);
  // No temporary file is left beside the result.
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(store.folder() / "tasks"))
    files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  // A damaged result is a failure to retry, not a crash of status or collect.
  std::ofstream(store.resultPath(t.hash)) << "{\"format\": \"afford-campaign-res";
  EXPECT_EQ(store.state(t), TaskState::Failed);
  EXPECT_NE(store.read(t.hash)->message.find("malformed"), std::string::npos);
}

TEST_F(ResultsTest, CollectWritesPlannerArenaTablesWithEveryTaskOnce) {
  const ResultStore store(campaign_.resultsDir);
  for (std::size_t i = 0; i < tasks_.size(); ++i)
    if (i != 7) store.write(synthetic(i));  // task 7 never ran
  TaskResult crashed = resultSkeleton(campaign_, tasks_[8]);
  crashed.outcome = Outcome::Crashed;
  store.write(crashed);
  const CampaignProgress progress = scanProgress(store, tasks_);
  EXPECT_EQ(progress.finished, tasks_.size() - 2);
  EXPECT_EQ(progress.failed, 1u);
  EXPECT_EQ(progress.pending, 1u);
  Collected c = collectResults(store, tasks_);
  ASSERT_EQ(c.finished.size(), tasks_.size() - 2);
  EXPECT_EQ(c.failed.size(), 1u);
  EXPECT_EQ(c.missing, 1u);
  c.finished.push_back(c.finished.front());  // read twice: still one run
  const fs::path db = dir_ / "benchmark.db";
  writeCampaignDatabase(campaign_, c.finished, db);
  EXPECT_FALSE(fs::exists(db.string() + ".tmp"));

  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  const auto scalar = [&](const std::string& sql) { return test::sqliteScalar(h, sql); };

  // Planner Arena reads columns 13 and beyond of `experiments` as problem parameters: there
  // are exactly OMPL's twelve.
  EXPECT_EQ(scalar("SELECT count(*) FROM pragma_table_info('experiments')"), 12);
  EXPECT_EQ(scalar("SELECT count(*) FROM experiments"), 2);
  EXPECT_EQ(scalar("SELECT count(*) FROM plannerConfigs"), 2);
  EXPECT_EQ(scalar("SELECT count(*) FROM runs"), double(tasks_.size() - 2));
  EXPECT_EQ(scalar("SELECT count(DISTINCT task_hash) FROM afford_tasks"),
            double(tasks_.size() - 2));
  // Planner Arena's join: plannerConfigs ⋈ runs ⋈ experiments, every run in it.
  EXPECT_EQ(scalar("SELECT count(*) FROM plannerConfigs p JOIN runs r ON p.id = r.plannerid "
                   "JOIN experiments e ON r.experimentid = e.id"),
            double(tasks_.size() - 2));
  EXPECT_EQ(scalar("SELECT count(*) FROM runs r JOIN progress g ON g.runid = r.id"),
            3.0 * double(tasks_.size() - 2));
  EXPECT_EQ(scalar("SELECT count(*) FROM enums WHERE name = 'status'"), 5);
  // Run values: task 4 (drawer, goal_bias 0.1, seed 5) solved in 0.5 s with 14 nodes.
  EXPECT_EQ(scalar("SELECT r.solved FROM runs r JOIN afford_tasks t ON t.runid = r.id WHERE "
                   "t.task_hash = '" +
                   tasks_[4].hash + "'"),
            1);
  EXPECT_DOUBLE_EQ(scalar("SELECT r.time FROM runs r JOIN afford_tasks t ON t.runid = r.id "
                          "WHERE t.task_hash = '" +
                          tasks_[4].hash + "'"),
                   0.5);
  EXPECT_EQ(scalar("SELECT r.graph_states FROM runs r JOIN afford_tasks t ON t.runid = r.id "
                   "WHERE t.task_hash = '" +
                   tasks_[4].hash + "'"),
            14);
  EXPECT_EQ(scalar("SELECT e.name = 'drawer' AND p.name = 'mrrt[goal_bias=0.1]' AND r.seed = 5 "
                   "FROM runs r JOIN afford_tasks t ON t.runid = r.id JOIN experiments e ON "
                   "e.id = r.experimentid JOIN plannerConfigs p ON p.id = r.plannerid WHERE "
                   "t.task_hash = '" +
                   tasks_[4].hash + "'"),
            1);
  // Unsolved runs have no path length (OMPL stores NULL); status is the enum's 'time limit'.
  EXPECT_EQ(scalar("SELECT count(*) FROM runs WHERE solved = 0 AND solution_length IS NULL AND "
                   "status = (SELECT value FROM enums WHERE description = 'time limit')"),
            scalar("SELECT count(*) FROM runs WHERE solved = 0"));
  EXPECT_EQ(scalar("SELECT sum(tries) FROM afford_transitions WHERE transition = 'grasp'"),
            10.0 * double(tasks_.size() - 2));
  EXPECT_EQ(scalar("SELECT runcount FROM experiments WHERE name = 'pick-place'"), 5);
  EXPECT_EQ(scalar("SELECT count(*) FROM pragma_foreign_key_check"), 0);
  sqlite3_close(h);
}

TEST_F(ResultsTest, ReportDrawsThreeSvgPlots) {
  std::vector<TaskResult> finished;
  for (std::size_t i = 0; i < tasks_.size(); ++i) finished.push_back(synthetic(i));
  const auto paths = writeReport(campaign_, finished, dir_ / "report");
  ASSERT_EQ(paths.size(), 3u);
  for (const fs::path& p : paths) {
    std::ifstream in(p);
    const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(svg.rfind("<svg ", 0), 0u) << p;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << p;
    EXPECT_NE(svg.find("pick-place"), std::string::npos) << p;
  }
  std::ifstream in(paths[2]);
  const std::string heat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // grasp: 4 of 10 tries failed in every run; release: every try failed.
  EXPECT_NE(heat.find("0.40 of 50"), std::string::npos);
  EXPECT_NE(heat.find("1.00 of 20"), std::string::npos);
  EXPECT_THROW(writeReport(campaign_, {}, dir_ / "empty"), std::invalid_argument);
}

}  // namespace
}  // namespace afford::campaign
