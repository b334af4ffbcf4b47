// `afford campaign run-task FILE --index I`: what one worker runs — a local `campaign run`
// child or a Slurm array element. Runs task I (or chunk I of --chunk tasks), skipping tasks
// already finished, and stores each result atomically in the results folder. A task whose
// problem or settings are bad is stored as an error result naming the cause, so that `status`
// shows it and the other tasks of the chunk still run.
#include <iostream>
#include <map>

#include "afford/campaign/measure.hpp"
#include "campaign_commands.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace afford::cli {
namespace {

struct RunTaskOptions {
  std::string file;
  std::size_t index = 0;
  std::size_t chunk = 1;
  std::string digest;
} runTaskOptions;

int runTaskCommand(const RunTaskOptions& o) {
  const PlannedCampaign p = planCampaign(o.file);
  if (!o.digest.empty() && o.digest != p.digest)
    throw std::invalid_argument("campaign '" + o.file + "' has plan digest " + p.digest +
                                ", the submission expected " + o.digest +
                                ": the file was edited after submitting; submit it again");
  if (o.chunk < 1) throw std::invalid_argument("--chunk 0: give at least 1 task per element");
  const std::size_t first = o.index * o.chunk;
  if (first >= p.tasks.size())
    throw std::invalid_argument(
        "--index " + std::to_string(o.index) + ": the campaign has " +
        std::to_string(p.tasks.size()) + " tasks" +
        (o.chunk > 1 ? " (" + std::to_string(o.chunk) + " per chunk)" : ""));
  const std::size_t last = std::min(p.tasks.size(), first + o.chunk);
  const campaign::ResultStore store(p.campaign.resultsDir);
  CancelOnInterrupt interrupt;
  std::map<std::size_t, std::shared_ptr<const Problem>> problems;  // built once per chunk
  int errors = 0;
  for (std::size_t i = first; i < last && !CancelOnInterrupt::flag(); ++i) {
    const campaign::Task& task = p.tasks[i];
    const std::string name = "task " + std::to_string(i) + " (" + task.hash.substr(0, 12) + ")";
    if (store.state(task) == campaign::TaskState::Finished) {
      std::cout << name << ": already finished, skipped\n";
      continue;
    }
    store.markStarted(task.hash);
    std::optional<campaign::TaskResult> result;
    try {
      auto& problem = problems[task.problem];
      // The collision matrix is sampled with one seed for every task, so that a result does not
      // depend on which tasks shared a chunk.
      if (!problem)
        problem = problemOf(campaign::loadProblemCell(p.campaign.problems[task.problem]),
                            p.campaign.acmSamples, campaign::kMatrixSeed);
      result = campaign::runTask(plugins(), p.campaign, task, problem, &CancelOnInterrupt::flag());
    } catch (const std::exception& e) {
      // Recorded rather than thrown: the cause belongs in the results, where status and the
      // next re-run find it, and the chunk's other tasks still run.
      result = campaign::resultSkeleton(p.campaign, task);
      result->outcome = campaign::Outcome::Error;
      result->message = e.what();
      ++errors;
    }
    if (!result) break;  // cancelled: no result, the marker says it was started
    store.write(*result);
    std::cout << name << ": " << campaign::toString(result->outcome)
              << (result->message.empty() ? "" : ": " + result->message) << ", "
              << formatSeconds(result->planningTime) << "\n"
              << std::flush;
  }
  if (CancelOnInterrupt::flag()) return 130;
  return errors ? 2 : 0;
}

}  // namespace

void addCampaignRunTaskCommand(CLI::App* group) {
  auto* c = group->add_subcommand(
      "run-task", "Run one task (or one chunk of tasks) of a campaign and store its result");
  c->add_option("file", runTaskOptions.file, "Campaign file (YAML)")->required();
  c->add_option("--index", runTaskOptions.index, "Task index (chunk index with --chunk)")
      ->required();
  c->add_option("--chunk", runTaskOptions.chunk, "Tasks per index")->capture_default_str();
  c->add_option("--plan-digest", runTaskOptions.digest,
                "Refuse to run unless the campaign's plan has this digest (afford campaign plan)");
  registerCommand(c, [] { return runTaskCommand(runTaskOptions); });
}

}  // namespace afford::cli
