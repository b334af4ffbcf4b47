#include "afford/planning/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "afford/model/configuration.hpp"

namespace afford {
namespace {

void checkWeights(const Model& model, const Vector& weights) {
  if (weights.size() == 0) return;
  if (weights.size() != model.nv) {
    std::ostringstream os;
    os << "path weights have size " << weights.size() << ", expected nv = " << model.nv;
    throw std::invalid_argument(os.str());
  }
  for (Eigen::Index k = 0; k < weights.size(); ++k)
    if (!(weights[k] > 0.0) || !std::isfinite(weights[k])) {
      std::ostringstream os;
      os << "path weight " << k << " ("
         << model.describeQIndex(model.joints[model.jointOfV[k]].idxQ) << ") is " << weights[k]
         << ", expected a finite positive value";
      throw std::invalid_argument(os.str());
    }
}

void checkSize(const Model& model, const Vector& q, const char* what) {
  if (q.size() != model.nq) {
    std::ostringstream os;
    os << what << " has size " << q.size() << ", expected nq = " << model.nq;
    throw std::invalid_argument(os.str());
  }
}

bool project(const Solver& solver, PathWorkspace* workspace,
             const std::shared_ptr<const Solver>& shared, Vector& q) {
  if (workspace) return solver.solve(workspace->solverData(shared), q).converged();
  SolverData data(solver);
  return solver.solve(data, q).converged();
}

}  // namespace

SolverData& PathWorkspace::solverData(const std::shared_ptr<const Solver>& solver) {
  for (std::size_t k = 0; k < cache_.size(); ++k)
    if (cache_[k].first == solver) {
      if (k + 1 != cache_.size())
        std::rotate(cache_.begin() + k, cache_.begin() + k + 1, cache_.end());
      return *cache_.back().second;
    }
  if (cache_.size() >= 8) cache_.erase(cache_.begin());
  cache_.emplace_back(solver, std::make_unique<SolverData>(*solver));
  return *cache_.back().second;
}

// ---------------------------------------------------------------------------------------- Path

Path::Path(std::shared_ptr<const Model> model, int transition)
    : model_(std::move(model)), transition_(transition) {
  if (!model_) throw std::invalid_argument("path: the model is null");
}

bool Path::eval(double t, Vector& q, PathWorkspace* workspace) const {
  if (std::isnan(t)) throw std::invalid_argument("Path::eval: the parameter is NaN");
  if (t <= 0.0) {
    q = initial_;
    return true;
  }
  if (t >= length_) {
    q = end_;
    return true;
  }
  return doEval(t, q, workspace);
}

bool Path::evalNormalized(double s, Vector& q, PathWorkspace* workspace) const {
  if (std::isnan(s)) throw std::invalid_argument("Path::evalNormalized: the parameter is NaN");
  return eval(s * length_, q, workspace);
}

PathPtr Path::extract(double t0, double t1) const {
  if (std::isnan(t0) || std::isnan(t1))
    throw std::invalid_argument("Path::extract: a parameter is NaN");
  t0 = std::clamp(t0, 0.0, length_);
  t1 = std::clamp(t1, 0.0, length_);
  return doExtract(t0, t1);
}

// -------------------------------------------------------------------------------- StraightPath

StraightPath::StraightPath(std::shared_ptr<const Model> model, int transition)
    : Path(std::move(model), transition) {}

std::shared_ptr<const StraightPath> StraightPath::create(std::shared_ptr<const Model> model,
                                                         const Vector& q0, const Vector& q1,
                                                         const Vector& weights, int transition) {
  if (!model) throw std::invalid_argument("StraightPath: the model is null");
  checkSize(*model, q0, "StraightPath: q0");
  checkSize(*model, q1, "StraightPath: q1");
  checkWeights(*model, weights);
  auto p = std::shared_ptr<StraightPath>(new StraightPath(std::move(model), transition));
  p->initial_ = q0;
  p->end_ = q1;
  p->weights_ = weights;
  p->velocity_ = difference(*p->model_, q0, q1);
  p->length_ = weights.size() ? p->velocity_.cwiseProduct(weights).norm() : p->velocity_.norm();
  return p;
}

bool StraightPath::doEval(double t, Vector& q, PathWorkspace*) const {
  q = integrate(*model_, initial_, (t / length_) * velocity_);
  return true;
}

PathPtr StraightPath::doExtract(double t0, double t1) const {
  Vector a, b;
  eval(t0, a);
  eval(t1, b);
  return create(model_, a, b, weights_, transition_);
}

// ----------------------------------------------------------------------------- ConstrainedPath

ConstrainedPath::ConstrainedPath(std::shared_ptr<const Model> model, int transition)
    : Path(std::move(model), transition) {}

ConstrainedPath::Ptr ConstrainedPath::create(std::shared_ptr<const Solver> solver,
                                             std::vector<Vector> waypoints, bool certified,
                                             int transition, const Vector& weights,
                                             PathWorkspace* workspace) {
  if (!solver) throw std::invalid_argument("ConstrainedPath: the solver is null");
  if (waypoints.size() < 2)
    throw std::invalid_argument("ConstrainedPath: at least two waypoints are needed");
  const std::shared_ptr<const Model>& model = solver->modelPtr();
  for (const Vector& w : waypoints) checkSize(*model, w, "ConstrainedPath: a waypoint");
  checkWeights(*model, weights);
  auto p = std::shared_ptr<ConstrainedPath>(new ConstrainedPath(model, transition));
  p->solver_ = std::move(solver);
  p->waypoints_ = std::move(waypoints);
  p->weights_ = weights;
  p->certified_ = certified;
  p->parameters_.push_back(0.0);
  for (std::size_t k = 1; k < p->waypoints_.size(); ++k)
    p->parameters_.push_back(p->parameters_.back() +
                             distance(*model, p->waypoints_[k - 1], p->waypoints_[k], weights));
  p->length_ = p->parameters_.back();
  p->initial_ = p->waypoints_.front();
  p->end_ = p->waypoints_.back();
  if (!project(*p->solver_, workspace, p->solver_, p->initial_)) return nullptr;
  if (!project(*p->solver_, workspace, p->solver_, p->end_)) return nullptr;
  return p;
}

ConstrainedPath::Ptr ConstrainedPath::create(const Solver& solver, const Vector& q0,
                                             const Vector& q1, int transition,
                                             const Vector& weights, PathWorkspace* workspace) {
  return create(std::make_shared<const Solver>(solver), {q0, q1}, false, transition, weights,
                workspace);
}

ConstrainedPath::Ptr ConstrainedPath::fromProjection(const Solver& solver,
                                                     const ProjectedPath& projected, int transition,
                                                     const Vector& weights,
                                                     PathWorkspace* workspace) {
  const auto& c = projected.configurations;
  if (c.size() < 2) return nullptr;
  bool certified = projected.radii.size() + 1 >= c.size();
  for (std::size_t k = 0; certified && k + 1 < c.size(); ++k)
    certified = solver.freeDistance(c[k], c[k + 1]) <= projected.radii[k] * (1.0 + 1e-12);
  return create(std::make_shared<const Solver>(solver), c, certified, transition, weights,
                workspace);
}

Vector ConstrainedPath::interpolated(double t) const {
  const auto it = std::upper_bound(parameters_.begin(), parameters_.end(), t);
  std::size_t i =
      it == parameters_.begin() ? 0 : static_cast<std::size_t>(it - parameters_.begin()) - 1;
  i = std::min(i, waypoints_.size() - 2);
  const double len = parameters_[i + 1] - parameters_[i];
  if (len <= 0.0) return waypoints_[i];
  const double s = std::clamp((t - parameters_[i]) / len, 0.0, 1.0);
  return interpolate(*model_, waypoints_[i], waypoints_[i + 1], s);
}

bool ConstrainedPath::doEval(double t, Vector& q, PathWorkspace* workspace) const {
  q = interpolated(t);
  return project(*solver_, workspace, solver_, q);
}

PathPtr ConstrainedPath::doExtract(double t0, double t1) const {
  std::vector<Vector> w;
  w.push_back(interpolated(t0));
  const double lo = std::min(t0, t1), hi = std::max(t0, t1);
  std::vector<Vector> inner;
  for (std::size_t k = 1; k + 1 < waypoints_.size(); ++k)
    if (parameters_[k] > lo && parameters_[k] < hi) inner.push_back(waypoints_[k]);
  if (t0 > t1) std::reverse(inner.begin(), inner.end());
  for (Vector& v : inner) w.push_back(std::move(v));
  w.push_back(interpolated(t1));
  // A sub-segment of a certified piece is the same set of points: still in the ball.
  return create(solver_, std::move(w), certified_, transition_, weights_);
}

CertifyResult certify(const ConstrainedPath& path, SolverData& data,
                      const ProjectorOptions& options) {
  CertifyResult out;
  const Solver& solver = path.solver();
  std::vector<Vector> samples{path.initial()};
  const auto& w = path.waypoints();
  for (std::size_t k = 1; k < w.size(); ++k) {
    const ProjectedPath piece = projectProgressive(solver, data, samples.back(), w[k], options);
    for (std::size_t i = 1; i < piece.configurations.size(); ++i)
      samples.push_back(piece.configurations[i]);
    if (!piece.complete()) {
      out.status = piece.status;
      break;
    }
  }
  if (samples.size() < 2) {
    if (out.status == ProjectionStatus::Complete && path.length() == 0.0)
      samples.push_back(samples.front());
    else
      return out;
  }
  out.path = ConstrainedPath::create(path.sharedSolver(), std::move(samples), true,
                                     path.transition(), path.weights());
  return out;
}

// ---------------------------------------------------------------------------------- PathVector

PathVector::PathVector(std::shared_ptr<const Model> model) : Path(std::move(model), -1) {}

PathVector::Ptr PathVector::create(std::vector<PathPtr> segments, double joinTolerance) {
  if (segments.empty()) throw std::invalid_argument("PathVector: no segment");
  for (std::size_t i = 0; i < segments.size(); ++i)
    if (!segments[i])
      throw std::invalid_argument("PathVector: segment " + std::to_string(i) + " is null");
  const std::shared_ptr<const Model>& model = segments.front()->sharedModel();
  auto p = std::shared_ptr<PathVector>(new PathVector(model));
  double start = 0.0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    if (&segments[i]->model() != model.get())
      throw std::invalid_argument("PathVector: segment " + std::to_string(i) +
                                  " is a path of another model");
    if (i > 0) {
      const double gap = distance(*model, segments[i - 1]->end(), segments[i]->initial());
      if (!(gap <= joinTolerance)) {
        std::ostringstream os;
        os << "PathVector: segment " << i << " starts " << gap << " away from the end of segment "
           << i - 1 << " (tolerance " << joinTolerance << ")";
        throw std::invalid_argument(os.str());
      }
    }
    p->starts_.push_back(start);
    start += segments[i]->length();
  }
  p->length_ = start;
  p->initial_ = segments.front()->initial();
  p->end_ = segments.back()->end();
  p->segments_ = std::move(segments);
  return p;
}

std::pair<std::size_t, double> PathVector::locate(double t) const {
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), t);
  std::size_t i = it == starts_.begin() ? 0 : static_cast<std::size_t>(it - starts_.begin()) - 1;
  return {i, std::clamp(t - starts_[i], 0.0, segments_[i]->length())};
}

bool PathVector::doEval(double t, Vector& q, PathWorkspace* workspace) const {
  const auto [i, local] = locate(t);
  return segments_[i]->eval(local, q, workspace);
}

PathPtr PathVector::doExtract(double t0, double t1) const {
  const bool reverse = t0 > t1;
  const double lo = std::min(t0, t1), hi = std::max(t0, t1);
  std::vector<PathPtr> parts;
  const auto [i0, l0] = locate(lo);
  if (lo == hi) {
    PathPtr p = segments_[i0]->extract(l0, l0);
    if (!p) return nullptr;
    return create({p}, std::numeric_limits<double>::infinity());
  }
  for (std::size_t i = i0; i < segments_.size(); ++i) {
    const double a = std::max(lo - starts_[i], 0.0);
    const double b = std::min(hi - starts_[i], segments_[i]->length());
    if (starts_[i] >= hi) break;
    if (b <= a) continue;  // touches this segment at one point only
    PathPtr p = reverse ? segments_[i]->extract(b, a) : segments_[i]->extract(a, b);
    if (!p) return nullptr;
    parts.push_back(std::move(p));
  }
  if (parts.empty()) {
    PathPtr p = segments_[i0]->extract(l0, l0);
    if (!p) return nullptr;
    return create({p});
  }
  if (reverse) std::reverse(parts.begin(), parts.end());
  // Sub-paths join up to round-off of the evaluation (projection tolerance for constraints).
  return create(std::move(parts), 1e-6);
}

PathVector::Ptr PathVector::flatten() const {
  std::vector<PathPtr> leaves;
  for (const PathPtr& s : segments_) {
    if (const auto* v = dynamic_cast<const PathVector*>(s.get())) {
      const Ptr f = v->flatten();
      leaves.insert(leaves.end(), f->segments_.begin(), f->segments_.end());
    } else {
      leaves.push_back(s);
    }
  }
  return create(std::move(leaves), std::numeric_limits<double>::infinity());
}

PathVector::Ptr PathVector::concatenate(const PathPtr& other, double joinTolerance) const {
  std::vector<PathPtr> s = segments_;
  s.push_back(other);
  return create(std::move(s), joinTolerance);
}

}  // namespace afford
