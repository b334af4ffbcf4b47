// The "shortcut" optimizer: random shortcuts that keep the manipulation semantics of a
// solution path (docs/post-processing.md).
//
// The path (flattened) is split into runs: maximal sequences of consecutive segments that carry
// the same transition label and stay in the leaf of the run's first configuration (the path
// solver of the transition, rhs from the run start, is satisfied at every segment end). Each
// iteration picks a run (probability proportional to its length) and t1 < t2 uniformly in it,
// checks that q(t1) and q(t2) are in the run's leaf, projects the straight interpolation
// between them progressively (certify: continuity balls), validates the certified path
// continuously, and replaces [t1, t2] when the new piece is valid and shorter by at least
// `min_improvement`. Unlabelled segments (label -1) and run boundaries are never crossed, so
// grasp and release events stay where they are.
//
// Before the shortcuts, manipulation steps that achieve nothing are removed (revisits.hpp): a
// detour from a grasp state back to the same leaf of its loop transition (an object put down
// where it was taken, taken again by the same grasp) is replaced by one direct piece of that
// loop when one is valid, with its grasps and releases.

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "afford/graph/graph.hpp"
#include "afford/model/configuration.hpp"
#include "afford/planning/collision_filter.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/plugin.hpp"
#include "afford/planning/validation.hpp"
#include "direct_piece.hpp"
#include "revisits.hpp"

namespace afford {
namespace {

struct Run {
  int transition = -1;
  std::vector<PathPtr> segments;
  std::shared_ptr<const Solver> solver;  // path solver, rhs from the run start (null: fixed)
  double length() const {
    double l = 0.0;
    for (const PathPtr& p : segments) l += p->length();
    return l;
  }
};

/// The optimizer's parameters; each default is written once, here.
struct ShortcutSettings {
  std::int64_t iterations = 100;
  double minImprovement = 1e-4;
  double leafTolerance = 1e-6;
  double validationTolerance = 1e-4;
  double chordStep = 0.05;
  int hessianSamples = 50;
  double radiusFactor = 0.9;
  int revisitAttempts = 16;
};

const ParameterBindings<ShortcutSettings>& shortcutBindings() {
  static const ParameterBindings<ShortcutSettings> b = [] {
    using S = ShortcutSettings;
    ParameterBindings<S> p;
    p.integer(&S::iterations, "iterations", {1, 1e7}, "shortcut attempts")
        .real(&S::minImprovement, "min_improvement", {0.0, 1e3},
              "smallest length gain (path parameter) for a shortcut to be accepted")
        .real(&S::leafTolerance, "leaf_tolerance", {1e-12, 1.0},
              "error norm of the run's path constraints (rhs from the run start) allowed at "
              "both shortcut ends")
        .real(&S::validationTolerance, "validation_tolerance", {1e-9, 1.0},
              "continuous validation tolerance (metres)")
        .real(&S::chordStep, "chord_step", {1e-4, 10.0},
              "breakpoint spacing when validating constrained pieces")
        .integer(&S::hessianSamples, "hessian_samples", {1, 1e5},
                 "samples of the Hessian-bound estimate per transition")
        .real(&S::radiusFactor, "radius_factor", {1e-3, 1.0},
              "continuity radius factor lambda of the progressive projector")
        .integer(&S::revisitAttempts, "revisit_attempts", {0, 1e4},
                 "pairs of configurations tried per detour that returns to a grasp state's leaf "
                 "(grasps and releases that achieve nothing); 0 keeps every detour");
    return p;
  }();
  return b;
}

class ShortcutOptimizer : public Optimizer {
 public:
  ShortcutOptimizer()
      : Optimizer({"shortcut",
                   "random shortcuts inside runs of one transition and one leaf, projected "
                   "continuously and validated"}) {
    for (const ParameterSpec& spec : shortcutBindings().specs()) declareParameter(spec);
  }

 protected:
  std::shared_ptr<const PathVector> doOptimize(const Problem& problem,
                                               const std::shared_ptr<const PathVector>& path,
                                               std::uint64_t seed,
                                               const StopCondition& stop) override {
    if (!problem.graph || !problem.collision) return path;
    const Graph& graph = *problem.graph;
    const PathVector::Ptr flat = path->flatten();
    const ShortcutSettings settings = shortcutBindings().read(parameters());
    const double leafTol = settings.leafTolerance;
    const double minGain = settings.minImprovement;
    const std::int64_t iterations = settings.iterations;

    DirectPieceSettings pieceSettings;
    pieceSettings.validationTolerance = settings.validationTolerance;
    pieceSettings.chordStep = settings.chordStep;
    pieceSettings.hessianSamples = settings.hessianSamples;
    pieceSettings.radiusFactor = settings.radiusFactor;
    DirectPieces pieces(problem, pieceSettings, seed);
    StopWatch watch(stop);
    const PathVector::Ptr direct =
        removeRevisits(problem, flat, pieces, settings.revisitAttempts, leafTol, watch);
    bool improved = direct != flat;

    std::vector<Run> runs = splitRuns(graph, *direct, leafTol);
    std::mt19937_64 rng(seed);
    PlannerStatus why;
    for (std::int64_t it = 0; it < iterations && !watch.shouldStop(it, why); ++it) {
      // A run, with probability proportional to its length.
      std::vector<double> lengths(runs.size());
      for (std::size_t r = 0; r < runs.size(); ++r)
        lengths[r] = runs[r].solver ? runs[r].length() : 0.0;
      if (std::all_of(lengths.begin(), lengths.end(), [](double l) { return l <= 0; })) break;
      std::discrete_distribution<std::size_t> pick(lengths.begin(), lengths.end());
      Run& run = runs[pick(rng)];
      const PathVector::Ptr pv = PathVector::create(run.segments, 1e-6);
      std::uniform_real_distribution<double> u(0.0, pv->length());
      double t1 = u(rng), t2 = u(rng);
      if (t1 > t2) std::swap(t1, t2);
      if (t2 - t1 <= minGain) continue;

      SolverData sdata(*run.solver);
      Vector q1, q2;
      if (!pv->eval(t1, q1, &pieces.workspace()) || !pv->eval(t2, q2, &pieces.workspace()))
        continue;
      if (run.solver->errorNorm(sdata, q1) > leafTol || run.solver->errorNorm(sdata, q2) > leafTol)
        continue;
      const ConstrainedPath::Ptr piece =
          pieces.connect(run.solver, run.transition, q1, q2, (t2 - t1) - minGain);
      if (!piece) continue;
      auto segments = splice(*pv, t1, t2, piece);
      if (!segments) continue;
      run.segments = std::move(*segments);
      improved = true;
    }
    if (!improved) return path;
    std::vector<PathPtr> all;
    for (const Run& r : runs)
      for (const PathPtr& p : r.segments) all.push_back(p);
    return PathVector::create(std::move(all), 1e-6);
  }

 private:
  static std::vector<Run> splitRuns(const Graph& graph, const PathVector& flat, double tol) {
    std::vector<Run> runs;
    const int nt = static_cast<int>(graph.transitions().size());
    for (const PathPtr& seg : flat.segments()) {
      const int label = seg->transition();
      bool joins = !runs.empty() && runs.back().solver && runs.back().transition == label;
      if (joins) {
        SolverData d(*runs.back().solver);
        joins = runs.back().solver->errorNorm(d, seg->initial()) <= tol &&
                runs.back().solver->errorNorm(d, seg->end()) <= tol;
      }
      if (joins) {
        runs.back().segments.push_back(seg);
        continue;
      }
      Run r;
      r.transition = label;
      r.segments.push_back(seg);
      if (label >= 0 && label < nt) {
        auto solver = std::make_shared<Solver>(
            graph.pathSolver(label, &seg->initial(), std::nullopt, RestingObjects::Locked));
        SolverData d(*solver);
        // A segment that does not stay in its own leaf is kept as it is.
        if (solver->errorNorm(d, seg->initial()) <= tol && solver->errorNorm(d, seg->end()) <= tol)
          r.solver = std::move(solver);
      }
      runs.push_back(std::move(r));
    }
    return runs;
  }
};

Optimizer* createShortcut() {
  return new ShortcutOptimizer();
}

const AffordPluginFactory kFactories[] = {
    {"shortcut", AFFORD_PLUGIN_OPTIMIZER, "0.1.0",
     "random shortcuts inside runs of one transition and one leaf", nullptr, &createShortcut}};

}  // namespace
}  // namespace afford

AFFORD_DEFINE_PLUGIN("afford-shortcut", afford::kFactories)
