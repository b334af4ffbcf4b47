/// @file benchmark_database.hpp
/// Writes benchmark results as OMPL's benchmark database (the SQLite file
/// `ompl_benchmark_statistics.py` makes from benchmark logs and Planner Arena plots): the tables
/// `experiments` (one per problem, exactly OMPL's twelve columns, since Planner Arena reads any
/// further column as a problem parameter), `plannerConfigs`, `enums`, `runs` and `progress`,
/// with OMPL's column names where the meaning is the same (time, solved, status,
/// solution_length, simplified_solution_length, graph_states, iterations) and Afford's
/// measurements as further `runs` columns (seed, leaves, e_distri, e_foliation, path_duration,
/// …). Per-transition counts go to `afford_transitions`, one row per run and transition, and
/// each run's task identity to `afford_tasks`. docs/campaign-file.md lists every column.
///
/// Thread safety: reentrant; one writer per output file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "afford/planning/planner.hpp"

namespace afford::storage {

struct BenchmarkExperiment {
  std::string name;   ///< the problem
  std::string setup;  ///< a description of the problem and the campaign (free text)
  double timeLimit = 0.0;
  double memoryLimit = 0.0;  ///< MB, 0 when none
  double totalTime = 0.0;    ///< seconds of all its runs
  int runCount = 0;          ///< runs per planner
  std::string version;       ///< "Afford x.y.z"
  std::string hostname;
  std::string cpuInfo;
  std::string date;  ///< "YYYY-MM-DD HH:MM:SS"
  std::string seed;  ///< the first seed
};

struct BenchmarkPlanner {
  std::string name;
  std::string settings;  ///< "key=value;" pairs, as OMPL stores planner parameters
};

/// A value of the `status` enum (the `enums` table): the order is the stored integer.
const std::vector<std::string>& benchmarkStatusNames();

struct BenchmarkProgress {
  double time = 0.0;
  std::int64_t iterations = 0;
  std::size_t nodes = 0;
  std::size_t components = 0;
};

struct BenchmarkRun {
  std::size_t experiment = 0;  ///< index into the experiments given
  std::size_t planner = 0;     ///< index into the planners given
  int status = 0;              ///< index into benchmarkStatusNames()
  bool solved = false;
  std::uint64_t seed = 0;
  double time = 0.0;       ///< planning seconds
  double totalTime = 0.0;  ///< planning and optimizing
  PlannerStatistics statistics;
  std::vector<BenchmarkProgress> progress;
  std::string taskHash, host, started, message;
};

/// Writes a new database at `file` (replacing it): built in `file`.tmp in one transaction and
/// renamed, so a failed or interrupted write leaves the old file as it was. Preconditions: run
/// indices within the vectors given (std::out_of_range otherwise, naming the run). Throws
/// StorageError when the file cannot be written.
void writeBenchmarkDatabase(const std::filesystem::path& file,
                            const std::vector<BenchmarkExperiment>& experiments,
                            const std::vector<BenchmarkPlanner>& planners,
                            const std::vector<BenchmarkRun>& runs);

}  // namespace afford::storage
