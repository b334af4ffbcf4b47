/// @file leaf_tracking.hpp
/// Leaf tracking for the crossed foliation (Mirabel & Lamiraux, ICRA 2017): per level-set
/// transition, the distinct *target leaves* (values of levelSet.targetLeaf, e.g. one object's
/// placement) among the leaves the roadmap reached, so that an extension along the transition
/// can aim at a leaf another component reached; and the seed of such an extension's
/// projection.
///
/// Candidates are grouped by target leaf rather than listed by state leaf: a goal-side
/// component keeps the object it does not move at the same placement in hundreds of leaves,
/// and drawing state leaves would almost always offer that one placement (on swap, where it
/// is occupied by the other box, 9 tries in 10).
///
/// Thread safety: one planner thread.
#pragma once

#include <memory>
#include <vector>

#include "afford/constraints/functions.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/kinematics.hpp"
#include "goal_agreement.hpp"
#include "roadmap.hpp"

namespace afford::mrrt {

class LeafTracker {
 public:
  /// `graph` outlives this.
  LeafTracker(const Graph& graph, std::shared_ptr<const Model> model);

  /// For level-set transition t and a node of component `fromRoot`: the groups of leaves
  /// (one group per distinct target leaf) that hold leaves of other components, each group
  /// listing those leaves. With `towardsGoal`, only the groups whose target value is a goal's
  /// (by `agreement`, which must be up to date) when there are any. Empty: no candidate.
  std::vector<std::vector<int>> candidates(TransitionIndex t, int fromRoot, Roadmap& roadmap,
                                           bool towardsGoal, const GoalAgreement& agreement);

  /// Seeds the projection of a level-set target of t for a placement (`placement`, t's
  /// target part, or null: q is left alone): the robot holding the object where the target
  /// leaf (at qLeaf) puts it, on its support as the support stands in qNear. From q_rand the
  /// object is rarely above the support of the target leaf, so the placement's polygon pair,
  /// chosen by proximity, names another surface than the target's and the projection fails on
  /// the surface row. The seed is an inverse-kinematics solve of t's target constraints
  /// without the object's placement, the object's joint locked at that pose (the grasp makes
  /// it an output of the robot's joints); q is left alone when that fails or the object is
  /// not on a floating joint at the root.
  void seedTarget(TransitionIndex t, const ContactPlacement* placement, const Vector& qNear,
                  const Vector& qLeaf, Vector& q);

 private:
  struct Targets {
    struct Group {
      Vector rhs;
      std::vector<int> leaves;
    };
    std::vector<Group> groups;
    std::vector<int> groupOfLeaf;  ///< per leaf seen: its group, -1 when the condition fails
  };
  void update(TransitionIndex t, const Roadmap& roadmap);

  const Graph* graph_;
  std::shared_ptr<const Model> model_;
  std::vector<Targets> targets_;  ///< per transition
  Data leafKinematics_, nearKinematics_;
};

}  // namespace afford::mrrt
