#include "afford/graph/state_rules.hpp"

#include <stdexcept>

namespace afford {

namespace {

RulePattern compile(const std::string& pattern, std::size_t rule, const char* what) {
  try {
    return RulePattern(pattern);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("state rule " + std::to_string(rule) + ": " + what + " pattern: " +
                                e.what());
  }
}

}  // namespace

bool StateRuleMatcher::matches(const RulePattern& pattern, const std::string& text) {
  return pattern.fullMatch(text);
}

StateRuleMatcher::StateRuleMatcher(const std::vector<StateRule>& rules,
                                   const std::vector<std::string>& grippers) {
  for (std::size_t r = 0; r < rules.size(); ++r) {
    const StateRule& rule = rules[r];
    if (rule.grippers.size() != rule.handles.size())
      throw std::invalid_argument("state rule " + std::to_string(r) + " has " +
                                  std::to_string(rule.grippers.size()) + " gripper patterns and " +
                                  std::to_string(rule.handles.size()) +
                                  " handle patterns; give one handle pattern per gripper pattern");
    Compiled c;
    c.allow = rule.allow;
    c.patternOfGripper.assign(grippers.size(), -1);
    for (std::size_t i = 0; i < rule.grippers.size(); ++i) {
      c.nothing.push_back(rule.handles[i].empty());
      c.handles.push_back(compile(rule.handles[i].empty() ? "^$" : rule.handles[i], r, "handle"));
      if (rule.grippers[i].empty()) continue;  // selects no gripper
      const RulePattern g = compile(rule.grippers[i], r, "gripper");
      for (std::size_t k = 0; k < grippers.size(); ++k) {
        if (!matches(g, grippers[k])) continue;
        if (c.patternOfGripper[k] >= 0)
          throw std::invalid_argument(
              "state rule " + std::to_string(r) + ": gripper '" + grippers[k] +
              "' is selected by two patterns ('" + rule.grippers[c.patternOfGripper[k]] +
              "' and '" + rule.grippers[i] + "'); each gripper gets one handle pattern");
        c.patternOfGripper[k] = static_cast<int>(i);
      }
    }
    rules_.push_back(std::move(c));
  }
}

int StateRuleMatcher::decidingRule(const std::vector<std::string>& held) const {
  for (std::size_t r = 0; r < rules_.size(); ++r) {
    const Compiled& c = rules_[r];
    bool applies = true;
    for (std::size_t k = 0; k < c.patternOfGripper.size() && applies; ++k) {
      const int i = c.patternOfGripper[k];
      if (i < 0) continue;
      const std::string& h = k < held.size() ? held[k] : std::string();
      applies = c.nothing[i] ? h.empty() : matches(c.handles[i], h);
    }
    if (applies) return static_cast<int>(r);
  }
  return -1;
}

bool StateRuleMatcher::allows(const std::vector<std::string>& held) const {
  if (rules_.empty()) return true;
  const int r = decidingRule(held);
  return r >= 0 && rules_[static_cast<std::size_t>(r)].allow;
}

}  // namespace afford
