// `afford bench`: repeated solves of one cell over seeds, reported like published planner
// benchmarks (success rate, mean and median time, nodes, N_f, e_distri, e_foliation). Runs are
// not stored: a benchmark measures the planner, the project keeps the solves a user asked for.
#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "afford/campaign/measure.hpp"
#include "afford/math/statistics.hpp"
#include "afford/planning/race.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace afford::cli {
namespace {

struct BenchOptions {
  CellInput input;
  int seeds = 10;
  std::uint64_t firstSeed = 1;
  double timeLimit = 60.0;
  std::string planner;
  std::vector<std::string> params;
  int threads = 1;
  std::string csv;
  int acmSamples = 2000;
} benchOptions;

int runBench(const BenchOptions& o) {
  if (o.seeds < 1)
    throw std::invalid_argument("--seeds " + std::to_string(o.seeds) + ": at least 1");
  const LoadedCell loaded = loadCellInput(o.input);
  SolveSettings settings = loaded.settings;
  if (!o.planner.empty()) settings.planner = o.planner;
  if (!o.params.empty()) settings.plannerParameters = o.params;
  settings.timeLimit = o.timeLimit;
  settings.threads = o.threads;
  settings.optimizer = "none";  // the planner is measured, not the optimizer
  validate(settings);
  std::string capped;
  settings.threads = capRaceThreads(settings.threads, &capped);
  if (!capped.empty()) std::cerr << "afford: warning: " << capped << "\n";
  const auto problem = problemOf(loaded.cell, o.acmSamples, kCollisionMatrixSeed);

  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    if (!csv)
      throw std::invalid_argument("--csv '" + o.csv + "': cannot open the file for writing");
    csv << "seed,status,seconds,iterations,nodes,components,leaves,e_distri,e_foliation\n";
  }
  ProgressLine line;
  CancelOnInterrupt interrupt;
  std::vector<double> seconds, nodes, leaves, eDistri, eFoliation;
  int run = 0, solved = 0;
  std::cout << loaded.source << ", planner " << settings.planner << ", " << o.seeds
            << " seeds from " << o.firstSeed << ", " << settings.timeLimit << " s each"
            << (settings.threads > 1 ? ", " + std::to_string(settings.threads) + " threads" : "")
            << "\n";
  for (int k = 0; k < o.seeds && !CancelOnInterrupt::flag(); ++k) {
    settings.seed = o.firstSeed + static_cast<std::uint64_t>(k);
    // The same measured solve as every campaign task (progress samples unused here).
    const campaign::Measurement measured = campaign::measureSolve(
        plugins(), problem, settings, settings.timeLimit, &CancelOnInterrupt::flag(),
        [&](const Progress& p) {
          std::ostringstream os;
          os << "seed " << settings.seed << " (" << k + 1 << "/" << o.seeds << "): " << p.iterations
             << " iterations, " << p.nodes << " nodes; solved so far " << solved << "/" << run;
          line.update(os.str());
        });
    const SolveOutcome& out = measured.outcome;
    if (out.status == PlannerStatus::Cancelled) break;
    ++run;
    const PlannerStatistics& st = out.statistics;
    if (csv)
      csv << settings.seed << "," << toString(out.status) << "," << out.race.elapsed << ","
          << st.iterations << "," << st.nodes << "," << st.connectedComponents << "," << st.leaves
          << "," << st.eDistribution << "," << st.eFoliation << "\n";
    if (out.status != PlannerStatus::Solved) continue;
    ++solved;
    seconds.push_back(out.race.elapsed);
    nodes.push_back(static_cast<double>(st.nodes));
    leaves.push_back(static_cast<double>(st.leaves));
    eDistri.push_back(st.eDistribution);
    eFoliation.push_back(st.eFoliation);
  }
  line.clear();
  std::cout << std::left << std::setw(8) << "seeds" << std::setw(8) << "solved" << std::setw(9)
            << "success" << std::setw(10) << "mean s" << std::setw(10) << "median s"
            << std::setw(11) << "mean nodes" << std::setw(9) << "mean Nf" << std::setw(11)
            << "e_distri"
            << "e_foliation\n"
            << std::setw(8) << run << std::setw(8) << solved << std::setw(9) << std::fixed
            << std::setprecision(2) << (run ? double(solved) / run : 0.0) << std::setw(10)
            << std::setprecision(3) << mean(seconds) << std::setw(10) << median(seconds)
            << std::setw(11) << std::setprecision(0) << mean(nodes) << std::setw(9) << mean(leaves)
            << std::setw(11) << std::setprecision(6) << mean(eDistri) << std::setprecision(4)
            << mean(eFoliation) << "\n";
  if (csv) std::cout << "per-seed rows in " << o.csv << "\n";
  if (CancelOnInterrupt::flag()) std::cout << "cancelled after " << run << " seeds\n";
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app) {
  auto* c = app.add_subcommand(
      "bench",
      "Solve one cell over many seeds and report success rate, mean and median time, nodes, "
      "N_f, e_distri, e_foliation (runs are not stored)");
  addCellInput(c, benchOptions.input, "to benchmark");
  c->add_option("--seeds", benchOptions.seeds, "Number of seeds")->capture_default_str();
  c->add_option("--first-seed", benchOptions.firstSeed, "First seed")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--time-limit", benchOptions.timeLimit, "Seconds per seed")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--planner", benchOptions.planner, "Planner plugin (default: the project's)");
  c->add_option("--param", benchOptions.params, "Planner parameter KEY=VALUE (repeatable)");
  c->add_option("--threads", benchOptions.threads, "Planners racing per solve")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--csv", benchOptions.csv, "Write one row per seed to this CSV file");
  c->add_option("--acm-samples", benchOptions.acmSamples, "Samples of the self-collision matrix")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  registerCommand(c, [] { return runBench(benchOptions); });
}

}  // namespace afford::cli
