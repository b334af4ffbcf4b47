// The `afford campaign` subcommands, one file per job: campaign.cpp (plan, status),
// campaign_run.cpp (run on this machine), campaign_task.cpp (run-task), campaign_submit.cpp
// (submit to Slurm), campaign_collect.cpp (collect, report).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "afford/campaign/campaign.hpp"
#include "afford/campaign/task.hpp"

namespace afford::cli {

/// A campaign file read and planned, as every campaign subcommand starts.
struct PlannedCampaign {
  campaign::Campaign campaign;
  std::vector<campaign::Task> tasks;
  std::string digest;
};
/// Throws ImportError for a bad campaign file.
PlannedCampaign planCampaign(const std::string& file);

void addCampaignRunCommand(CLI::App* campaign);       ///< campaign_run.cpp
void addCampaignRunTaskCommand(CLI::App* campaign);   ///< campaign_task.cpp
void addCampaignSubmitCommand(CLI::App* campaign);    ///< campaign_submit.cpp
void addCampaignCollectCommands(CLI::App* campaign);  ///< campaign_collect.cpp: collect, report

}  // namespace afford::cli
