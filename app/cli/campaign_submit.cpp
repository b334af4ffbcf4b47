// `afford campaign submit FILE --slurm`: the campaign's unfinished tasks as one Slurm job array
// (an element per task, or per chunk of tasks), written as an sbatch script into the results
// folder and submitted — or printed with --dry-run. Re-submitting after a failure or an
// `scancel` submits only what is not finished yet.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>

#include "afford/campaign/slurm.hpp"
#include "campaign_commands.hpp"
#include "commands.hpp"

namespace afford::cli {
namespace fs = std::filesystem;
namespace {

struct SubmitOptions {
  std::string file;
  bool slurm = false;
  bool dryRun = false;
  std::size_t chunk = 0;
  std::size_t maxArraySize = 0;
  campaign::SlurmOptions slurmOptions;
} submitOptions;

// The output of `command` (stdout); throws with the command and its output when it fails.
std::string runShell(const std::string& command) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run '" + command + "'");
  std::string out;
  char buf[4096];
  while (const std::size_t n = std::fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  const int status = ::pclose(pipe);
  if (status != 0)
    throw std::runtime_error("'" + command + "' failed (status " + std::to_string(status) +
                             "): " + out);
  return out;
}

// Slurm's MaxArraySize (array indices must stay below it); 1001, Slurm's default, when
// scontrol cannot tell.
std::size_t clusterMaxArraySize() {
  try {
    const std::string config = runShell("scontrol show config");
    std::smatch m;
    if (std::regex_search(config, m, std::regex(R"(MaxArraySize\s*=\s*(\d+))")))
      return std::stoul(m[1]);
  } catch (const std::runtime_error&) {
  }
  return 1001;
}

int runSubmit(SubmitOptions o) {
  if (!o.slurm)
    throw std::invalid_argument(
        "give --slurm: Slurm job arrays are the only scheduler "
        "supported (afford campaign run runs on this machine)");
  const PlannedCampaign p = planCampaign(o.file);
  const campaign::ResultStore store(p.campaign.resultsDir);
  const campaign::CampaignProgress progress = campaign::scanProgress(store, p.tasks);
  if (progress.finished == p.tasks.size()) {
    std::cout << "campaign '" << p.campaign.name << "': all " << p.tasks.size()
              << " tasks are finished; nothing to submit\n";
    return 0;
  }
  const std::size_t maxArray =
      o.maxArraySize > 0 ? o.maxArraySize : (o.dryRun ? 1001 : clusterMaxArraySize());
  std::size_t chunk = o.chunk;
  if (chunk == 0)  // the smallest chunk that keeps every index below MaxArraySize
    chunk = std::max<std::size_t>(1, (p.tasks.size() + maxArray - 1) / maxArray);
  if ((p.tasks.size() + chunk - 1) / chunk > maxArray)
    throw std::invalid_argument(
        "--chunk " + std::to_string(chunk) + ": " + std::to_string(p.tasks.size()) +
        " tasks need indices up to " + std::to_string((p.tasks.size() - 1) / chunk) +
        ", the cluster's MaxArraySize is " + std::to_string(maxArray) + "; give a larger --chunk");
  o.slurmOptions.chunk = chunk;
  o.slurmOptions.executable = fs::read_symlink("/proc/self/exe").string();
  const std::vector<std::size_t> indices = campaign::unfinishedChunks(progress, chunk);
  const std::string script = campaign::sbatchScript(p.campaign, o.slurmOptions, indices, p.digest);
  if (o.dryRun) {
    std::cout << script;
    return 0;
  }
  const fs::path folder = store.folder() / "slurm";
  fs::create_directories(folder);  // sbatch does not create the output folder
  std::string stamp = campaign::utcNow();
  for (char& ch : stamp)
    if (ch == ' ' || ch == ':') ch = ch == ' ' ? 'T' : '-';
  const fs::path path = folder / ("submit-" + stamp + ".sh");
  std::ofstream(path) << script;
  if (!fs::exists(path)) throw std::runtime_error("cannot write '" + path.string() + "'");
  if (::system("command -v sbatch >/dev/null 2>&1") != 0)
    throw std::invalid_argument("sbatch is not on the PATH: submit from a Slurm login node, or "
                                "print the script with --dry-run (written to " +
                                path.string() + ")");
  const std::string jobId = runShell("sbatch --parsable '" + path.string() + "'");
  std::cout << "submitted job array " << jobId.substr(0, jobId.find_first_of(";\n")) << ": "
            << indices.size() << " element(s) of " << chunk << " task(s), script " << path.string()
            << "\n"
            << "follow it with: afford campaign status " << o.file << "\n";
  return 0;
}

}  // namespace

void addCampaignSubmitCommand(CLI::App* group) {
  auto* c = group->add_subcommand(
      "submit", "Submit a campaign's unfinished tasks as a Slurm job array (sbatch)");
  c->add_option("file", submitOptions.file, "Campaign file (YAML)")->required();
  c->add_flag("--slurm", submitOptions.slurm, "Submit to Slurm (required)");
  c->add_option("--partition", submitOptions.slurmOptions.partition, "Slurm partition");
  c->add_option("--account", submitOptions.slurmOptions.account, "Slurm account");
  c->add_option("--array-limit", submitOptions.slurmOptions.arrayLimit,
                "At most this many array elements at once (sbatch --array=...%K)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--time", submitOptions.slurmOptions.time,
                "Time limit per element, Slurm's format (default: chunk x (2 x time_limit + "
                "60 s))");
  c->add_option("--chunk", submitOptions.chunk,
                "Tasks per array element (default: 1, or what keeps the indices below the "
                "cluster's MaxArraySize)");
  c->add_option("--max-array-size", submitOptions.maxArraySize,
                "The cluster's MaxArraySize (default: asked from scontrol, else 1001)");
  c->add_flag("--dry-run", submitOptions.dryRun, "Print the sbatch script instead of submitting");
  registerCommand(c, [] { return runSubmit(submitOptions); });
}

}  // namespace afford::cli
