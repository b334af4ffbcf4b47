// Pieces every afford command shares: the plugin registry, the cell a command works on (a
// project file or a built-in example), a live progress line for terminals, and Ctrl-C.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "afford/cell/cell.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/problem_builder.hpp"
#include "afford/planning/solve_settings.hpp"
#include "afford/planning/trajectory_sampling.hpp"
#include "afford/storage/project_database.hpp"
#include "afford/storage/project_writer.hpp"
#include "afford/storage/replay.hpp"

namespace afford::cli {

/// The plugins found beside the executable, in the install and in AFFORD_PLUGIN_PATH, loaded
/// once; modules that fail to load are reported on stderr as warnings.
PluginRegistry& plugins();

/// A project file (positional) or a built-in example (--example), exactly one of them.
struct CellInput {
  std::string file;
  std::string example;
};
/// Adds `FILE` and `--example NAME` to `command`, mutually exclusive.
void addCellInput(CLI::App* command, CellInput& input, const std::string& what);

struct LoadedCell {
  CellDescription cell;
  SolveSettings settings;
  std::string source;  ///< "project 'x.afford'" or "example 'pick-place'", for messages
};
/// Reads the cell and its solve settings. Throws std::invalid_argument when neither or both
/// inputs are given, storage::StorageError for a bad file.
LoadedCell loadCellInput(const CellInput& input);

/// The Problem of a cell, with the collision matrix sampled with `acmSamples` (0: no matrix,
/// enough for commands that only need the graph).
std::shared_ptr<const Problem> problemOf(const CellDescription& cell, int acmSamples,
                                         std::uint64_t seed);

/// One line rewritten in place on a terminal (stderr), silent when stderr is not a terminal
/// (pipes, CI logs), at most every 100 ms.
class ProgressLine {
 public:
  ProgressLine();
  ~ProgressLine();
  bool active() const { return terminal_; }
  /// Shows `text` unless the last update was less than 100 ms ago (`force` shows it anyway).
  void update(const std::string& text, bool force = false);
  /// Erases the line.
  void clear();

 private:
  bool terminal_ = false;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_;
};

/// While alive, Ctrl-C (SIGINT) and SIGTERM (kill, a batch system's time limit) raise `flag()`
/// instead of ending the process, so a solve stops cleanly and its run is stored as cancelled.
class CancelOnInterrupt {
 public:
  CancelOnInterrupt();
  ~CancelOnInterrupt();
  CancelOnInterrupt(const CancelOnInterrupt&) = delete;
  CancelOnInterrupt& operator=(const CancelOnInterrupt&) = delete;
  static std::atomic<bool>& flag();

 private:
  void (*previous_)(int) = SIG_DFL;
  void (*previousTerm_)(int) = SIG_DFL;
};

std::string formatSeconds(double seconds);

/// A plugin's declared parameters as `afford plugins --json` and `afford post-processors --json`
/// print them: name, type, default, help, range or choices.
nlohmann::json parametersJson(const ParameterSet& params);
/// The same as text, two lines per parameter (name, type, default, range; help).
void printParameters(std::ostream& out, const ParameterSet& params);

// Shared with the studio (afford::storage): replaying and exporting runs, writing projects.
using storage::expectSameCoordinates;
using storage::pickRun;
using storage::trajectoryExportOf;
using storage::transitionAt;

/// storage::writeProject, refusing an existing file unless `force`.
inline void writeProject(const CellDescription& cell, const SolveSettings& settings,
                         const std::string& output, bool force) {
  storage::writeProject(cell, settings, output, force);
}

}  // namespace afford::cli
