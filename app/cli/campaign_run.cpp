// `afford campaign run FILE --jobs N`: the campaign on this machine, N worker processes at a
// time, each a real child running `afford campaign run-task` for one task, so a crash or a
// memory blow-up costs that task only (stored as crashed, retried by the next run). A progress
// line shows done / failed / remaining and the time left.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "afford/campaign/collect.hpp"
#include "campaign_commands.hpp"
#include "commands.hpp"
#include "common.hpp"

extern char** environ;

namespace afford::cli {
namespace fs = std::filesystem;
namespace {

struct RunOptions {
  std::string file;
  int jobs = 1;
} runOptions;

std::string selfExecutable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the afford executable: " + ec.message());
  return exe.string();
}

// Starts `afford campaign run-task FILE --index I` with its output in `log`.
pid_t spawnWorker(const std::string& exe, const std::string& file, std::size_t index,
                  const std::string& digest, const fs::path& log) {
  std::vector<std::string> args = {
      exe, "campaign", "run-task", file, "--index", std::to_string(index), "--plan-digest", digest};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw std::runtime_error("cannot start a worker (" + exe + "): " + std::strerror(rc));
  return pid;
}

std::string exitText(int status) {
  if (WIFSIGNALED(status))
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  return "exited with status " + std::to_string(WEXITSTATUS(status));
}

int runCampaign(const RunOptions& o) {
  if (o.jobs < 1) throw std::invalid_argument("--jobs " + std::to_string(o.jobs) + ": at least 1");
  const PlannedCampaign p = planCampaign(o.file);
  const campaign::ResultStore store(p.campaign.resultsDir);
  const campaign::CampaignProgress before = campaign::scanProgress(store, p.tasks);
  std::vector<std::size_t> queue;
  for (std::size_t i = 0; i < p.tasks.size(); ++i)
    if (before.states[i] != campaign::TaskState::Finished) queue.push_back(i);
  std::cout << "campaign '" << p.campaign.name << "': " << p.tasks.size() << " tasks, "
            << before.finished << " already finished, " << queue.size() << " to run with " << o.jobs
            << " worker(s); results in " << store.folder().string() << "\n"
            << std::flush;
  fs::create_directories(store.logFolder());
  const std::string exe = selfExecutable();
  const std::string file = p.campaign.file.string();

  CancelOnInterrupt interrupt;
  ProgressLine line;
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0, failed = 0;
  double taskSeconds = 0.0;
  const auto start = std::chrono::steady_clock::now();
  std::map<pid_t, std::chrono::steady_clock::time_point> started;
  const auto show = [&](bool force) {
    const std::size_t remaining = queue.size() - done - failed;
    std::ostringstream os;
    os << "done " << done << ", failed " << failed << ", remaining " << remaining << " ("
       << running.size() << " running)";
    if (done + failed > 0) {
      const double perTask = taskSeconds / double(done + failed);
      os << ", about " << formatSeconds(perTask * double(remaining) / o.jobs) << " left";
    }
    line.update(os.str(), force);
  };
  while ((next < queue.size() && !CancelOnInterrupt::flag()) || !running.empty()) {
    while (running.size() < std::size_t(o.jobs) && next < queue.size() &&
           !CancelOnInterrupt::flag()) {
      const campaign::Task& t = p.tasks[queue[next++]];
      const fs::path log =
          store.logFolder() / (std::to_string(t.index) + "-" + t.hash.substr(0, 12) + ".log");
      const pid_t pid = spawnWorker(exe, file, t.index, p.digest, log);
      running[pid] = t.index;
      started[pid] = std::chrono::steady_clock::now();
    }
    show(false);
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;  // Ctrl-C: the children got it too and stop cleanly
      throw std::runtime_error(std::string("waiting for workers: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const campaign::Task& t = p.tasks[it->second];
    running.erase(it);
    taskSeconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started[pid]).count();
    started.erase(pid);
    const auto result = store.read(t.hash);
    if (!result && CancelOnInterrupt::flag()) continue;  // cancelled: no result, retried later
    if (!result) {
      // The worker died before storing anything: a crash is a result of this task, retried by
      // the next run.
      campaign::TaskResult crashed = campaign::resultSkeleton(p.campaign, t);
      crashed.outcome = campaign::Outcome::Crashed;
      crashed.message =
          "the worker " + exitText(status) + "; its output is in " +
          (store.logFolder() / (std::to_string(t.index) + "-" + t.hash.substr(0, 12) + ".log"))
              .string();
      store.write(crashed);
      ++failed;
    } else if (campaign::isFinished(result->outcome)) {
      ++done;
    } else {
      ++failed;
    }
  }
  show(true);
  line.clear();
  const campaign::CampaignProgress after = campaign::scanProgress(store, p.tasks);
  std::cout << "finished " << after.finished << " of " << p.tasks.size() << " (solved "
            << after.solved << "), failed " << after.failed << ", not run " << after.pending
            << ", in "
            << formatSeconds(
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count())
            << "\n";
  if (after.failed > 0) std::cout << "afford campaign status " << o.file << " lists the failures\n";
  if (CancelOnInterrupt::flag()) {
    std::cout << "cancelled; run again to finish the rest\n";
    return 130;
  }
  return 0;
}

}  // namespace

void addCampaignRunCommand(CLI::App* group) {
  auto* c = group->add_subcommand(
      "run", "Run a campaign's unfinished tasks on this machine, one worker process per task");
  c->add_option("file", runOptions.file, "Campaign file (YAML)")->required();
  c->add_option("--jobs,-j", runOptions.jobs, "Worker processes at a time")->capture_default_str();
  registerCommand(c, [] { return runCampaign(runOptions); });
}

}  // namespace afford::cli
