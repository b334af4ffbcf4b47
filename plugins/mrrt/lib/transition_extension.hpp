/// @file transition_extension.hpp
/// Motions along the constraint graph's transitions, for mrrt: projection of a target onto a
/// transition's target constraints, the continuous path along its path constraints
/// (progressive or dichotomy projector, per-transition Hessian bound), continuous validation
/// with the transition's collision mask, and the labelling of a cut prefix. Also the
/// transition tables the planner needs: the reverse of a transition and the transition
/// labelling a prefix. Counts tries and failures per transition.
///
/// Thread safety: one planner thread (scratch collision and kinematics data inside).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "afford/collision/collision.hpp"
#include "afford/model/kinematics.hpp"
#include "afford/planning/collision_filter.hpp"
#include "afford/planning/path.hpp"
#include "afford/planning/planner.hpp"
#include "afford/planning/validation.hpp"
#include "mrrt_settings.hpp"

namespace afford::mrrt {

/// Where an extension ended: its path (labelled with the transition it follows, or the one
/// into its containing state when cut short) and the state of its end.
struct Extension {
  PathPtr path;
  Vector end;
  StateIndex state = -1;
};

class TransitionExtender {
 public:
  /// Precondition: problem.graph, model and collision are set; `problem` outlives this.
  /// `seed` salts the Hessian bound estimates.
  TransitionExtender(const Problem& problem, std::uint64_t seed, const Settings& settings);

  /// reverse(t): the transition running the same motions backwards (from t.to to t.from, same
  /// containing state and path constraints), or -1 (level sets, none). prefix(t): the
  /// transition labelling a cut prefix of a motion along t (from t.from to its containing
  /// state), or -1.
  TransitionIndex reverse(TransitionIndex t) const { return reverse_[t]; }
  TransitionIndex prefix(TransitionIndex t) const { return prefix_[t]; }

  /// Whether q is collision-free with `state`'s collision mask (start and goal nodes).
  bool validConfiguration(const Vector& q, StateIndex state);

  /// Projects q with `targetSolver`, builds the continuous path along t's path constraints
  /// from qNear, validates it and returns the end of its longest valid prefix (at least 1 mm
  /// long) with the path there, or nullopt (counted in the statistics by cause).
  std::optional<Extension> extend(const Vector& qNear, TransitionIndex t,
                                  const Solver& targetSolver, Vector& q);
  /// The straight constrained path from qa to qb along `label`'s path constraints (rhs from
  /// qa), when it projects completely and is valid; null otherwise. Counted.
  ConstrainedPath::Ptr connect(TransitionIndex label, const Vector& qa, const Vector& qb);
  /// The path of `forward` run backwards, labelled with the reverse transition; null when its
  /// transition has none or it is not a constrained path.
  PathPtr backward(const PathPtr& forward) const;

  const std::vector<TransitionStatistics>& statistics() const { return stats_; }
  /// Where the extender's time went: target projection, continuity certification (the
  /// projected path), the Hessian bound estimates, collision validation. The planner may add
  /// its own phases that do not overlap these (nearest neighbours).
  PhaseProfile& profile() { return profile_; }
  const PhaseProfile& profile() const { return profile_; }

  /// The certified continuous path from q0 towards q1 along `solver` (t's path constraints in
  /// the leaf to follow), projected with the configured projector and t's Hessian bound;
  /// `complete` when it reaches q1 (within 1e-6). Null with fewer than two samples. Not
  /// validated, not counted in the statistics.
  ConstrainedPath::Ptr projectPath(TransitionIndex t, const Solver& solver, const Vector& q0,
                                   const Vector& q1, bool& complete);
  /// Continuous validation of a motion along t with t's collision masks (and, for a level-set
  /// motion, the strict head and the landing check of a release). Not counted.
  bool validate(TransitionIndex t, const Path& path, PathValidationResult& result);

 private:
  void computeReverses();
  double hessianBound(TransitionIndex t, const Solver& solver);

  const Problem* problem_;
  const Graph* graph_;
  std::shared_ptr<const Model> model_;
  std::uint64_t seed_;
  Settings settings_;
  PathValidationRequest request_;
  std::unique_ptr<ValidationModel> validation_;
  std::unique_ptr<ValidationData> vdata_;
  std::unique_ptr<CollisionFilters> filters_;
  /// Per transition: the pairs skipped along its motions; along a level-set motion except its
  /// end (strict); and the pairs a motion may bring into contact (landing).
  std::vector<std::vector<char>> masks_, strictMasks_, landingOnly_;
  std::unique_ptr<CollisionData> landingData_;
  std::unique_ptr<Data> landingKinematics_;
  CollisionResult landingResult_;
  std::map<std::pair<int, std::vector<int>>, double> hessian_;
  std::vector<TransitionStatistics> stats_;
  PhaseProfile profile_;
  int projectionPhase_, continuityPhase_, hessianPhase_, collisionPhase_;
  std::vector<TransitionIndex> reverse_, prefix_;
};

}  // namespace afford::mrrt
