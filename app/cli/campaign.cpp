// `afford campaign`: benchmark campaigns over problems × planner configurations × seeds
// (docs/campaign-file.md). This file wires the group and its read-only commands, plan and
// status; the others live in campaign_*.cpp.
#include <iomanip>
#include <iostream>

#include "afford/campaign/collect.hpp"
#include "campaign_commands.hpp"
#include "commands.hpp"

namespace afford::cli {

PlannedCampaign planCampaign(const std::string& file) {
  PlannedCampaign p;
  p.campaign = campaign::loadCampaignFile(file);
  p.tasks = campaign::planTasks(p.campaign);
  p.digest = campaign::planDigest(p.tasks);
  return p;
}

namespace {

struct PlanOptions {
  std::string file;
  bool summary = false;
} planOptions;

struct StatusOptions {
  std::string file;
  int listFailed = 20;
} statusOptions;

void printHeader(const PlannedCampaign& p) {
  const campaign::Campaign& c = p.campaign;
  std::cout << "campaign '" << c.name << "': " << c.problems.size() << " problem(s) x "
            << c.planners.size() << " planner configuration(s) x " << c.optimizers.size()
            << " optimizer(s) x " << c.seeds.size() << " seed(s) = " << p.tasks.size() << " tasks, "
            << c.timeLimit << " s each\n"
            << "results: " << c.resultsDir.string() << "\n"
            << "plan digest: " << p.digest << "\n";
}

int runPlan(const PlanOptions& o) {
  const PlannedCampaign p = planCampaign(o.file);
  printHeader(p);
  if (o.summary) return 0;
  // One buffered write: a plan of 100,000 tasks prints in a fraction of a second.
  std::string out = "index\thash\tproblem\tconfiguration\tseed\n";
  for (const campaign::Task& t : p.tasks)
    out += std::to_string(t.index) + "\t" + t.hash + "\t" + p.campaign.problems[t.problem].name +
           "\t" + campaign::configurationName(p.campaign, t) + "\t" + std::to_string(t.seed) + "\n";
  std::cout << out;
  return 0;
}

int runStatus(const StatusOptions& o) {
  const PlannedCampaign p = planCampaign(o.file);
  printHeader(p);
  const campaign::ResultStore store(p.campaign.resultsDir);
  const campaign::CampaignProgress progress = campaign::scanProgress(store, p.tasks);
  std::cout << "finished " << progress.finished << " (solved " << progress.solved << "), failed "
            << progress.failed << ", started without a result (running or killed) "
            << progress.started << ", pending " << progress.pending << "\n";
  int listed = 0;
  for (std::size_t i = 0; i < p.tasks.size() && listed < o.listFailed; ++i) {
    if (progress.states[i] != campaign::TaskState::Failed) continue;
    const auto r = store.read(p.tasks[i].hash);
    std::cout << "  failed: task " << i << " (" << p.tasks[i].hash.substr(0, 12)
              << "): " << campaign::toString(r->outcome) << ": " << r->message << "\n";
    ++listed;
  }
  if (progress.failed + progress.started + progress.pending > 0)
    std::cout << "re-run (afford campaign run) or re-submit (afford campaign submit) to finish "
                 "the rest; finished tasks are skipped\n";
  return 0;
}

}  // namespace

void addCampaignCommands(CLI::App& app) {
  auto* group = app.add_subcommand(
      "campaign",
      "Benchmark campaigns: problems x planner configurations x seeds, run here or as a Slurm "
      "job array, merged into OMPL's benchmark database (docs/campaign-file.md)");
  group->require_subcommand(1);

  auto* plan = group->add_subcommand("plan", "List a campaign's tasks with their stable hashes");
  plan->add_option("file", planOptions.file, "Campaign file (YAML)")->required();
  plan->add_flag("--summary", planOptions.summary, "Print the counts only, not every task");
  registerCommand(plan, [] { return runPlan(planOptions); });

  auto* status = group->add_subcommand(
      "status", "Count finished, failed, started and pending tasks from the results folder");
  status->add_option("file", statusOptions.file, "Campaign file (YAML)")->required();
  status->add_option("--list-failed", statusOptions.listFailed, "Failed tasks listed at most")
      ->capture_default_str();
  registerCommand(status, [] { return runStatus(statusOptions); });

  addCampaignRunCommand(group);
  addCampaignRunTaskCommand(group);
  addCampaignSubmitCommand(group);
  addCampaignCollectCommands(group);
}

}  // namespace afford::cli
