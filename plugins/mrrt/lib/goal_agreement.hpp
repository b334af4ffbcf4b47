/// @file goal_agreement.hpp
/// How far a node is towards a goal configuration in the sense of the crossed foliation: the
/// graph's level-set transitions target leaves shared by several transitions (one object's
/// placement, shared by the releases of all its handles), the *target parts*; a node's score
/// is the largest number of target parts on which it agrees with one goal configuration (a
/// placed object where the goal has it in the world, other parts by value).
///
/// Thread safety: one planner thread.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "afford/constraints/functions.hpp"
#include "afford/constraints/solver.hpp"
#include "afford/graph/graph.hpp"
#include "afford/model/kinematics.hpp"
#include "roadmap.hpp"

namespace afford::mrrt {

class GoalAgreement {
 public:
  /// The distinct target parts of `graph`'s level-set transitions. `graph` outlives this.
  GoalAgreement(const Graph& graph, std::shared_ptr<const Model> model);

  /// Number of target parts (0 when the graph has no level-set transitions).
  int partCount() const { return static_cast<int>(parts_.size()); }
  /// The target part of transition t, or -1 (not a level set).
  int partOf(TransitionIndex t) const { return partOf_[t]; }
  /// The placement function of transition t's target part (owned by the graph), or null.
  const ContactPlacement* placementOf(TransitionIndex t) const;

  /// Brings the scores up to date with the roadmap: all of them again when goal nodes were
  /// added since the last call (`goalCount` counts them), the new nodes' otherwise.
  void update(const Roadmap& roadmap, int goalCount);
  /// Score of node n; precondition: update() since n was added.
  int score(int n) const { return nodeScore_[n]; }
  /// Whether `rhs`, a target-leaf value of level-set transition t, is a goal's value of it.
  bool isGoalValue(TransitionIndex t, const Vector& rhs) const;

  /// Per target part: its value at q (flattened leafOf), or empty when the condition fails.
  std::vector<Vector> partValues(const Vector& q) const;

 private:
  struct TargetPart {
    std::string key;
    const ConstraintSet* targetLeaf = nullptr;  ///< owned by the graph
    std::shared_ptr<Solver> condition;
    /// An object's placement: its function (owned by the graph), or null. Agreement with a
    /// goal is then in world poses of its first contact polygon.
    const ContactPlacement* placement = nullptr;
  };
  struct GoalParts {
    std::vector<Vector> values;
    std::vector<SE3> poses;
  };
  std::vector<SE3> partPoses(const Data& data) const;

  const Graph* graph_;
  std::shared_ptr<const Model> model_;
  Data kinematics_;
  std::vector<TargetPart> parts_;
  std::vector<int> partOf_;                     ///< per transition
  std::vector<std::vector<Vector>> leafParts_;  ///< per leaf: partValues of its representative
  std::vector<int> nodeScore_;                  ///< per node
  std::vector<GoalParts> goals_;                ///< per goal node
  int scoredGoals_ = -1;
};

}  // namespace afford::mrrt
