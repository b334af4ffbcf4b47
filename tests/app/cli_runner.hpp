// The real `afford` executable run as a process by the CLI test suites (AFFORD_CLI is the
// executable's path, a compile definition of afford_cli_tests).
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "afford/storage/project_database.hpp"
#include "afford/storage/replay.hpp"
#include "test_support.hpp"

namespace afford::test {

using CliRun = CommandRun;

/// Runs `afford ARGS` through the shell, stdout and stderr together.
inline CliRun runAfford(const std::string& args) {
  return runCommand(std::string(AFFORD_CLI) + " " + args + " 2>&1");
}

/// Starts `afford ARGS...` without waiting, its output discarded; returns its pid.
inline pid_t spawnAfford(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(AFFORD_CLI));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execv(AFFORD_CLI, argv.data());
    _exit(127);
  }
  return pid;
}

/// Waits for `pid`: its exit status, or 128 + the signal that ended it.
inline int waitForExit(pid_t pid) {
  int raw = 0;
  waitpid(pid, &raw, 0);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
}

/// What `afford export FILE --run RUN --format json` writes, read in this process (read-only):
/// to compare a stored run after each of many kills without starting a process each time.
inline std::string exportedRunJson(const std::string& file, storage::RunId run) {
  storage::OpenOptions ro;
  ro.readOnly = true;
  const auto db = storage::ProjectDatabase::open(file, ro);
  std::ostringstream out;
  writeTrajectoryJson(out, storage::trajectoryExportOf(db.loadRun(run), db.loadCell().name));
  return out.str();
}

/// The storage checks of `afford check` (ProjectDatabase::check, no task diagnostics) in this
/// process: "" when the file is sound, else its first finding.
inline std::string storageFindings(const std::string& file) {
  storage::OpenOptions ro;
  ro.readOnly = true;
  const auto findings = storage::ProjectDatabase::open(file, ro).check();
  return findings.empty() ? "" : findings[0].subject + ": " + findings[0].problem;
}

/// The bytes of a file ("" when it cannot be read).
inline std::string readWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace afford::test
