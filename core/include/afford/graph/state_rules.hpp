/// @file state_rules.hpp
/// Rules over whole grasp states with the semantics of HPP's constraint graph factory (its
/// Python `Rules`): a rule pairs gripper patterns with handle patterns, selects for each
/// pattern the grippers it matches and applies to a complete grasp assignment when every
/// selected gripper holds a handle its paired pattern matches ("" = nothing). The first rule
/// that applies decides; an assignment no rule applies to is refused.
///
/// Thread safety: immutable after construction; const calls from many threads are safe.
#pragma once

#include <string>
#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/graph/rule_pattern.hpp"

namespace afford {

class StateRuleMatcher {
 public:
  /// Compiles `rules` against the cell's gripper names (prefixed, in Model order). Throws
  /// std::invalid_argument naming the rule for an invalid pattern, lists of unequal length,
  /// or a gripper two patterns of one rule select.
  StateRuleMatcher(const std::vector<StateRule>& rules, const std::vector<std::string>& grippers);
  bool empty() const { return rules_.empty(); }
  /// The index of the first rule that applies to `held` (per gripper, the name of the handle
  /// it holds or "" for none), or -1.
  int decidingRule(const std::vector<std::string>& held) const;
  /// Whether the rules allow the assignment: true without rules, else the deciding rule's
  /// `allow`, false when none applies.
  bool allows(const std::vector<std::string>& held) const;

 private:
  /// Full match of a compiled pattern; the one place the regular expression engine is used.
  static bool matches(const RulePattern& pattern, const std::string& text);
  struct Compiled {
    /// Per gripper, the index into `handles` of the pattern that selects it, or -1.
    std::vector<int> patternOfGripper;
    std::vector<RulePattern> handles;
    std::vector<char> nothing;  ///< handles[i] was "" (holds nothing)
    bool allow = true;
  };
  std::vector<Compiled> rules_;
};

}  // namespace afford
