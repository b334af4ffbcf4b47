// Direct pieces for the shortcut optimizer: the straight interpolation between two
// configurations of one leaf of a transition, projected progressively onto the leaf (certified
// by continuity balls, Hessian bounds estimated once per transition) and validated
// continuously with the collision pairs the transition keeps fixed left out.
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "afford/planning/collision_filter.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/planner.hpp"
#include "afford/planning/validation.hpp"

namespace afford {

/// The segments of `path` with [t1, t2] replaced by `piece` (which must join q(t1) and q(t2)):
/// the leaf segments of the parts before and after, zero-length ones dropped; nullopt when a
/// part cannot be extracted or the pieces do not join. Precondition: 0 <= t1 <= t2 <=
/// path.length().
std::optional<std::vector<PathPtr>> splice(const PathVector& path, double t1, double t2,
                                           const PathPtr& piece);

/// The settings a direct piece is made and checked with.
struct DirectPieceSettings {
  double validationTolerance = 1e-4;  ///< metres
  double chordStep = 0.05;            ///< breakpoint spacing of constrained pieces
  int hessianSamples = 50;            ///< samples of a Hessian-bound estimate
  double radiusFactor = 0.9;          ///< continuity radius factor of the projector
};

/// Makes direct pieces for one problem. Not thread-safe (one per optimization).
class DirectPieces {
 public:
  /// Preconditions: problem.graph and problem.collision are set; `seed` seeds the Hessian-bound
  /// estimates (one stream per transition, independent of the order they are asked in).
  DirectPieces(const Problem& problem, const DirectPieceSettings& settings, std::uint64_t seed);

  /// The certified, collision-free piece q1 → q2 on `solver` (its right-hand side selects the
  /// leaf) labelled `transition`, ending within 1e-6 of q2; nullptr when the projection is not
  /// complete, ends elsewhere or a collision is found. Precondition: `transition` is an index of
  /// the problem's graph and `solver` one of its transitions' solvers. A piece longer than
  /// `maxLength` is refused before it is validated.
  ConstrainedPath::Ptr connect(const std::shared_ptr<const Solver>& solver, int transition,
                               const Vector& q1, const Vector& q2,
                               double maxLength = std::numeric_limits<double>::infinity());

  PathWorkspace& workspace() { return vdata_.workspace; }

 private:
  const Problem& problem_;
  DirectPieceSettings settings_;
  std::uint64_t seed_;
  ValidationModel vmodel_;
  ValidationData vdata_;
  CollisionFilters filters_;
  std::map<int, double> hessian_;  // per transition
};

}  // namespace afford
