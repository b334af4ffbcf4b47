// Runs in the project file: a real solve (drawer, mrrt plugin) stored with statistics,
// per-transition counts and its time-parametrized trajectory and loaded back equal; later runs
// leave earlier ones untouched; completeRun's preconditions; runs of killed writers become
// interrupted while completed ones stay intact.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <random>
#include <set>
#include <thread>

#include "afford/cell/examples.hpp"
#include "afford/graph/graph.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/storage/cell_hash.hpp"
#include "storage_test_support.hpp"

namespace afford::storage {
namespace {

using test::TempFolder;

TEST(StorageRuns, ARealSolveIsStoredAndLoadedBackEqual) {
  PluginRegistry registry;
  std::vector<std::string> errors;
  registry.loadFolders({AFFORD_MRRT_PLUGIN_DIR}, &errors);
  for (const auto& e : errors) std::cerr << e << "\n";
  ProblemOptions options;
  options.acm.samples = 500;
  const CellDescription cell = exampleCell("drawer");
  const auto problem = buildProblem(cell, ImportOptions(), options);
  SolveSettings settings;
  settings.seed = 3;
  settings.maxIterations = 5000;
  auto planner = registry.createPlanner(settings.planner);
  planner->setup(problem, settings.seed);
  StopCondition stop;
  stop.maxIterations = settings.maxIterations;
  stop.timeLimit = 30.0;
  const PlannerStatus status = planner->solve(stop);
  ASSERT_EQ(status, PlannerStatus::Solved);
  const Trajectory trajectory = timeParametrize(*planner->solution(), problem->graph.get());

  TempFolder dir;
  auto db = ProjectDatabase::create(dir / "solve.afford");
  db.saveCell(cell);
  const RunId run = db.beginRun(settings, cellHash(CellDescription()));
  EXPECT_EQ(db.listRuns().at(0).status, RunStatus::Running);
  RunResult result;
  result.status = runStatusOf(status);
  result.statistics = planner->statistics();
  result.statistics.duration = trajectory.duration;
  result.trajectory = recordTrajectory(trajectory, *problem->model, problem->graph.get());
  ASSERT_FALSE(result.statistics.transitions.empty());
  db.completeRun(run, result);

  const RunRecord record = ProjectDatabase::open(dir / "solve.afford").loadRun(run);
  EXPECT_EQ(record.status, RunStatus::Solved);
  EXPECT_EQ(record.settings, settings);
  EXPECT_EQ(record.affordVersion, AFFORD_VERSION_STRING);
  EXPECT_EQ(record.writerPid, getpid());
  ASSERT_TRUE(record.endedAt.has_value());
  EXPECT_GE(*record.endedAt, record.startedAt);  // ISO-8601 UTC sorts as text
  test::expectSameStatistics(result.statistics, record.statistics);
  ASSERT_TRUE(record.trajectory.has_value());
  test::expectSameTrajectory(*result.trajectory, *record.trajectory);
  // Names, not indices: the trajectory is readable without the model or the graph.
  EXPECT_EQ(record.trajectory->coordinateNames.size(), std::size_t(problem->model->nq));
  for (int t : trajectory.transitions) {
    if (t < 0) continue;
    EXPECT_NE(
        std::find(record.trajectory->transitionNames.begin(),
                  record.trajectory->transitionNames.end(), problem->graph->transition(t).name),
        record.trajectory->transitionNames.end());
  }
  for (std::size_t k = 0; k < trajectory.events.size(); ++k)
    EXPECT_EQ(record.trajectory->events[k].gripper,
              problem->model->grippers[trajectory.events[k].gripper].name);
  const auto summaries = db.listRuns();
  ASSERT_EQ(summaries.size(), 1u);
  EXPECT_TRUE(summaries[0].hasTrajectory);
  EXPECT_EQ(summaries[0].pathLength, result.statistics.pathLength);
  EXPECT_TRUE(db.check().empty());
}

TEST(StorageRuns, LaterRunsLeaveEarlierOnesUntouched) {
  TempFolder dir;
  const auto file = dir / "append.afford";
  auto db = ProjectDatabase::create(file);
  std::vector<RunRecord> stored;
  for (int k = 0; k < 4; ++k) {
    SolveSettings settings;
    settings.seed = std::uint64_t(k + 1);
    const RunId run = db.beginRun(settings, cellHash(CellDescription()));
    RunResult result;
    result.status = k % 2 == 0 ? RunStatus::Solved : RunStatus::IterationLimit;
    result.statistics.iterations = 100 * k;
    result.statistics.pathLength = 1.5 + k;
    result.statistics.transitions = {{"transit", 10 + k, 1, 2, 3, 4}, {"grasp", 5, 0, 0, 1, 4}};
    if (result.status == RunStatus::Solved) {
      result.trajectory = test::syntheticTrajectory(50 + std::size_t(k), double(k));
      result.winningPlanner = k == 0 ? "mrrt" : "graph-search";
      result.winningSeed = std::uint64_t(k) + (std::uint64_t(1) << 40);
    }
    db.completeRun(run, result);
    for (const RunRecord& earlier : stored) {
      const RunRecord now = db.loadRun(earlier.id);
      EXPECT_EQ(now.status, earlier.status);
      EXPECT_EQ(now.endedAt, earlier.endedAt);
      test::expectSameStatistics(earlier.statistics, now.statistics);
      EXPECT_EQ(now.trajectory.has_value(), earlier.trajectory.has_value());
      if (now.trajectory) test::expectSameTrajectory(*earlier.trajectory, *now.trajectory);
    }
    stored.push_back(db.loadRun(run));
    test::expectSameStatistics(result.statistics, stored.back().statistics);
    EXPECT_EQ(stored.back().winningPlanner, result.winningPlanner);
    EXPECT_EQ(stored.back().winningSeed, result.winningSeed);
  }
  EXPECT_EQ(db.listRuns().size(), 4u);
  EXPECT_TRUE(db.check().empty());
}

TEST(StorageRuns, CompleteRunPreconditions) {
  TempFolder dir;
  auto db = ProjectDatabase::create(dir / "pre.afford");
  const RunId run = db.beginRun(SolveSettings(), cellHash(CellDescription()));
  RunResult solvedWithout;
  EXPECT_THROW(db.completeRun(run, solvedWithout), std::invalid_argument);
  RunResult running;
  running.status = RunStatus::Running;
  EXPECT_THROW(db.completeRun(run, running), std::invalid_argument);
  RunResult failedWithTrajectory;
  failedWithTrajectory.status = RunStatus::Failed;
  failedWithTrajectory.trajectory = test::syntheticTrajectory(3, 0);
  EXPECT_THROW(db.completeRun(run, failedWithTrajectory), std::invalid_argument);
  RunResult inconsistent;
  inconsistent.trajectory = test::syntheticTrajectory(10, 0);
  inconsistent.trajectory->times.pop_back();
  EXPECT_THROW(db.completeRun(run, inconsistent), std::invalid_argument);
  RunResult failed;
  failed.status = RunStatus::Failed;
  failed.message = "the plugin threw";
  db.completeRun(run, failed);
  EXPECT_EQ(db.loadRun(run).message, "the plugin threw");
  try {
    db.completeRun(run, failed);
    FAIL() << "completed a run twice";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("not running"), std::string::npos) << e.what();
  }
  EXPECT_THROW(db.loadRun(run + 100), StorageError);
  SolveSettings bad;
  bad.timeLimit = -1;
  EXPECT_THROW(db.beginRun(bad, cellHash(CellDescription())), std::invalid_argument);
}

TEST(StorageRuns, RunsOfLiveWritersStayRunning) {
  TempFolder dir;
  auto writer = ProjectDatabase::create(dir / "live.afford");
  const RunId run = writer.beginRun(SolveSettings(), cellHash(CellDescription()));
  auto other = ProjectDatabase::open(dir / "live.afford");  // this process is alive
  EXPECT_EQ(other.loadRun(run).status, RunStatus::Running);
  RunResult result;
  result.status = RunStatus::Cancelled;
  writer.completeRun(run, result);
  EXPECT_EQ(other.loadRun(run).status, RunStatus::Cancelled);
}

// The child writes runs in a loop until killed; it uses no gtest and leaves with _exit.
[[noreturn]] void writeRunsForever(const std::filesystem::path& file) {
  try {
    auto db = ProjectDatabase::open(file);
    for (std::uint64_t k = 0;; ++k) {
      SolveSettings settings;
      settings.seed = k;
      const RunId run = db.beginRun(settings, cellHash(CellDescription()));
      RunResult result;
      result.statistics.iterations = std::int64_t(k);
      result.statistics.transitions = {{"transit", 1, 0, 0, 0, 1}};
      result.trajectory = test::syntheticTrajectory(2000, double(k));
      db.completeRun(run, result);
    }
  } catch (...) {
    _exit(2);
  }
}

TEST(StorageRuns, KilledWritersLeaveInterruptedRunsAndIntactCompletedOnes) {
  TempFolder dir;
  const auto file = dir / "killed.afford";
  ProjectDatabase::create(file).saveCell(exampleCell("pick-place"));
  std::mt19937 random(20240501);
  std::uniform_int_distribution<int> delayMs(5, 120);
  std::vector<RunRecord> seen;  // every run completed so far, as the parent read it
  std::set<RunId> interrupted;
  for (int round = 0; round < 20; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) writeRunsForever(file);
    std::this_thread::sleep_for(std::chrono::milliseconds(delayMs(random)));
    ASSERT_EQ(kill(child, SIGKILL), 0);
    int wstatus = 0;
    ASSERT_EQ(waitpid(child, &wstatus, 0), child);  // reaped: its pid no longer exists
    ASSERT_TRUE(WIFSIGNALED(wstatus)) << "the child stopped on its own, status " << wstatus;

    auto db = ProjectDatabase::open(file);
    EXPECT_TRUE(db.check().empty());
    for (const RunRecord& earlier : seen) {
      const RunRecord now = db.loadRun(earlier.id);
      EXPECT_EQ(now.status, RunStatus::Solved);
      EXPECT_EQ(now.endedAt, earlier.endedAt);
      ASSERT_TRUE(now.trajectory.has_value());
      test::expectSameTrajectory(*earlier.trajectory, *now.trajectory);
    }
    const std::size_t known = seen.size();
    for (const RunSummary& summary : db.listRuns()) {
      if (interrupted.count(summary.id)) {
        EXPECT_EQ(summary.status, RunStatus::Interrupted) << "run " << summary.id;
        continue;
      }
      if (std::any_of(seen.begin(), seen.end(),
                      [&](const RunRecord& r) { return r.id == summary.id; }))
        continue;
      EXPECT_NE(summary.status, RunStatus::Running) << "run " << summary.id;
      if (summary.status == RunStatus::Interrupted) {
        interrupted.insert(summary.id);
        EXPECT_FALSE(summary.endedAt.has_value());
        EXPECT_FALSE(summary.hasTrajectory);
        continue;
      }
      ASSERT_EQ(summary.status, RunStatus::Solved) << "run " << summary.id;
      RunRecord record = db.loadRun(summary.id);
      ASSERT_TRUE(record.trajectory.has_value());
      test::expectSameTrajectory(test::syntheticTrajectory(2000, double(record.settings.seed)),
                                 *record.trajectory);
      seen.push_back(std::move(record));
    }
    EXPECT_GE(seen.size(), known);
  }
  std::cout << seen.size() << " runs completed, " << interrupted.size() << " interrupted\n";
  // At most one run per killed child can have been begun and not completed.
  EXPECT_LE(interrupted.size(), 20u);
}

}  // namespace
}  // namespace afford::storage
