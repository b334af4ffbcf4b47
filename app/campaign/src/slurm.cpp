#include "afford/campaign/slurm.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace afford::campaign {

std::vector<std::size_t> unfinishedChunks(const CampaignProgress& progress, std::size_t chunk) {
  if (chunk < 1) throw std::invalid_argument("chunk size 0: give at least 1 task per element");
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < progress.states.size(); ++i)
    if (progress.states[i] != TaskState::Finished && (out.empty() || out.back() != i / chunk))
      out.push_back(i / chunk);
  return out;
}

std::string arraySpec(const std::vector<std::size_t>& indices, int limit) {
  if (indices.empty()) throw std::invalid_argument("no array index to submit");
  std::string spec;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    if (!spec.empty()) spec += ',';
    spec += std::to_string(indices[i]);
    if (j > i) spec += '-' + std::to_string(indices[j]);
    i = j + 1;
  }
  if (limit > 0) spec += '%' + std::to_string(limit);
  return spec;
}

std::string estimatedElementTime(const Campaign& c, std::size_t chunk) {
  const double seconds = static_cast<double>(chunk) * (2.0 * c.timeLimit + 60.0);
  const long minutes = static_cast<long>(std::ceil(seconds / 60.0));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld-%02ld:%02ld:00", minutes / 1440, (minutes / 60) % 24,
                minutes % 60);
  return buf;
}

namespace {
// Single quotes for the shell: 'it'\''s'.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}
}  // namespace

std::string sbatchScript(const Campaign& c, const SlurmOptions& o,
                         const std::vector<std::size_t>& indices, const std::string& digest) {
  if (o.executable.empty()) throw std::invalid_argument("no afford executable for the script");
  const std::string slurmDir = (c.resultsDir / "slurm").string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Afford campaign '" << c.name << "': " << c.taskCount() << " tasks, " << indices.size()
    << " array element(s) of " << o.chunk << " task(s).\n"
    << "# Written by `afford campaign submit`; re-submit the campaign rather than this script\n"
    << "# after editing the campaign file (elements check the plan digest).\n"
    << "#SBATCH --job-name=afford-" << c.name << "\n"
    << "#SBATCH --array=" << arraySpec(indices, o.arrayLimit) << "\n"
    << "#SBATCH --output=" << slurmDir << "/%A_%a.out\n"
    << "#SBATCH --cpus-per-task=" << c.threads << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --time=" << (o.time.empty() ? estimatedElementTime(c, o.chunk) : o.time) << "\n";
  if (c.memoryMb > 0) s << "#SBATCH --mem=" << c.memoryMb << "M\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.account.empty()) s << "#SBATCH --account=" << o.account << "\n";
  s << "set -eu\n"
    << "exec " << quoted(o.executable) << " campaign run-task " << quoted(c.file.string())
    << " --index \"$SLURM_ARRAY_TASK_ID\" --chunk " << o.chunk << " --plan-digest " << digest
    << "\n";
  return s.str();
}

}  // namespace afford::campaign
