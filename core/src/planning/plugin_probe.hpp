// Loading a module in a forked child process first, so that a module that crashes or hangs in
// its static constructors, its entry point or a factory is refused instead of taking this
// process down. Private to afford_core.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>

namespace afford::detail {

/// Called by the child's load with the step it is about to take ("static constructors",
/// "entry point", "factory 'x'"), so that a crash or hang names where it happened.
using LoadStage = std::function<void(const std::string& stage)>;

/// Runs `load` in a forked child process and waits at most `timeout` for its verdict.
/// Returns when `load` returned in the child. Throws PluginError naming `file` with the
/// child's reason when `load` threw PluginError (or another exception) there; with "crashed
/// with SIG... while loading (stage)" when the child died from a signal; "exited with status
/// N while loading (stage)" when it ended without a verdict; and "did not finish loading
/// within T s (stage)" when it gave none in time (it is then killed). The child never returns
/// into the caller's code: it ends with _exit, running no destructor or atexit handler of this
/// process. Precondition: timeout > 0.
void probeInChild(const std::filesystem::path& file, std::chrono::milliseconds timeout,
                  const std::function<void(const LoadStage&)>& load);

/// `t` in seconds as a message writes it ("0.5", "10").
std::string secondsText(std::chrono::milliseconds t);

}  // namespace afford::detail
