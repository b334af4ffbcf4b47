// A real one-node Slurm cluster on this machine (Debian's munge and slurm-wlm): munged,
// slurmctld and slurmd started as root from a generated slurm.conf in a temporary folder, a
// campaign submitted as a job array, one running element cancelled with scancel, the campaign
// re-submitted, and `collect` checked to hold every task exactly once in Planner Arena's tables.
// Every daemon started here is stopped again, also when the test fails. Skipped (with the
// reason) when not root or when the Slurm or munge programs are missing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "afford/campaign/collect.hpp"
#include "cli_runner.hpp"
#include "sqlite_scalar.hpp"

namespace afford {
namespace {
namespace fs = std::filesystem;
using test::CliRun;

bool onPath(const std::string& program) {
  return test::runCommand("command -v " + program + " >/dev/null 2>&1").status == 0;
}

// A process that is gone or a zombie (the daemons fork away from us, so their zombies are not
// ours to reap).
bool processGone(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string ignored, state;
  if (!(stat >> ignored >> ignored >> state)) return true;
  return state == "Z" || state == "X";
}

// munged, slurmctld and slurmd on localhost with their state in `dir`; stopped by the
// destructor.
class SlurmCluster {
 public:
  explicit SlurmCluster(fs::path dir) : dir_(std::move(dir)) {}
  ~SlurmCluster() { stop(); }
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;

  /// Empty on success, else what failed (with the daemon's log).
  std::string start() {
    fs::create_directories(dir_ / "state");
    fs::create_directories(dir_ / "spool");
    fs::permissions(dir_, fs::perms::owner_all);  // munged refuses folders others can write
    {
      std::random_device random;
      std::ofstream key(dir_ / "munge.key", std::ios::binary);
      for (int i = 0; i < 256; ++i) {
        const std::uint32_t word = random();
        key.write(reinterpret_cast<const char*>(&word), sizeof word);
      }
    }
    fs::permissions(dir_ / "munge.key", fs::perms::owner_read);
    const std::string d = dir_.string();
    // Ports of this process's own, so that parallel test runs do not meet.
    const int port = 20000 + static_cast<int>(::getpid() % 20000) * 2 % 20000;
    std::ofstream(dir_ / "slurm.conf")
        << "ClusterName=affordtest\nSlurmctldHost=localhost\n"
        << "SlurmctldPort=" << port << "\nSlurmdPort=" << port + 1 << "\n"
        << "SlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\nCredType=cred/munge\n"
        << "AuthInfo=socket=" << d << "/munge.socket\n"
        << "StateSaveLocation=" << d << "/state\nSlurmdSpoolDir=" << d << "/spool\n"
        << "SlurmctldPidFile=" << d << "/slurmctld.pid\nSlurmdPidFile=" << d << "/slurmd.pid\n"
        << "SlurmctldLogFile=" << d << "/slurmctld.log\nSlurmdLogFile=" << d << "/slurmd.log\n"
        << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
        << "SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
        << "SchedulerType=sched/builtin\nJobAcctGatherType=jobacct_gather/none\n"
        << "AccountingStorageType=accounting_storage/none\nMpiDefault=none\n"
        << "ReturnToService=2\nSlurmdParameters=config_overrides\nMaxArraySize=1001\n"
        << "NodeName=localhost CPUs=2 State=UNKNOWN\n"
        << "PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
    std::ofstream(dir_ / "cgroup.conf") << "CgroupAutomount=no\n";
    ::setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
    started_ = true;
    if (test::runCommand("munged --force --key-file=" + d + "/munge.key --socket=" + d +
                         "/munge.socket --pid-file=" + d + "/munged.pid --log-file=" + d +
                         "/munged.log --seed-file=" + d + "/munged.seed 2>&1")
            .status != 0)
      return "munged did not start: " + log("munged.log");
    if (test::runCommand("slurmctld -f " + d + "/slurm.conf 2>&1").status != 0)
      return "slurmctld did not start: " + log("slurmctld.log");
    if (test::runCommand("slurmd -f " + d + "/slurm.conf 2>&1").status != 0)
      return "slurmd did not start: " + log("slurmd.log");
    for (int k = 0; k < 100; ++k) {  // at most 20 s for the node to register
      if (test::runCommand("sinfo -h -o %t 2>/dev/null").out.find("idle") != std::string::npos)
        return "";
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return "the node did not become idle within 20 s: " + log("slurmctld.log") + log("slurmd.log");
  }

  void stop() {
    if (!started_) return;
    started_ = false;
    test::runCommand("scancel --quiet --user=root 2>/dev/null");
    for (const char* daemon : {"slurmd", "slurmctld", "munged"}) {
      std::ifstream pidFile(dir_ / (std::string(daemon) + ".pid"));
      pid_t pid = 0;
      if (!(pidFile >> pid) || pid <= 0) continue;
      ::kill(pid, SIGTERM);
      for (int k = 0; k < 50 && !processGone(pid); ++k)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (!processGone(pid)) ::kill(pid, SIGKILL);
    }
    ::unsetenv("SLURM_CONF");
  }

  std::string log(const std::string& name) const {
    std::ifstream in(dir_ / name);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return "\n--- " + name + " ---\n" + text.substr(text.size() > 3000 ? text.size() - 3000 : 0);
  }

 private:
  fs::path dir_;
  bool started_ = false;
};

// Waits (at most `seconds`) until squeue lists no element of `job`.
bool waitForJob(const std::string& job, int seconds) {
  for (int k = 0; k < seconds * 5; ++k) {
    if (test::runCommand("squeue -h -j " + job + " 2>/dev/null").out.empty()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return false;
}

std::string submittedJob(const std::string& out) {
  const std::string tag = "submitted job array ";
  const auto at = out.find(tag);
  if (at == std::string::npos) return "";
  const auto end = out.find(':', at);
  return out.substr(at + tag.size(), end - at - tag.size());
}

TEST(CampaignSlurm, JobArrayCancelResubmitCollect) {
  if (::geteuid() != 0) GTEST_SKIP() << "the one-node Slurm cluster needs root (CI runs as root)";
  for (const char* p : {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "scancel", "sinfo"})
    if (!onPath(p))
      GTEST_SKIP() << "'" << p << "' not found: install munge, slurmctld, slurmd and "
                   << "slurm-client (.ci/debian-packages.txt)";
  const fs::path dir = fs::temp_directory_path() / ("afford_slurm_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    SlurmCluster cluster(dir / "cluster");
    const std::string failure = cluster.start();
    ASSERT_TRUE(failure.empty()) << failure;

    // Four quick tasks and two on stack, which runs into its 4 s limit: long enough to be
    // cancelled while it runs.
    const fs::path file = dir / "c.yaml";
    std::ofstream(file)
        << "problems: [{example: drawer}, {example: pick-place}, {example: stack}]\n"
           "planners: [{planner: mrrt}]\nseeds: 2\ntime_limit: 4\n"
           "acm_samples: 200\n";
    const auto campaign = campaign::loadCampaignFile(file);
    const auto tasks = campaign::planTasks(campaign);
    ASSERT_EQ(tasks.size(), 6u);

    const CliRun first =
        test::runAfford("campaign submit " + file.string() + " --slurm --array-limit 2");
    ASSERT_EQ(first.status, 0) << first.out << cluster.log("slurmctld.log");
    const std::string job = submittedJob(first.out);
    ASSERT_FALSE(job.empty()) << first.out;

    // Cancel the first stack element (index 4) once it runs.
    bool cancelled = false;
    for (int k = 0; k < 150 && !cancelled; ++k) {
      const std::string running =
          test::runCommand("squeue -h -j " + job + " -t R -o %K 2>/dev/null").out;
      if (running.find('4') != std::string::npos) {
        ASSERT_EQ(test::runCommand("scancel " + job + "_4").status, 0);
        cancelled = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    ASSERT_TRUE(cancelled) << "element 4 did not run within 30 s" << cluster.log("slurmctld.log");
    ASSERT_TRUE(waitForJob(job, 30)) << "the array did not finish" << cluster.log("slurmd.log");

    const campaign::ResultStore store(campaign.resultsDir);
    EXPECT_NE(store.state(tasks[4]), campaign::TaskState::Finished);
    const CliRun second = test::runAfford("campaign submit " + file.string() + " --slurm");
    ASSERT_EQ(second.status, 0) << second.out;
    const std::string job2 = submittedJob(second.out);
    EXPECT_NE(second.out.find(": 1 element(s)"), std::string::npos) << second.out;
    ASSERT_TRUE(waitForJob(job2, 30)) << cluster.log("slurmd.log");
    for (const campaign::Task& t : tasks)
      EXPECT_EQ(store.state(t), campaign::TaskState::Finished)
          << "task " << t.index << ": " << (store.read(t.hash) ? store.read(t.hash)->message : "");
    cluster.stop();

    const CliRun collect = test::runAfford("campaign collect " + file.string());
    ASSERT_EQ(collect.status, 0) << collect.out;
    const fs::path db = campaign.resultsDir / "benchmark.db";
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    const auto count = [&](const std::string& sql) { return test::sqliteScalar(h, sql); };

    EXPECT_EQ(count("SELECT count(*) FROM runs"), 6);
    EXPECT_EQ(count("SELECT count(DISTINCT task_hash) FROM afford_tasks"), 6);
    EXPECT_EQ(count("SELECT count(*) FROM experiments"), 3);
    EXPECT_EQ(count("SELECT count(*) FROM pragma_table_info('experiments')"), 12);
    EXPECT_EQ(count("SELECT count(*) FROM plannerConfigs p JOIN runs r ON p.id = r.plannerid "
                    "JOIN experiments e ON r.experimentid = e.id"),
              6);
    EXPECT_EQ(count("SELECT count(*) FROM runs WHERE time IS NULL OR solved IS NULL OR status "
                    "NOT IN (SELECT value FROM enums WHERE name = 'status')"),
              0);
    EXPECT_GT(count("SELECT count(*) FROM progress"), 0);
    EXPECT_EQ(count("SELECT count(*) FROM pragma_foreign_key_check"), 0);
    sqlite3_close(h);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace afford
