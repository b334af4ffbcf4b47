#include "direct_piece.hpp"

#include "afford/constraints/continuity.hpp"
#include "afford/model/configuration.hpp"

#include <stdexcept>

namespace afford {
namespace {

// The leaf segments of p except zero-length ones, flattened by the core (no dynamic_cast
// across the module boundary).
void appendLeafSegments(std::vector<PathPtr>& out, const PathPtr& p) {
  const PathVector::Ptr flat = PathVector::create({p}, 1e-6)->flatten();
  for (const PathPtr& s : flat->segments())
    if (s->length() > 0) out.push_back(s);
}

}  // namespace

std::optional<std::vector<PathPtr>> splice(const PathVector& path, double t1, double t2,
                                           const PathPtr& piece) {
  std::vector<PathPtr> segments;
  if (t1 > 0) {
    auto pre = path.extract(0.0, t1);
    if (!pre) return std::nullopt;
    appendLeafSegments(segments, pre);
  }
  segments.push_back(piece);
  if (t2 < path.length()) {
    auto post = path.extract(t2, path.length());
    if (!post) return std::nullopt;
    appendLeafSegments(segments, post);
  }
  try {
    PathVector::create(segments, 1e-6);  // joins
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  return segments;
}

DirectPieces::DirectPieces(const Problem& problem, const DirectPieceSettings& settings,
                           std::uint64_t seed)
    : problem_(problem),
      settings_(settings),
      seed_(seed),
      vmodel_(problem.collision),
      vdata_(vmodel_),
      filters_(*problem.graph, *problem.collision) {}

ConstrainedPath::Ptr DirectPieces::connect(const std::shared_ptr<const Solver>& solver,
                                           int transition, const Vector& q1, const Vector& q2,
                                           double maxLength) {
  auto direct = ConstrainedPath::create(solver, {q1, q2}, false, transition,
                                        problem_.distanceWeights, &vdata_.workspace);
  if (!direct) return nullptr;
  SolverData sdata(*solver);
  auto h = hessian_.find(transition);
  if (h == hessian_.end()) {
    std::mt19937_64 rng(seed_ ^ (0x9e3779b97f4a7c15ull * std::uint64_t(transition + 1)));
    HessianBoundOptions ho;
    ho.samples = settings_.hessianSamples;
    h = hessian_.emplace(transition, estimateHessianBound(*solver, sdata, rng, ho)).first;
  }
  ProjectorOptions po;
  po.hessianBound = h->second;
  po.radiusFactor = settings_.radiusFactor;
  const CertifyResult cert = certify(*direct, sdata, po);
  if (cert.status != ProjectionStatus::Complete || !cert.path) return nullptr;
  if (distance(*problem_.model, cert.path->end(), q2) > 1e-6) return nullptr;
  if (cert.path->length() > maxLength) return nullptr;
  PathValidationRequest request;
  request.tolerance = settings_.validationTolerance;
  request.chordStep = settings_.chordStep;
  // Pairs the transition keeps fixed (objects resting on their support, a held object in its
  // gripper) are not checked.
  request.ignoredPairs = &filters_.transition(transition);
  PathValidationResult result;
  if (!validatePath(vmodel_, vdata_, *cert.path, request, result)) return nullptr;
  return cert.path;
}

}  // namespace afford
