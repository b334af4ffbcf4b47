// `afford campaign` as a real process on this machine: plan, run with worker processes, a worker
// killed mid-task (stored as crashed, retried by the next run), a task with a bad planner
// (stored as an error naming it), status, collect and the Slurm script of what is left.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "afford/campaign/collect.hpp"
#include "cli_runner.hpp"

namespace afford {
namespace {
namespace fs = std::filesystem;
using test::CliRun;

class CampaignCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("afford_campaign_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  fs::path dir_;
};

const char* kFast =
    "problems: [{example: drawer}, {example: pick-place}]\n"
    "planners: [{planner: mrrt}]\n"
    "seeds: 3\ntime_limit: 20\nacm_samples: 200\n";

TEST_F(CampaignCli, PlanListsEveryTaskWithTheLibrarysHash) {
  const std::string file = write("c.yaml", kFast);
  const CliRun r = test::runAfford("campaign plan " + file);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto tasks = campaign::planTasks(campaign::loadCampaignFile(file));
  ASSERT_EQ(tasks.size(), 6u);
  EXPECT_NE(r.out.find("= 6 tasks"), std::string::npos) << r.out;
  for (const campaign::Task& t : tasks)
    EXPECT_NE(r.out.find(std::to_string(t.index) + "\t" + t.hash), std::string::npos) << t.hash;
  EXPECT_NE(r.out.find("plan digest: " + campaign::planDigest(tasks)), std::string::npos);
  const CliRun bad = test::runAfford("campaign plan " + write("bad.yaml", "problem: []\n"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("bad.yaml:1: problem: unknown key 'problem' (did you mean 'problems'?)"),
            std::string::npos)
      << bad.out;
}

TEST_F(CampaignCli, RunWorkersThenSkipFinishedAndCollect) {
  const std::string file = write("c.yaml", kFast);
  const CliRun r = test::runAfford("campaign run " + file + " --jobs 2");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("finished 6 of 6"), std::string::npos) << r.out;
  const campaign::ResultStore store(dir_ / "c.results");
  const auto tasks = campaign::planTasks(campaign::loadCampaignFile(file));
  for (const campaign::Task& t : tasks) {
    const auto result = store.read(t.hash);
    ASSERT_TRUE(result) << t.index;
    EXPECT_EQ(result->outcome, campaign::Outcome::Solved) << t.index << " " << result->message;
    EXPECT_EQ(result->seed, t.seed);
    EXPECT_GT(result->statistics.nodes, 0u);
    EXPECT_FALSE(result->progress.empty());
  }
  const CliRun again = test::runAfford("campaign run " + file + " --jobs 2");
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find("6 already finished, 0 to run"), std::string::npos) << again.out;
  const CliRun status = test::runAfford("campaign status " + file);
  EXPECT_NE(status.out.find("finished 6 (solved 6), failed 0"), std::string::npos) << status.out;
  const CliRun collect = test::runAfford("campaign collect " + file);
  ASSERT_EQ(collect.status, 0) << collect.out;
  EXPECT_TRUE(fs::exists(dir_ / "c.results" / "benchmark.db"));
  EXPECT_NE(collect.out.find("wrote 6 runs"), std::string::npos) << collect.out;
  const CliRun report =
      test::runAfford("campaign report " + file + " -o " + (dir_ / "plots").string());
  ASSERT_EQ(report.status, 0) << report.out;
  EXPECT_TRUE(fs::exists(dir_ / "plots" / "success-over-time.svg"));
  EXPECT_TRUE(fs::exists(dir_ / "plots" / "transition-failures.svg"));
  // All finished: nothing to submit.
  EXPECT_NE(test::runAfford("campaign submit " + file + " --slurm --dry-run")
                .out.find("nothing to submit"),
            std::string::npos);
}

TEST_F(CampaignCli, KilledWorkerIsStoredAsCrashedAndRetried) {
  // flip takes about 2 s per seed: long enough to be killed while it runs.
  const std::string file =
      write("k.yaml",
            "problems: [{example: flip}]\nplanners: [{planner: mrrt}]\nseeds: 1\ntime_limit: 3\n"
            "acm_samples: 200\n");
  const auto tasks = campaign::planTasks(campaign::loadCampaignFile(file));
  const campaign::ResultStore store(dir_ / "k.results");
  std::thread runner([&] { test::runAfford("campaign run " + file + " --jobs 1"); });
  // The worker writes its started marker (holding its pid) before it loads the problem.
  pid_t worker = 0;
  for (int k = 0; k < 200 && worker == 0; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream marker(store.startedPath(tasks[0].hash));
    std::string host;
    if (marker >> host >> worker) break;
    worker = 0;
  }
  ASSERT_GT(worker, 0) << "no worker started within 10 s";
  ::kill(worker, SIGKILL);
  runner.join();
  const auto crashed = store.read(tasks[0].hash);
  ASSERT_TRUE(crashed);
  EXPECT_EQ(crashed->outcome, campaign::Outcome::Crashed);
  EXPECT_NE(crashed->message.find("killed by signal 9"), std::string::npos) << crashed->message;
  const CliRun status = test::runAfford("campaign status " + file);
  EXPECT_NE(status.out.find("failed: task 0"), std::string::npos) << status.out;
  // The dry-run script submits the failed task again.
  const CliRun script = test::runAfford("campaign submit " + file + " --slurm --dry-run");
  EXPECT_NE(script.out.find("#SBATCH --array=0\n"), std::string::npos) << script.out;
  const CliRun retry = test::runAfford("campaign run " + file);
  ASSERT_EQ(retry.status, 0) << retry.out;
  EXPECT_TRUE(campaign::isFinished(store.read(tasks[0].hash)->outcome));
}

TEST_F(CampaignCli, BadPlannerIsAnErrorResultNamingIt) {
  const std::string file =
      write("e.yaml",
            "problems: [{example: drawer}]\nplanners: [{planner: mrrt}, {planner: nosuch}]\n"
            "seeds: 1\ntime_limit: 20\nacm_samples: 100\n");
  const CliRun bad = test::runAfford("campaign run-task " + file + " --index 1");
  EXPECT_EQ(bad.status, 2) << bad.out;
  EXPECT_NE(bad.out.find("error"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("nosuch"), std::string::npos) << bad.out;
  const CliRun good = test::runAfford("campaign run-task " + file + " --index 0");
  EXPECT_EQ(good.status, 0) << good.out;
  const CliRun skipped = test::runAfford("campaign run-task " + file + " --index 0");
  EXPECT_NE(skipped.out.find("already finished, skipped"), std::string::npos) << skipped.out;
  const CliRun status = test::runAfford("campaign status " + file);
  EXPECT_NE(status.out.find("finished 1 (solved 1), failed 1"), std::string::npos) << status.out;
  EXPECT_NE(status.out.find("nosuch"), std::string::npos) << status.out;
  EXPECT_EQ(test::runAfford("campaign run-task " + file + " --index 5").status, 2);
  const CliRun digest = test::runAfford("campaign run-task " + file + " --index 0 --plan-digest 0");
  EXPECT_EQ(digest.status, 2);
  EXPECT_NE(digest.out.find("edited after submitting"), std::string::npos) << digest.out;
}

}  // namespace
}  // namespace afford
