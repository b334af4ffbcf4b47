// `afford campaign collect FILE` merges the finished results into one OMPL benchmark database
// (Planner Arena opens it); `afford campaign report FILE` draws Afford's own SVG plots.
#include <iostream>

#include "afford/campaign/collect.hpp"
#include "afford/campaign/report.hpp"
#include "campaign_commands.hpp"
#include "commands.hpp"

namespace afford::cli {
namespace {

struct CollectOptions {
  std::string file;
  std::string output;
} collectOptions, reportOptions;

campaign::Collected gather(const PlannedCampaign& p) {
  const campaign::ResultStore store(p.campaign.resultsDir);
  campaign::Collected c = campaign::collectResults(store, p.tasks);
  std::cout << "campaign '" << p.campaign.name << "': " << c.finished.size() << " of "
            << p.tasks.size() << " tasks finished, " << c.failed.size() << " failed, " << c.missing
            << " without a result\n";
  return c;
}

int runCollect(const CollectOptions& o) {
  const PlannedCampaign p = planCampaign(o.file);
  const campaign::Collected c = gather(p);
  const std::string output =
      o.output.empty() ? (p.campaign.resultsDir / "benchmark.db").string() : o.output;
  campaign::writeCampaignDatabase(p.campaign, c.finished, output);
  std::cout << "wrote " << c.finished.size() << " runs to " << output
            << " (OMPL benchmark database: plannerarena or ompl_benchmark_statistics.py read "
               "it)\n";
  return 0;
}

int runReport(const CollectOptions& o) {
  const PlannedCampaign p = planCampaign(o.file);
  const campaign::Collected c = gather(p);
  const std::string folder =
      o.output.empty() ? (p.campaign.resultsDir / "report").string() : o.output;
  for (const auto& path : campaign::writeReport(p.campaign, c.finished, folder))
    std::cout << "wrote " << path.string() << "\n";
  return 0;
}

}  // namespace

void addCampaignCollectCommands(CLI::App* group) {
  auto* collect = group->add_subcommand(
      "collect", "Merge the finished results into one SQLite database in OMPL's benchmark format");
  collect->add_option("file", collectOptions.file, "Campaign file (YAML)")->required();
  collect->add_option("-o,--output", collectOptions.output,
                      "Database to write (default: RESULTS/benchmark.db; replaced)");
  registerCommand(collect, [] { return runCollect(collectOptions); });

  auto* report = group->add_subcommand(
      "report", "Plot success over time, time distributions and per-transition failures (SVG)");
  report->add_option("file", reportOptions.file, "Campaign file (YAML)")->required();
  report->add_option("-o,--output", reportOptions.output,
                     "Folder for the plots (default: RESULTS/report)");
  registerCommand(report, [] { return runReport(reportOptions); });
}

}  // namespace afford::cli
