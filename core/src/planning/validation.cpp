#include "afford/planning/validation.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "afford/collision/pair_distance.hpp"
#include "afford/model/configuration.hpp"

namespace afford {

const char* toString(Validity v) {
  switch (v) {
    case Validity::Valid:
      return "valid";
    case Validity::NotFinite:
      return "not finite";
    case Validity::OutOfBounds:
      return "out of bounds";
    case Validity::Collision:
      return "collision";
    case Validity::ProjectionFailed:
      return "projection failed";
    case Validity::MaxIterations:
      return "max iterations";
  }
  return "?";
}

const char* toString(ValidationMethod m) {
  switch (m) {
    case ValidationMethod::Progressive:
      return "progressive";
    case ValidationMethod::Dichotomy:
      return "dichotomy";
    case ValidationMethod::Discretized:
      return "discretized";
  }
  return "?";
}

ValidationModel::ValidationModel(std::shared_ptr<const CollisionModel> collision)
    : collision_(collision ? std::move(collision)
                           : throw std::invalid_argument("ValidationModel: null collision model")),
      bounds_(collision_->sharedModel()) {
  for (const CollisionPair& p : collision_->activePairs())
    pairChains_.emplace_back(bounds_.jointsBelowCommonAncestor(p.geometry1, p.geometry2),
                             bounds_.jointsBelowCommonAncestor(p.geometry2, p.geometry1));
}

ValidationData::ValidationData(const ValidationModel& model)
    : collision(model.collision()), kinematics(model.model()) {}

void ConfigurationValidationResult::clear() {
  status = Validity::Valid;
  coordinate = -1;
  message.clear();
  pair = CollidingPair();
}

void PathValidationResult::clear() {
  status = Validity::Valid;
  validLength = 0.0;
  invalidParameter = std::numeric_limits<double>::quiet_NaN();
  pair = CollidingPair();
  message.clear();
  validPart.reset();
  configurations = distanceQueries = aabbCertified = collisionChecks = 0;
}

namespace {

void fillPair(const Model& model, int g1, int g2, FrameIndex b1, FrameIndex b2, double clearance,
              CollidingPair& out) {
  out.geometry1 = g1;
  out.geometry2 = g2;
  out.geometryName1 = model.collisionGeometries[g1].name;
  out.geometryName2 = model.collisionGeometries[g2].name;
  out.body1 = b1;
  out.body2 = b2;
  out.bodyName1 = model.frames[b1].name;
  out.bodyName2 = model.frames[b2].name;
  out.clearance = clearance;
}

// Finite values and unit rotations; bounds. Returns Valid or the problem (with message).
Validity checkValues(const Model& m, const Vector& q, bool bounds, double tol, int& coordinate,
                     std::string& message) {
  for (int i = 0; i < m.nq; ++i)
    if (!std::isfinite(q[i])) {
      coordinate = i;
      message = "coordinate " + std::to_string(i) + " (" + m.describeQIndex(i) + ") is not finite";
      return Validity::NotFinite;
    }
  if (!isNormalized(m, q, 1e-6)) {
    message = "a quaternion or (cos, sin) pair is not of unit norm";
    return Validity::NotFinite;
  }
  if (bounds)
    for (int i = 0; i < m.nq; ++i)
      if (q[i] < m.lowerPositionLimit[i] - tol || q[i] > m.upperPositionLimit[i] + tol) {
        coordinate = i;
        std::ostringstream os;
        os << "coordinate " << i << " (" << m.describeQIndex(i) << ") = " << q[i] << " is outside ["
           << m.lowerPositionLimit[i] << ", " << m.upperPositionLimit[i] << "]";
        message = os.str();
        return Validity::OutOfBounds;
      }
  return Validity::Valid;
}

/// Outcome of validating one straight chord over s ∈ [0, 1].
struct ChordOutcome {
  Validity status = Validity::Valid;
  double s = 1.0;  ///< certified up to s (1 when valid)
  CollidingPair pair;
  std::string message;
};

class ChordValidator {
 public:
  ChordValidator(const ValidationModel& vm, ValidationData& d, const PathValidationRequest& r,
                 PathValidationResult& res)
      : vm_(vm), m_(vm.model()), cm_(vm.collision()), d_(d), req_(r), res_(res) {}

  ChordOutcome run(const Vector& qa, const Vector& qb) {
    qa_ = qa;
    qb_ = qb;
    v_ = difference(m_, qa, qb);
    vm_.velocityBounds().compute(qa, v_, d_.velocityBounds);
    if (req_.method == ValidationMethod::Dichotomy) return dichotomy();
    return progressive(0.0);
  }

 private:
  Vector at(double s) const {
    if (s <= 0.0) return qa_;
    if (s >= 1.0) return qb_;
    return integrate(m_, qa_, s * v_);
  }

  bool skipped(int index) const { return req_.ignoredPairs && (*req_.ignoredPairs)[index]; }

  // Relative bound: joints supporting both geometries do not change their distance.
  double speed(int index) const {
    const CollisionPair& p = cm_.activePairs()[index];
    const auto& [n1, n2] = vm_.pairChains()[index];
    return vm_.velocityBounds().pairBound(d_.velocityBounds, p.geometry1, n1, p.geometry2, n2);
  }

  // Places geometry at s; returns false (filling out) when q(s) is invalid as a value.
  bool place(double s, ChordOutcome& out) {
    if (++res_.configurations > req_.maxIterations) {
      out.status = Validity::MaxIterations;
      out.s = s;
      out.message =
          "path validation exceeded " + std::to_string(req_.maxIterations) + " configurations";
      return false;
    }
    const Vector q = at(s);
    int coordinate = -1;
    const Validity v =
        checkValues(m_, q, req_.checkBounds, req_.boundTolerance, coordinate, out.message);
    if (v != Validity::Valid) {
      out.status = v;
      out.s = s;
      return false;
    }
    placeCollisionGeometries(cm_, d_.collision, m_, d_.kinematics, q, false);
    return true;
  }

  double exactClearance(int index) {
    ++res_.distanceQueries;
    computePairDistance(cm_, d_.collision, index, false, pd_);
    return pd_.clearance - req_.relativeDistanceError * std::max(pd_.distance, 0.0);
  }

  void collide(int index, double s, double clearance, ChordOutcome& out) {
    const CollisionPair& p = cm_.activePairs()[index];
    out.status = Validity::Collision;
    out.s = s;
    fillPair(m_, p.geometry1, p.geometry2, p.body1, p.body2, clearance, out.pair);
  }

  // Conservative advancement of every pair from s0 (HPP's progressive continuous validation).
  ChordOutcome progressive(double s0) {
    ChordOutcome out;
    const int n = static_cast<int>(cm_.activePairs().size());
    heap_.clear();
    // Every pair is due at s0, in index order as the heap would give them; most are certified
    // there for the whole chord, so only the others enter the heap.
    if (s0 < 1.0) {
      int first = 0;
      while (first < n && skipped(first)) ++first;
      if (first == n) return out;
      if (!place(s0, out)) return out;
      for (int k = first; k < n; ++k)
        if (!skipped(k) && !advance(k, s0, out)) return out;
    }
    std::vector<int> due;
    while (!heap_.empty() && heap_.front().first < 1.0) {
      const double u = heap_.front().first;
      due.clear();
      while (!heap_.empty() && heap_.front().first <= u) {
        due.push_back(heap_.front().second);
        std::pop_heap(heap_.begin(), heap_.end(), std::greater<Entry>());
        heap_.pop_back();
      }
      if (!place(u, out)) return out;
      for (int k : due)
        if (!advance(k, u, out)) return out;
    }
    return out;
  }

  // Pair k at u (geometry placed there): certified to s = 1, rescheduled where its clearance
  // may have dropped to tol / 2 (never to 0: the configuration reported at the end of the valid
  // prefix is strictly collision-free), or false with the collision in `out`.
  bool advance(int k, double u, ChordOutcome& out) {
    const double tol = req_.tolerance, half = 0.5 * tol;
    const CollisionPair& p = cm_.activePairs()[k];
    const double V = speed(k);
    const double rest = 1.0 - u;
    const double box = aabbDistance(cm_, d_.collision, k) - p.margin;
    if (box > tol && (V == 0.0 || box - half >= V * rest)) {  // cannot meet before s = 1
      ++res_.aabbCertified;
      return true;
    }
    const double c = exactClearance(k);
    if (c <= tol) {
      collide(k, u, c, out);
      return false;
    }
    if (V == 0.0 || c - half >= V * rest) return true;
    heap_.emplace_back(u + (c - half) / V, k);
    std::push_heap(heap_.begin(), heap_.end(), std::greater<Entry>());
    return true;
  }

  // Radius (in s) certified around the configuration placed last, capped at h; -1 and a
  // collision in `out` when a pair's clearance is at most the tolerance.
  double radius(double s, double h, ChordOutcome& out) {
    const auto& pairs = cm_.activePairs();
    double r = h;
    const double tol = req_.tolerance;
    for (int k = 0; k < static_cast<int>(pairs.size()); ++k) {
      if (skipped(k)) continue;
      const CollisionPair& p = pairs[k];
      const double V = speed(k);
      const double box = aabbDistance(cm_, d_.collision, k) - p.margin;
      if (box > tol && box - 0.5 * tol >= V * r) {
        ++res_.aabbCertified;
        continue;
      }
      const double c = exactClearance(k);
      if (c <= tol) {
        collide(k, s, c, out);
        return -1.0;
      }
      if (V > 0.0) r = std::min(r, (c - 0.5 * tol) / V);
    }
    return r;
  }

  // Dichotomy: certify balls around samples breadth first; on a collision, find the first one
  // progressively from the start of the first uncovered interval.
  ChordOutcome dichotomy() {
    ChordOutcome out;
    if (!place(0.0, out)) return out;
    const double r0 = radius(0.0, 1.0, out);
    if (r0 < 0.0) return out;
    if (r0 >= 1.0) return out;
    std::deque<std::pair<double, double>> open;  // uncovered (a, b), in increasing order of a
    double firstGap = r0;
    auto fail = [&](ChordOutcome& o) {
      // Collision at o.s: the first collision lies in [firstGap, o.s].
      ChordOutcome p = progressive(firstGap);
      if (p.status == Validity::Valid) return o;  // cannot happen (o.s collides); be safe
      return p;
    };
    if (!place(1.0, out)) return out;
    const double r1 = radius(1.0, 1.0 - r0, out);
    if (r1 < 0.0) return fail(out);
    if (1.0 - r1 > r0) open.emplace_back(r0, 1.0 - r1);
    while (!open.empty()) {
      const auto [a, b] = open.front();
      open.pop_front();
      const double mid = 0.5 * (a + b), h = 0.5 * (b - a);
      if (!place(mid, out)) {
        // An invalid value (bounds) in the middle: certify progressively up to it.
        ChordOutcome p = progressive(firstGap);
        return p.status == Validity::Valid ? out : p;
      }
      const double r = radius(mid, h, out);
      if (r < 0.0) return fail(out);
      if (r < h) {
        open.emplace_back(a, mid - r);
        open.emplace_back(mid + r, b);
      }
      // The first uncovered point: the smallest a left open.
      firstGap = 1.0;
      for (const auto& [oa, ob] : open) firstGap = std::min(firstGap, oa);
    }
    return out;
  }

  const ValidationModel& vm_;
  const Model& m_;
  const CollisionModel& cm_;
  ValidationData& d_;
  const PathValidationRequest& req_;
  PathValidationResult& res_;
  Vector qa_, qb_, v_;
  PairDistance pd_;
  using Entry = std::pair<double, int>;  ///< (s at which the pair is due, pair index)
  std::vector<Entry> heap_;              ///< min-heap on s, then index
};

/// Continuous validation of a leaf path over [offset, offset + length]; returns false at the
/// first problem (result filled).
bool validateLeaf(const ValidationModel& vm, ValidationData& d, const Path& path, double offset,
                  const PathValidationRequest& req, PathValidationResult& res) {
  ChordValidator chords(vm, d, req, res);
  auto report = [&](const ChordOutcome& o, double t0, double t1) {
    res.status = o.status;
    res.validLength = offset + t0 + o.s * (t1 - t0);
    res.invalidParameter = res.validLength;
    res.pair = o.pair;
    res.message = o.message;
    return false;
  };
  if (const auto* sp = dynamic_cast<const StraightPath*>(&path)) {
    const ChordOutcome o = chords.run(sp->initial(), sp->end());
    if (o.status != Validity::Valid) return report(o, 0.0, path.length());
    return true;
  }
  // Breakpoints: waypoints of a constrained path, subdivided to at most chordStep.
  std::vector<double> corners{0.0, path.length()};
  if (const auto* cp = dynamic_cast<const ConstrainedPath*>(&path))
    corners = cp->waypointParameters();
  std::vector<double> ts;
  const double step = req.chordStep > 0.0 ? req.chordStep : path.length();
  for (std::size_t k = 0; k + 1 < corners.size(); ++k) {
    const double a = corners[k], b = corners[k + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / step - 1e-12)));
    for (int i = 0; i < n; ++i) ts.push_back(a + (b - a) * i / n);
  }
  ts.push_back(path.length());
  Vector qa, qb;
  qa = path.initial();
  for (std::size_t i = 1; i < ts.size(); ++i) {
    if (!path.eval(ts[i], qb, &d.workspace)) {
      res.status = Validity::ProjectionFailed;
      res.validLength = offset + ts[i - 1];
      res.invalidParameter = offset + ts[i];
      res.message =
          "the constrained path could not be projected at t = " + std::to_string(offset + ts[i]);
      return false;
    }
    const ChordOutcome o = chords.run(qa, qb);
    if (o.status != Validity::Valid) return report(o, ts[i - 1], ts[i]);
    qa = qb;
  }
  if (ts.size() == 1) {  // zero length: the one configuration
    const ChordOutcome o = chords.run(qa, qa);
    if (o.status != Validity::Valid) return report(o, 0.0, 0.0);
  }
  return true;
}

bool validateContinuous(const ValidationModel& vm, ValidationData& d, const Path& path,
                        double offset, const PathValidationRequest& req,
                        PathValidationResult& res) {
  if (const auto* pv = dynamic_cast<const PathVector*>(&path)) {
    for (std::size_t i = 0; i < pv->numSegments(); ++i)
      if (!validateContinuous(vm, d, *pv->segment(i), offset + pv->segmentStart(i), req, res))
        return false;
    return true;
  }
  return validateLeaf(vm, d, path, offset, req, res);
}

bool validateDiscretized(const ValidationModel& vm, ValidationData& d, const Path& path,
                         const PathValidationRequest& req, PathValidationResult& res) {
  const Model& m = vm.model();
  const double L = path.length();
  const double step = req.step > 0.0 ? req.step : std::max(L, 1.0);
  const long n = static_cast<long>(std::ceil(L / step - 1e-12));
  CollisionRequest creq;
  creq.validateConfiguration = false;
  creq.ignoredPairs = req.ignoredPairs;
  Vector q;
  double previous = 0.0;
  for (long k = 0; k <= n; ++k) {
    const double t = std::min(L, k * step);
    ++res.configurations;
    auto fail = [&](Validity v) {
      res.status = v;
      res.validLength = previous;
      res.invalidParameter = t;
      return false;
    };
    if (!path.eval(t, q, &d.workspace)) {
      res.message = "the path could not be projected at t = " + std::to_string(t);
      return fail(Validity::ProjectionFailed);
    }
    int coordinate = -1;
    const Validity v =
        checkValues(m, q, req.checkBounds, req.boundTolerance, coordinate, res.message);
    if (v != Validity::Valid) return fail(v);
    ++res.collisionChecks;
    if (checkCollision(vm.collision(), d.collision, m, d.kinematics, q, creq, d.collisionResult)) {
      const CollisionContact& c = d.collisionResult.contacts.front();
      fillPair(m, c.geometry1, c.geometry2, c.body1, c.body2,
               std::numeric_limits<double>::quiet_NaN(), res.pair);
      return fail(Validity::Collision);
    }
    previous = t;
  }
  return true;
}

}  // namespace

bool validateConfiguration(const ValidationModel& vm, ValidationData& d, const Vector& q,
                           ConfigurationValidationResult& result, double boundTolerance,
                           const std::vector<char>* ignoredPairs) {
  result.clear();
  const Model& m = vm.model();
  if (q.size() != m.nq)
    throw std::invalid_argument("validateConfiguration: the configuration has size " +
                                std::to_string(q.size()) +
                                ", expected nq = " + std::to_string(m.nq));
  result.status = checkValues(m, q, true, boundTolerance, result.coordinate, result.message);
  if (result.status != Validity::Valid) return false;
  CollisionRequest creq;
  creq.validateConfiguration = false;
  creq.ignoredPairs = ignoredPairs;
  if (checkCollision(vm.collision(), d.collision, m, d.kinematics, q, creq, d.collisionResult)) {
    const CollisionContact& c = d.collisionResult.contacts.front();
    fillPair(m, c.geometry1, c.geometry2, c.body1, c.body2,
             std::numeric_limits<double>::quiet_NaN(), result.pair);
    result.status = Validity::Collision;
    result.message = "'" + c.geometryName1 + "' collides with '" + c.geometryName2 + "'";
    return false;
  }
  return true;
}

bool validatePath(const ValidationModel& vm, ValidationData& d, const Path& path,
                  const PathValidationRequest& request, PathValidationResult& result) {
  result.clear();
  if (&path.model() != &vm.model())
    throw std::invalid_argument("validatePath: the path is not a path of the validation model");
  if (request.ignoredPairs && request.ignoredPairs->size() != vm.collision().activePairs().size())
    throw std::invalid_argument(
        "validatePath: ignoredPairs has " + std::to_string(request.ignoredPairs->size()) +
        " entries, the collision model " + std::to_string(vm.collision().activePairs().size()) +
        " active pairs");
  const bool ok = request.method == ValidationMethod::Discretized
                      ? validateDiscretized(vm, d, path, request, result)
                      : validateContinuous(vm, d, path, 0.0, request, result);
  if (ok) {
    result.status = Validity::Valid;
    result.validLength = path.length();
    result.validPart = path.extract(0.0, path.length());
  } else {
    if (result.status == Validity::Collision && result.message.empty())
      result.message =
          "'" + result.pair.geometryName1 + "' collides with '" + result.pair.geometryName2 + "'";
    result.validPart = path.extract(0.0, result.validLength);
  }
  return ok;
}

}  // namespace afford
