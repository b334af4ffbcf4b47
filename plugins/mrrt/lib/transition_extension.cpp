#include "transition_extension.hpp"

#include <algorithm>
#include <random>

#include "afford/constraints/continuity.hpp"
#include "afford/graph/membership.hpp"
#include "afford/model/configuration.hpp"

namespace afford::mrrt {

namespace {
/// Samples of a release's landing, and the depth the solution checker accepts for an object
/// resting on its support (SolutionCheckOptions::restingDepth).
constexpr int kLandingSamples = 200;
constexpr double kRestingDepth = 1e-5;
/// Fraction of a level-set motion, at its end, within which the contact it makes may appear.
constexpr double kContactApproach = 0.25;

PathPtr relabel(const PathPtr& path, TransitionIndex label) {
  const auto* cp = dynamic_cast<const ConstrainedPath*>(path.get());
  if (!cp) return nullptr;
  return ConstrainedPath::create(cp->sharedSolver(), cp->waypoints(), cp->certified(), label,
                                 cp->weights());
}
}  // namespace

// Long motions (not short, not level sets) are also checked with the containing state's
// mask: the transition mask of an edge leaving a preplace waypoint skips the object against
// its support along the whole transfer, which would let it pass through the table.
// Level-set motions end in contact (the object placed, or grasped), which their transition
// mask allows along the whole motion; strictMasks_ also applies the containing state's mask,
// used on all but the end of the motion (see validate), so that the object does not pass
// through its support, nor the fingers through the object, on the way.
TransitionExtender::TransitionExtender(const Problem& problem, std::uint64_t seed,
                                       const Settings& settings)
    : problem_(&problem),
      graph_(problem.graph.get()),
      model_(problem.model),
      seed_(seed),
      settings_(settings),
      validation_(std::make_unique<ValidationModel>(problem.collision)),
      vdata_(std::make_unique<ValidationData>(*validation_)),
      filters_(std::make_unique<CollisionFilters>(*graph_, *problem.collision)),
      landingData_(std::make_unique<CollisionData>(*problem.collision)),
      landingKinematics_(std::make_unique<Data>(*model_)),
      projectionPhase_(profile_.phase("projection")),
      continuityPhase_(profile_.phase("continuity")),
      hessianPhase_(profile_.phase("hessian-bound")),
      collisionPhase_(profile_.phase("collision")) {
  request_.method = settings.validation;
  request_.tolerance = settings.tolerance;
  const int nt = static_cast<int>(graph_->transitions().size());
  for (int t = 0; t < nt; ++t) {
    const Transition& tr = graph_->transition(t);
    std::vector<char> mask = filters_->transition(t);
    std::vector<char> strict = mask;
    const std::vector<char>& inState = filters_->state(tr.containingState);
    for (std::size_t k = 0; k < strict.size(); ++k) strict[k] = strict[k] && inState[k];
    if (!tr.isShort && !tr.isLevelSet()) mask = strict;
    // Pairs the motion may bring into contact: skipped by its mask, checked in its state.
    std::vector<char> landing(mask.size(), 1);
    for (std::size_t k = 0; k < mask.size(); ++k) landing[k] = !(mask[k] && !strict[k]);
    landingOnly_.push_back(std::move(landing));
    masks_.push_back(std::move(mask));
    strictMasks_.push_back(std::move(strict));
  }
  stats_.assign(nt, TransitionStatistics{});
  for (int t = 0; t < nt; ++t) stats_[t].name = graph_->transition(t).name;
  computeReverses();
}

void TransitionExtender::computeReverses() {
  const auto& ts = graph_->transitions();
  const int nt = static_cast<int>(ts.size());
  reverse_.assign(nt, -1);
  prefix_.assign(nt, -1);
  auto sameSet = [](const ConstraintSet& a, const ConstraintSet& b) {
    return a.implicitConstraints == b.implicitConstraints &&
           a.explicitConstraints == b.explicitConstraints;
  };
  for (int t = 0; t < nt; ++t) {
    if (ts[t].isLevelSet()) continue;
    for (int r = 0; r < nt && reverse_[t] < 0; ++r)
      if (!ts[r].isLevelSet() && ts[r].from == ts[t].to && ts[r].to == ts[t].from &&
          ts[r].containingState == ts[t].containingState &&
          sameSet(ts[r].pathConstraints, ts[t].pathConstraints))
        reverse_[t] = r;
    for (int r = 0; r < nt && prefix_[t] < 0; ++r)
      if (!ts[r].isLevelSet() && ts[r].from == ts[t].from && ts[r].to == ts[t].containingState &&
          ts[r].containingState == ts[t].containingState &&
          sameSet(ts[r].pathConstraints, ts[t].pathConstraints))
        prefix_[t] = r;
  }
}

bool TransitionExtender::validConfiguration(const Vector& q, StateIndex state) {
  ConfigurationValidationResult result;
  const PhaseProfile::Scope timed(profile_, collisionPhase_);
  return validateConfiguration(*validation_, *vdata_, q, result, 1e-9, &filters_->state(state));
}

// Estimated once per transition and set of locked resting objects, on the motion's own solver
// (which has no placement function for the locked objects): cheaper than on the graph's
// constraints, and a bound of the constraints the motion is actually projected on.
double TransitionExtender::hessianBound(TransitionIndex t, const Solver& solver) {
  std::vector<int> locked;
  for (const auto& x : solver.explicitConstraints())
    if (dynamic_cast<const ExplicitLockedJoint*>(x.get())) locked.push_back(x->outputJoint());
  std::sort(locked.begin(), locked.end());
  const auto key = std::make_pair(static_cast<int>(t), locked);
  if (const auto it = hessian_.find(key); it != hessian_.end()) return it->second;
  if (settings_.hessianSamples <= 0) return hessian_[key] = settings_.hessianBound;
  const PhaseProfile::Scope timed(profile_, hessianPhase_);
  SolverData data(solver);
  std::uint64_t salt = static_cast<std::uint64_t>(t);
  for (int j : locked) salt = salt * 1000003ull + static_cast<std::uint64_t>(j);
  std::mt19937_64 rng(seed_ * 1000003ull + salt);
  HessianBoundOptions o;
  o.samples = settings_.hessianSamples;
  return hessian_[key] = estimateHessianBound(solver, data, rng, o);
}

ConstrainedPath::Ptr TransitionExtender::projectPath(TransitionIndex t, const Solver& solver,
                                                     const Vector& q0, const Vector& q1,
                                                     bool& complete) {
  ProjectorOptions o;
  o.hessianBound = hessianBound(t, solver);
  o.maxSamples = 2000;
  const PhaseProfile::Scope timed(profile_, continuityPhase_);
  SolverData data(solver);
  const ProjectedPath pp = settings_.projector == Projector::Dichotomy
                               ? projectDichotomy(solver, data, q0, q1, o)
                               : projectProgressive(solver, data, q0, q1, o);
  complete = pp.complete();
  // The projector re-projects the target onto the path constraints: it may move it by about
  // the projection's error threshold (1e-3 in HPP's problems), so "reached" allows that much.
  const double reached = std::max(1e-6, 10.0 * membershipTolerance(*graph_));
  if (complete && distance(*model_, pp.configurations.back(), q1) > reached) complete = false;
  if (pp.configurations.size() < 2) return nullptr;
  return ConstrainedPath::fromProjection(solver, pp, t, problem_->distanceWeights);
}

bool TransitionExtender::validate(TransitionIndex t, const Path& path,
                                  PathValidationResult& result) {
  const PhaseProfile::Scope timed(profile_, collisionPhase_);
  PathValidationRequest request = request_;
  request.ignoredPairs = &masks_[t];
  if (!validatePath(*validation_, *vdata_, path, request, result)) return false;
  if (!graph_->transition(t).isLevelSet()) return true;
  // The contact of a level-set motion is made in the last kContactApproach of its length;
  // before that, the containing state's pairs are checked too.
  const double length = path.length();
  const double head = length * (1.0 - kContactApproach);
  if (head <= 0.0) return true;
  const PathPtr part = path.extract(0.0, head);
  if (!part) return false;
  request.ignoredPairs = &strictMasks_[t];
  PathValidationResult strict;
  if (!validatePath(*validation_, *vdata_, *part, request, strict)) {
    result = strict;  // its valid part is a prefix of `path` too
    return false;
  }
  if (graph_->transition(t).kind != TransitionKind::Release) return true;
  // The released object lands in the tail, where its pair with the support is not checked
  // continuously: it must touch, not sink (a joint-space motion can dip a corner into the
  // table before the end). Sampled with contact depths.
  CollisionRequest creq;
  creq.validateConfiguration = false;
  creq.stopAtFirstCollision = false;
  creq.enableContact = true;
  creq.ignoredPairs = &landingOnly_[t];
  Vector q;
  for (int k = 0; k <= kLandingSamples; ++k) {
    path.eval(head + (length - head) * k / kLandingSamples, q);
    if (!checkCollision(*problem_->collision, *landingData_, *model_, *landingKinematics_, q, creq,
                        landingResult_))
      continue;
    for (const CollisionContact& c : landingResult_.contacts)
      if (!c.withinMarginOnly && c.penetrationDepth > kRestingDepth) {
        result.status = Validity::Collision;
        result.validPart = nullptr;
        return false;
      }
  }
  return true;
}

std::optional<Extension> TransitionExtender::extend(const Vector& qNear, TransitionIndex t,
                                                    const Solver& targetSolver, Vector& q) {
  TransitionStatistics& st = stats_[t];
  ++st.tries;
  bool projected = false;
  {
    const PhaseProfile::Scope timed(profile_, projectionPhase_);
    SolverData tdata(targetSolver);
    projected = targetSolver.solve(tdata, q).converged() && withinBounds(*model_, q, 1e-9);
  }
  if (!projected) {
    ++st.projectionFailures;
    return std::nullopt;
  }
  const Transition& tr = graph_->transition(t);
  const Solver pathSolver = graph_->pathSolver(t, &qNear, std::nullopt, settings_.restingObjects);
  bool complete = false;
  ConstrainedPath::Ptr path = projectPath(t, pathSolver, qNear, q, complete);
  if (!path) {
    ++st.continuityFailures;
    return std::nullopt;
  }
  PathValidationResult vres;
  const bool valid = validate(t, *path, vres);
  PathPtr kept = valid ? PathPtr(path) : vres.validPart;
  if (!valid) complete = false;
  if (!kept || kept->length() < 1e-3) {
    if (valid)
      ++st.continuityFailures;
    else
      ++st.collisionFailures;
    return std::nullopt;
  }
  StateIndex endState = tr.to;
  TransitionIndex label = t;
  if (!complete) {
    // A prefix lies in the containing state: labelled by the transition into it, if any.
    if (tr.isShort || prefix_[t] < 0) {
      // Stopped short of the target: by a collision, or by the projection.
      if (valid)
        ++st.continuityFailures;
      else
        ++st.collisionFailures;
      return std::nullopt;
    }
    label = prefix_[t];
    endState = tr.containingState;
  }
  const Vector qEnd = kept->end();
  if (complete && tr.isLevelSet() && tr.realizedBy >= 0) {
    // A level-set target is in both leaves: the object grasped and placed. It is in the
    // grasp-while-placed waypoint of the chain realizing the same grasp or release, whose
    // edges (lift, retreat) are the ones that may leave it; the node is put in that state.
    const auto& chainStates = graph_->chain(tr.realizedBy).states;
    const auto s = graph_->stateOf(qEnd, membershipTolerance(*graph_));
    if (s && std::find(chainStates.begin(), chainStates.end(), *s) != chainStates.end())
      endState = *s;
  }
  if (!graph_->contains(endState, qEnd, membershipTolerance(*graph_))) {
    ++st.projectionFailures;
    return std::nullopt;
  }
  if (label != t) kept = relabel(kept, label);
  if (!kept) return std::nullopt;
  ++st.successes;
  return Extension{kept, qEnd, endState};
}

ConstrainedPath::Ptr TransitionExtender::connect(TransitionIndex label, const Vector& qa,
                                                 const Vector& qb) {
  const Solver solver = graph_->pathSolver(label, &qa, std::nullopt, settings_.restingObjects);
  bool complete = false;
  ConstrainedPath::Ptr path = projectPath(label, solver, qa, qb, complete);
  ++stats_[label].tries;
  if (!path || !complete) {
    ++stats_[label].continuityFailures;
    return nullptr;
  }
  PathValidationResult vres;
  if (!validate(label, *path, vres)) {
    ++stats_[label].collisionFailures;
    return nullptr;
  }
  ++stats_[label].successes;
  return path;
}

PathPtr TransitionExtender::backward(const PathPtr& forward) const {
  const int t = forward->transition();
  const auto* cp = dynamic_cast<const ConstrainedPath*>(forward.get());
  if (!cp || t < 0 || reverse_[t] < 0) return nullptr;
  std::vector<Vector> w(cp->waypoints().rbegin(), cp->waypoints().rend());
  return ConstrainedPath::create(cp->sharedSolver(), std::move(w), cp->certified(), reverse_[t],
                                 cp->weights());
}

}  // namespace afford::mrrt
