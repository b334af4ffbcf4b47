#include "child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace afford::test {

ChildRun runLimited(const std::string& executable, const std::vector<std::string>& args,
                    const std::map<std::string, std::string>& env, const ChildLimits& limits) {
  int pipeFd[2];
  if (::pipe2(pipeFd, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
  std::vector<std::string> argvStore{executable};
  argvStore.insert(argvStore.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argvStore) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The environment is built before fork: the child of a multi-threaded parent may only make
  // async-signal-safe calls, which setenv is not.
  std::vector<std::string> envStore;
  for (char** e = environ; *e; ++e) {
    const std::string entry = *e;
    if (!env.count(entry.substr(0, entry.find('=')))) envStore.push_back(entry);
  }
  for (const auto& [name, value] : env) envStore.push_back(name + "=" + value);
  std::vector<char*> envp;
  for (auto& e : envStore) envp.push_back(e.data());
  envp.push_back(nullptr);

  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    // Only async-signal-safe calls until exec.
    const int devNull = ::open("/dev/null", O_RDONLY);
    ::dup2(devNull, 0);
    ::dup2(pipeFd[1], 1);
    ::dup2(pipeFd[1], 2);
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
    // Sanitizer runtimes reserve terabytes of shadow address space at start: under them the
    // memory bound is left to the sanitizer (the CPU and wall-clock bounds stay).
    const rlimit as{limits.addressSpaceBytes, limits.addressSpaceBytes};
    ::setrlimit(RLIMIT_AS, &as);
#endif
    const rlimit cpu{static_cast<rlim_t>(limits.cpuSeconds),
                     static_cast<rlim_t>(limits.cpuSeconds) + 1};
    ::setrlimit(RLIMIT_CPU, &cpu);
    const rlimit core{0, 0};
    ::setrlimit(RLIMIT_CORE, &core);
    ::execve(executable.c_str(), argv.data(), envp.data());
    ::_exit(127);
  }
  ::close(pipeFd[1]);

  ChildRun run;
  const auto deadline = start + limits.wallClock;
  char buffer[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      run.timedOut = true;
      ::kill(pid, SIGKILL);
      break;
    }
    pollfd p{pipeFd[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(pipeFd[0], buffer, sizeof buffer);
    if (n <= 0) break;  // the child closed its output: it is ending
    if (run.output.size() < (64u << 10)) run.output.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(pipeFd[0]);
  int status = 0;
  rusage usage{};
  // The output closed; the child ends at once, or is past the deadline and killed above.
  while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.maxRssKiB = usage.ru_maxrss;
  if (WIFEXITED(status)) {
    run.exited = true;
    run.exitCode = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    run.signal = WTERMSIG(status);
  }
  return run;
}

std::string describe(const ChildRun& run) {
  if (run.timedOut) return "killed after the wall-clock limit (a hang)";
  if (run.exited) return "exit " + std::to_string(run.exitCode);
  return "signal " + std::to_string(run.signal) + " (" + strsignal(run.signal) + ")";
}

}  // namespace afford::test
