// Runs the real `afford` executable as a child under resource limits (tests/hostile).
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace afford::test {

struct ChildLimits {
  /// RLIMIT_AS of the child: an input that makes it allocate more fails its allocation.
  std::size_t addressSpaceBytes = std::size_t{3} << 30;
  /// RLIMIT_CPU of the child: an input that makes it spin is killed by SIGXCPU.
  int cpuSeconds = 20;
  /// Safety net for a child blocked without using CPU (e.g. on a FIFO): killed with SIGKILL.
  std::chrono::seconds wallClock{40};
};

struct ChildRun {
  bool exited = false;  ///< exited normally (not killed by a signal)
  int exitCode = -1;    ///< when exited
  int signal = 0;       ///< when killed
  bool timedOut = false;
  std::string output;  ///< stdout and stderr together (the first 64 KiB)
  double seconds = 0.0;
  long maxRssKiB = 0;
};

/// Runs `executable args...` with the extra environment variables `env`, standard input from
/// /dev/null, and the limits applied in the child before exec. Safe to call from several
/// threads at once.
ChildRun runLimited(const std::string& executable, const std::vector<std::string>& args,
                    const std::map<std::string, std::string>& env = {},
                    const ChildLimits& limits = ChildLimits());

/// "exit 2", "signal 11 (Segmentation fault)", "killed after the wall-clock limit".
std::string describe(const ChildRun& run);

}  // namespace afford::test
