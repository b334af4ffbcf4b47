/// @file campaign.hpp
/// A benchmark campaign (docs/campaign-file.md): problems (built-in examples, project files,
/// scene files) × planner configurations (a planner with fixed parameters and a grid of
/// parameter values, one configuration per grid point) × optimizers × seeds, with the limits
/// every task shares and the folder its results go to. Read from a YAML campaign file with the
/// scene file's error quality (file, line, key path, the closest valid key).
///
/// Thread safety: plain values; the loading functions are reentrant.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace afford::campaign {

enum class ProblemKind { Example, Project, Scene };
const char* toString(ProblemKind kind);

/// One problem of the campaign.
struct ProblemSpec {
  std::string name;  ///< unique in the campaign (the experiment's name in the database)
  ProblemKind kind = ProblemKind::Example;
  /// The example's name, or the file's absolute path.
  std::string source;
  /// What identifies the problem's content in task hashes: "example NAME" or the SHA-256 of
  /// the project or scene file's bytes (a scene's URDFs and meshes are not part of it).
  std::string contentKey;
};

/// One planner configuration: a planner plugin and its parameter assignments (one grid point).
struct PlannerConfig {
  std::string label;                    ///< unique in the campaign, e.g. "mrrt[goal_bias=0.2]"
  std::string planner;                  ///< the plugin's name
  std::vector<std::string> parameters;  ///< "KEY=VALUE", fixed ones first, then the grid's
};

struct OptimizerConfig {
  std::string optimizer = "none";  ///< "none": the planner's path is kept as it is
  std::vector<std::string> parameters;
};

struct Campaign {
  std::string name;
  std::filesystem::path file;        ///< absolute path of the campaign file ("" for strings)
  std::filesystem::path resultsDir;  ///< absolute; default: `<file stem>.results` beside it
  std::vector<ProblemSpec> problems;
  std::vector<PlannerConfig> planners;
  std::vector<OptimizerConfig> optimizers;  ///< at least one ("none" by default)
  std::vector<std::uint64_t> seeds;
  double timeLimit = 60.0;          ///< seconds per task (planning), > 0
  std::int64_t maxIterations = -1;  ///< -1: none
  int threads = 1;                  ///< planners racing per task
  int acmSamples = 2000;            ///< samples of the self-collision matrix per problem
  /// Memory one task may use (MiB), given to Slurm as --mem-per-cpu / threads; 0: the
  /// cluster's default.
  int memoryMb = 0;

  /// Number of tasks: problems × planners × optimizers × seeds.
  std::size_t taskCount() const {
    return problems.size() * planners.size() * optimizers.size() * seeds.size();
  }
};

/// Reads the campaign file `file`. Relative paths in it (problems, results) are taken from its
/// folder. Throws ImportError naming the file, line and key (see the file comment); checks the
/// problems' files exist and reads them to hash their content, but does not load them.
Campaign loadCampaignFile(const std::filesystem::path& file);

/// Reads campaign text; `sourceName` names it in messages, relative paths are taken from
/// `baseDirectory`. Throws ImportError.
Campaign parseCampaignString(const std::string& text, const std::string& sourceName,
                             const std::filesystem::path& baseDirectory);

}  // namespace afford::campaign
