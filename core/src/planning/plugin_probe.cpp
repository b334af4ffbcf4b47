#include "plugin_probe.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cassert>
#include <cerrno>
#include <cstring>
#include <optional>
#include <sstream>

#include "afford/planning/plugin.hpp"

namespace afford::detail {
namespace {

using Clock = std::chrono::steady_clock;

// The pipe carries one line per message: "stage <name>", then "ok" or "refused <reason>".
constexpr const char* kStage = "stage ";
constexpr const char* kRefused = "refused ";
constexpr const char* kAccepted = "ok";

// Signals whose default action ends the process with a core: a module's own bug. The child
// restores their default so that it dies from the signal itself, whatever handlers this
// process (a sanitizer runtime, a crash reporter, a GUI toolkit) installed.
constexpr int kCrashSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS};

void writeAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent is gone or gave up: nothing left to tell
    done += static_cast<std::size_t>(n);
  }
}

// One line of the protocol: a module's text may hold line breaks.
std::string line(const std::string& head, const std::string& text) {
  std::string out = head + text;
  for (char& c : out)
    if (c == '\n' || c == '\r') c = ' ';
  return out + "\n";
}

[[noreturn]] void runChild(int fd, const std::function<void(const LoadStage&)>& load) {
  for (const int s : kCrashSignals) {
    struct sigaction action {};
    action.sa_handler = SIG_DFL;
    sigemptyset(&action.sa_mask);
    ::sigaction(s, &action, nullptr);
  }
  // What the module prints while loading is printed again when this process loads it; and
  // exit() called by a module would flush this process's buffered output a second time.
  if (const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC); null >= 0) {
    ::dup2(null, STDOUT_FILENO);
    ::close(null);
  }
  const LoadStage stage = [fd](const std::string& name) { writeAll(fd, line(kStage, name)); };
  try {
    load(stage);
    writeAll(fd, std::string(kAccepted) + "\n");
  } catch (const PluginError& e) {
    writeAll(fd, line(kRefused, e.reason()));
  } catch (const std::exception& e) {
    writeAll(fd, line(kRefused, std::string("threw while loading: ") + e.what()));
  } catch (...) {
    writeAll(fd, line(kRefused, "threw an exception that is not a std::exception while loading"));
  }
  ::_exit(0);
}

std::string signalName(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  const char* description = ::strsignal(sig);
  std::string out = abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
  if (description) out += std::string(" (") + description + ")";
  return out;
}

// What the parent learnt from the pipe.
struct Report {
  std::string stage = "before loading";
  std::optional<std::string> refusal;
  bool accepted = false;
  bool verdict() const { return accepted || refusal.has_value(); }

  void take(const std::string& l) {
    if (l.rfind(kStage, 0) == 0)
      stage = l.substr(std::strlen(kStage));
    else if (l.rfind(kRefused, 0) == 0)
      refusal = l.substr(std::strlen(kRefused));
    else if (l == kAccepted)
      accepted = true;
  }
};

int millisecondsUntil(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return static_cast<int>(std::max<std::chrono::milliseconds::rep>(0, left.count()));
}

// Reads lines until a verdict, the end of the pipe or the deadline. Returns false at the
// deadline.
bool readReport(int fd, Clock::time_point deadline, Report& report) {
  std::string buffer;
  char chunk[4096];
  while (!report.verdict()) {
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, millisecondsUntil(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) return false;
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;  // the child closed its end: it ended, or closed every descriptor
    buffer.append(chunk, static_cast<std::size_t>(n));
    for (std::size_t end; (end = buffer.find('\n')) != std::string::npos;) {
      report.take(buffer.substr(0, end));
      buffer.erase(0, end + 1);
    }
  }
  return true;
}

// The child's exit status, or nullopt when it is still running at the deadline.
std::optional<int> waitUntil(pid_t pid, Clock::time_point deadline) {
  while (true) {
    int status = 0;
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) return status;
    if (done < 0 && errno != EINTR) return 0;  // reaped elsewhere: nothing more to learn
    if (Clock::now() >= deadline) return std::nullopt;
    ::usleep(1000);
  }
}

void killAndReap(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

class Pipe {
 public:
  explicit Pipe(const std::filesystem::path& file) {
    if (::pipe2(fds_, O_CLOEXEC) != 0)
      throw PluginError(
          file, std::string("cannot be checked in a child process: pipe: ") + std::strerror(errno));
  }
  ~Pipe() {
    closeEnd(0);
    closeEnd(1);
  }
  Pipe(const Pipe&) = delete;
  Pipe& operator=(const Pipe&) = delete;
  int end(int k) const { return fds_[k]; }
  void closeEnd(int k) {
    if (fds_[k] >= 0) ::close(fds_[k]);
    fds_[k] = -1;
  }

 private:
  int fds_[2] = {-1, -1};
};

}  // namespace

std::string secondsText(std::chrono::milliseconds t) {
  std::ostringstream os;
  os << static_cast<double>(t.count()) / 1000.0;
  return os.str();
}

void probeInChild(const std::filesystem::path& file, std::chrono::milliseconds timeout,
                  const std::function<void(const LoadStage&)>& load) {
  assert(timeout.count() > 0);
  Pipe pipe(file);
  const pid_t pid = ::fork();
  if (pid < 0)
    throw PluginError(file, std::string("cannot be checked in a child process: fork: ") +
                                std::strerror(errno) + "; it was not loaded");
  if (pid == 0) {
    pipe.closeEnd(0);
    runChild(pipe.end(1), load);
  }
  pipe.closeEnd(1);
  const auto deadline = Clock::now() + timeout;
  Report report;
  const bool answered = readReport(pipe.end(0), deadline, report);
  const std::optional<int> status = answered ? waitUntil(pid, deadline) : std::nullopt;
  const std::string during = " while loading (" + report.stage + ")";
  if (!status) {
    killAndReap(pid);
    if (report.refusal) throw PluginError(file, *report.refusal);
    throw PluginError(file, "refused: did not finish loading within " + secondsText(timeout) +
                                " s (hung in " + report.stage +
                                "); it was killed (AFFORD_PLUGIN_PROBE_TIMEOUT sets the limit in "
                                "seconds)");
  }
  if (WIFSIGNALED(*status))
    throw PluginError(file, "refused: crashed with " + signalName(WTERMSIG(*status)) + during);
  if (report.refusal) throw PluginError(file, *report.refusal);
  if (!report.accepted || !WIFEXITED(*status) || WEXITSTATUS(*status) != 0)
    throw PluginError(file, "refused: exited with status " +
                                std::to_string(WIFEXITED(*status) ? WEXITSTATUS(*status) : -1) +
                                during);
}

}  // namespace afford::detail
