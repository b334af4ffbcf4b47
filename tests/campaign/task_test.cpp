// Task expansion and hashing: stable across runs and edits that do not concern a task, changed
// by everything that decides its result; Slurm array specifications of unfinished chunks.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "afford/campaign/slurm.hpp"
#include "afford/campaign/task.hpp"

namespace afford::campaign {
namespace {

Campaign parse(const std::string& text) {
  return parseCampaignString(text, "t.yaml", std::filesystem::temp_directory_path());
}

const std::string kTwoProblems =
    "problems: [{example: drawer}, {example: pick-place}]\n"
    "planners:\n  - planner: mrrt\n    grid: {goal_bias: [0.1, 0.2]}\n"
    "seeds: 3\ntime_limit: 5\n";

TEST(Tasks, NestingOrderAndIndices) {
  const Campaign c = parse(kTwoProblems);
  const std::vector<Task> tasks = planTasks(c);
  ASSERT_EQ(tasks.size(), 2u * 2u * 3u);
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    EXPECT_EQ(tasks[i].index, i);
    EXPECT_EQ(tasks[i].problem, i / 6);
    EXPECT_EQ(tasks[i].planner, (i / 3) % 2);
    EXPECT_EQ(tasks[i].seed, i % 3 + 1);
    EXPECT_EQ(tasks[i].hash.size(), 64u);
  }
  std::set<std::string> distinct;
  for (const Task& t : tasks) distinct.insert(t.hash);
  EXPECT_EQ(distinct.size(), tasks.size());
  const SolveSettings s = settingsOf(c, tasks[4]);
  EXPECT_EQ(s.planner, "mrrt");
  EXPECT_EQ(s.plannerParameters, (std::vector<std::string>{"goal_bias=0.2"}));
  EXPECT_EQ(s.seed, 2u);
  EXPECT_DOUBLE_EQ(s.timeLimit, 5.0);
  EXPECT_EQ(configurationName(c, tasks[4]), "mrrt[goal_bias=0.2]");
}

TEST(Tasks, HashesAreStableAndFollowTheTaskNotItsPosition) {
  const std::vector<Task> a = planTasks(parse(kTwoProblems));
  EXPECT_EQ(planTasks(parse(kTwoProblems))[7].hash, a[7].hash);  // same text, same hash
  // Problems listed the other way round: the same set of hashes, at other indices.
  const std::vector<Task> swapped =
      planTasks(parse("problems: [{example: pick-place}, {example: drawer}]\n"
                      "planners:\n  - planner: mrrt\n    grid: {goal_bias: [0.1, 0.2]}\n"
                      "seeds: 3\ntime_limit: 5\n"));
  std::set<std::string> ha, hb;
  for (const Task& t : a) ha.insert(t.hash);
  for (const Task& t : swapped) hb.insert(t.hash);
  EXPECT_EQ(ha, hb);
  EXPECT_EQ(swapped[0].hash, a[6].hash);
  EXPECT_NE(planDigest(swapped), planDigest(a));
  // More seeds keep the hashes of the existing ones.
  const std::vector<Task> more =
      planTasks(parse("problems: [{example: drawer}, {example: pick-place}]\n"
                      "planners:\n  - planner: mrrt\n    grid: {goal_bias: [0.1, 0.2]}\n"
                      "seeds: 4\ntime_limit: 5\n"));
  EXPECT_EQ(more[0].hash, a[0].hash);
  EXPECT_EQ(more[2].hash, a[2].hash);
  EXPECT_EQ(more[4].hash, a[3].hash);
}

TEST(Tasks, EverythingThatDecidesTheResultChangesTheHash) {
  const std::string base = planTasks(parse(kTwoProblems))[0].hash;
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"time_limit: 5", "time_limit: 6"},
      {"seeds: 3", "seeds: {first: 2, count: 3}"},
      {"goal_bias: [0.1, 0.2]", "goal_bias: [0.15, 0.2]"},
      {"time_limit: 5", "time_limit: 5\nthreads: 2"},
      {"time_limit: 5", "time_limit: 5\nmax_iterations: 100"},
      {"time_limit: 5", "time_limit: 5\nacm_samples: 10"},
      {"time_limit: 5", "time_limit: 5\noptimizers: [shortcut]"},
      {"{example: drawer}", "{example: flip}"},
  };
  for (const auto& [from, to] : edits) {
    std::string text = kTwoProblems;
    text.replace(text.find(from), from.size(), to);
    EXPECT_NE(planTasks(parse(text))[0].hash, base) << to;
  }
  // A label is not part of the result: renaming the configuration keeps the hash.
  std::string renamed = kTwoProblems;
  renamed.replace(renamed.find("- planner: mrrt"), 15, "- planner: mrrt\n    name: other");
  EXPECT_EQ(planTasks(parse(renamed))[0].hash, base);
}

TEST(Slurm, ArraySpecCompressesRanges) {
  EXPECT_EQ(arraySpec({0, 1, 2, 3}, 0), "0-3");
  EXPECT_EQ(arraySpec({0, 2, 3, 4, 7, 9, 10}, 5), "0,2-4,7,9-10%5");
  EXPECT_EQ(arraySpec({12}, 0), "12");
  EXPECT_THROW(arraySpec({}, 0), std::invalid_argument);
}

TEST(Slurm, UnfinishedChunksSkipFinishedOnes) {
  CampaignProgress p;
  using S = TaskState;
  p.states = {S::Finished, S::Finished, S::Failed,  S::Finished, S::Finished,
              S::Finished, S::Pending,  S::Started, S::Finished};
  EXPECT_EQ(unfinishedChunks(p, 1), (std::vector<std::size_t>{2, 6, 7}));
  EXPECT_EQ(unfinishedChunks(p, 2), (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(unfinishedChunks(p, 4), (std::vector<std::size_t>{0, 1}));
  EXPECT_THROW(unfinishedChunks(p, 0), std::invalid_argument);
}

TEST(Slurm, ScriptRunsTheElementsWithTheCampaignsResources) {
  Campaign c = parse(kTwoProblems + "threads: 2\nmemory_mb: 1024\n");
  c.file = "/shared/it's/c.yaml";
  SlurmOptions o;
  o.executable = "/opt/afford/bin/afford";
  o.partition = "short";
  o.arrayLimit = 4;
  o.chunk = 3;
  const std::string script = sbatchScript(c, o, {0, 2, 3}, "abc123");
  for (const char* line :
       {"#SBATCH --array=0,2-3%4", "#SBATCH --cpus-per-task=2", "#SBATCH --mem=1024M",
        "#SBATCH --partition=short", "#SBATCH --time=0-00:04:00",  // 3 × (2 × 5 + 60) s
        "exec '/opt/afford/bin/afford' campaign run-task '/shared/it'\\''s/c.yaml' --index "
        "\"$SLURM_ARRAY_TASK_ID\" --chunk 3 --plan-digest abc123"})
    EXPECT_NE(script.find(line), std::string::npos) << line << "\n" << script;
  EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_EQ(estimatedElementTime(c, 1), "0-00:02:00");  // 2 × 5 s + 60 s, rounded up
}

}  // namespace
}  // namespace afford::campaign
