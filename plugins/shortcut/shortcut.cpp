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
              "continuity radius factor lambda of the progressive projector");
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

    ValidationModel vmodel(problem.collision);
    ValidationData vdata(vmodel);
    PathValidationRequest request;
    request.tolerance = settings.validationTolerance;
    request.chordStep = settings.chordStep;
    // Pairs the transition keeps fixed (objects resting on their support, a held object in
    // its gripper) are not checked.
    const CollisionFilters filters(graph, *problem.collision);

    std::vector<Run> runs = splitRuns(graph, *flat, leafTol);
    std::mt19937_64 rng(seed);
    std::map<int, double> hessian;  // per transition
    StopWatch watch(stop);
    PlannerStatus why;
    bool improved = false;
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
      if (!pv->eval(t1, q1, &vdata.workspace) || !pv->eval(t2, q2, &vdata.workspace)) continue;
      if (run.solver->errorNorm(sdata, q1) > leafTol || run.solver->errorNorm(sdata, q2) > leafTol)
        continue;
      auto direct = ConstrainedPath::create(run.solver, {q1, q2}, false, run.transition,
                                            problem.distanceWeights, &vdata.workspace);
      if (!direct) continue;
      auto h = hessian.find(run.transition);
      if (h == hessian.end()) {
        std::mt19937_64 hrng(seed ^ (0x9e3779b97f4a7c15ull * (run.transition + 1)));
        HessianBoundOptions ho;
        ho.samples = settings.hessianSamples;
        h = hessian.emplace(run.transition, estimateHessianBound(*run.solver, sdata, hrng, ho))
                .first;
      }
      ProjectorOptions po;
      po.hessianBound = h->second;
      po.radiusFactor = settings.radiusFactor;
      const CertifyResult cert = certify(*direct, sdata, po);
      if (cert.status != ProjectionStatus::Complete || !cert.path) continue;
      const ConstrainedPath::Ptr piece = cert.path;
      if (distance(*problem.model, piece->end(), q2) > 1e-6) continue;
      if (piece->length() > (t2 - t1) - minGain) continue;
      PathValidationResult vr;
      request.ignoredPairs = &filters.transition(run.transition);
      if (!validatePath(vmodel, vdata, *piece, request, vr)) continue;

      std::vector<PathPtr> segments;
      if (t1 > 0) {
        auto pre = pv->extract(0.0, t1);
        if (!pre) continue;
        append(segments, pre);
      }
      segments.push_back(piece);
      if (t2 < pv->length()) {
        auto post = pv->extract(t2, pv->length());
        if (!post) continue;
        append(segments, post);
      }
      try {
        PathVector::create(segments, 1e-6);  // joins
      } catch (const std::invalid_argument&) {
        continue;
      }
      run.segments = std::move(segments);
      improved = true;
    }
    if (!improved) return path;
    std::vector<PathPtr> all;
    for (const Run& r : runs)
      for (const PathPtr& p : r.segments) all.push_back(p);
    return PathVector::create(std::move(all), 1e-6);
  }

 private:
  // Appends the leaf segments of p (a PathVector from extract) except zero-length ones.
  // Flattened by the core (no dynamic_cast across the module boundary).
  static void append(std::vector<PathPtr>& out, const PathPtr& p) {
    const PathVector::Ptr flat = PathVector::create({p}, 1e-6)->flatten();
    for (const PathPtr& s : flat->segments())
      if (s->length() > 0) out.push_back(s);
  }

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
            graph.pathSolver(label, &seg->initial(), SolverOptions(), RestingObjects::Locked));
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
