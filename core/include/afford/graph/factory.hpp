/// @file factory.hpp
/// Generates the constraint graph of a Model from its annotations (Mirabel 2017, "Constraint graph
/// generation"): every gripper (on robots and on objects, e.g. magnets) × handle combination
/// allowed by the rules, with placements on the cell's contact surfaces. See docs/graph.md for
/// the states, waypoints, level sets and names it produces.
#pragma once

#include <map>
#include <optional>
#include <utility>

#include "afford/cell/cell.hpp"
#include "afford/graph/graph.hpp"
#include "afford/graph/rule_pattern.hpp"

namespace afford {

struct GraphOptions {
  /// Tried in order; the first whose two patterns fully match (gripper name, handle name)
  /// decides. Unmatched pairs are allowed.
  std::vector<GraphRule> rules;
  /// When set, only these (gripper, handle) pairs are allowed (and the rules must allow them
  /// too). Names are the Model's prefixed names; unknown names throw std::invalid_argument.
  std::optional<std::vector<std::pair<std::string, std::string>>> allowedGrasps;
  /// Weight per transition or chain name (a chain's weight is on its first edge). Unknown
  /// names throw std::invalid_argument (a typo would otherwise be silently ignored).
  std::map<std::string, double> weights;
  double loopWeight = 1.0;      ///< transit and transfer loops
  double graspWeight = 1.0;     ///< grasp and release chains
  double levelSetWeight = 1.0;  ///< level-set transitions
  /// Pregrasp / grasp-while-placed / preplace waypoint states; false gives single-edge chains.
  bool waypoints = true;
  /// Height of the preplace waypoint above the support (0: no preplace waypoint), for objects
  /// and contacts `preplacementDistances` does not name.
  double preplacementDistance = 0.05;
  /// Per object or per contact of an object (TaskModel::preplacementDistances): a contact's
  /// statement wins over its object's, which wins over `preplacementDistance`. An object whose
  /// contacts all get 0 has no preplace waypoint. Unknown objects or contacts, a contact of
  /// another part, a statement given twice and a negative or non-finite distance throw
  /// std::invalid_argument.
  std::vector<PreplacementDistance> preplacementDistances;
  /// Margin of the placement 'inside' row (the contact centroid this far inside the support).
  double placementMargin = 0.0;
  /// Joints locked in states (HPP's locked joints added to the graph): each is a constraint of
  /// the listed grasp states (and of their waypoint states) and a leaf parameter of every
  /// transition inside them, so it keeps the value it has where the motion starts. An empty
  /// state list means every state. Unknown joint or state names throw std::invalid_argument.
  struct JointLock {
    std::string joint;
    std::vector<std::string> states;
  };
  std::vector<JointLock> lockedJoints;
  /// Constraints of every state (HPP's graph-wide constraints, e.g. the balance of a legged
  /// robot, staticStability): added to each grasp state and so to its waypoint states and to
  /// every transition. They must not have Equality rows (their target is fixed, not a leaf);
  /// buildGraph throws std::invalid_argument naming one that has.
  ConstraintSet commonConstraints;
  /// Rules over whole grasp states (TaskModel::stateRules); empty: all states the pair rules
  /// allow. Invalid patterns and rules with unequal list lengths throw std::invalid_argument.
  std::vector<StateRule> stateRules;
  /// Level-set transitions for the crossed foliation (grasps with a free grasp parameter, and
  /// releases onto a support).
  bool levelSets = true;
  /// The Newton setting of every solver the graph makes (Graph::projection).
  SolverOptions projection;
};

/// Graph rules compiled once, to decide many (gripper, handle) pairs.
/// Thread safety: immutable after construction; const calls from many threads are safe.
class RuleMatcher {
 public:
  /// Throws std::invalid_argument naming the rule for a pattern RulePattern refuses.
  explicit RuleMatcher(const std::vector<GraphRule>& rules);
  std::size_t size() const { return rules_.size(); }
  /// Whether rule `rule`'s gripper (handle) pattern fully matches `name`.
  bool matchesGripper(std::size_t rule, const std::string& name) const;
  bool matchesHandle(std::size_t rule, const std::string& name) const;
  /// The index of the first rule whose two patterns match, or -1 (no rule: allowed).
  /// O(rules) pattern matches, each linear in the name's length.
  int decidingRule(const std::string& gripper, const std::string& handle) const;
  /// Whether the rules allow `gripper` to hold `handle`.
  bool allows(const std::string& gripper, const std::string& handle) const;

 private:
  struct Compiled {
    RulePattern grippers, handles;
    bool allow = true;
  };
  std::vector<Compiled> rules_;
};

/// Whether the rules and the explicit list allow `gripper` to hold `handle` (names prefixed).
bool graspAllowed(const GraphOptions& options, const std::string& gripper,
                  const std::string& handle);

/// Throws std::invalid_argument for a preplacement statement naming no object part of `model`
/// (closest name given), a contact that is not one of the object's, a negative or non-finite
/// distance, or an object and contact stated twice (GraphOptions::preplacementDistances).
void checkPreplacementDistances(const Model& model,
                                const std::vector<PreplacementDistance>& statements);

/// Builds the graph. Throws std::invalid_argument for an invalid rule regex, an unknown name in
/// allowedGrasps or weights, or a negative weight.
std::shared_ptr<const Graph> buildGraph(std::shared_ptr<const Model> model,
                                        const GraphOptions& options = GraphOptions());

}  // namespace afford
