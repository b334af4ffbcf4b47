// Graph rule patterns (afford/graph/rule_pattern.hpp): RE2 full matches, refused patterns
// with their reason, and patterns that would backtrack catastrophically in a backtracking
// engine matched in bounded work.
#include "afford/graph/rule_pattern.hpp"

#include <gtest/gtest.h>

#include "afford/graph/factory.hpp"
#include "afford/io/input_limits.hpp"

namespace afford {
namespace {

bool refused(const std::string& pattern, const std::string& reason) {
  try {
    RulePattern p(pattern);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    return true;
  }
  return false;
}

TEST(RulePattern, MatchesTheWholeName) {
  const RulePattern p("arm/.*");
  EXPECT_TRUE(p.fullMatch("arm/gripper"));
  EXPECT_FALSE(p.fullMatch("xarm/gripper"));
  EXPECT_FALSE(RulePattern("arm").fullMatch("arm/gripper"));  // not a search
  EXPECT_TRUE(RulePattern("box/(top|side_x_(minus|plus))").fullMatch("box/side_x_plus"));
  EXPECT_FALSE(RulePattern("box/(top|side)").fullMatch("box/top_crossed"));
  EXPECT_TRUE(RulePattern("[a-z]+\\d{2}").fullMatch("cube07"));
  EXPECT_TRUE(RulePattern("").fullMatch(""));
  EXPECT_FALSE(RulePattern("").fullMatch("a"));
  // Names are UTF-8: a dot is one character, not one byte.
  EXPECT_TRUE(RulePattern("caf.").fullMatch("caf\xc3\xa9"));
}

TEST(RulePattern, RefusesWhatItCannotMatchWithTheReason) {
  EXPECT_TRUE(refused("arm/(", "missing )"));
  EXPECT_TRUE(refused("(a)\\1", "invalid escape"));
  EXPECT_TRUE(refused("(?=a)", "invalid perl operator"));
  EXPECT_TRUE(refused("a{1001}", "invalid repetition size"));
  EXPECT_TRUE(
      refused(std::string(inputLimits().maxPatternLength + 1, 'a'), "AFFORD_MAX_PATTERN_LENGTH"));
  const std::size_t deep = inputLimits().maxPatternNesting + 1;
  EXPECT_TRUE(refused(std::string(deep, '(') + "a" + std::string(deep, ')'),
                      "nests groups " + std::to_string(deep) + " deep"));
  // Parentheses inside a class or escaped do not nest.
  std::string flat;
  for (std::size_t k = 0; k < deep; ++k) flat += "[(]\\(";
  EXPECT_NO_THROW(RulePattern{flat});
}

TEST(RulePattern, BacktrackingPatternsMatchInLinearTime) {
  // (a+)+b against a long run of a's: exponential for a backtracking engine (std::regex did
  // not return), a single pass for RE2.
  const std::string name(100000, 'a');
  EXPECT_FALSE(RulePattern("(a+)+b").fullMatch(name));
  EXPECT_FALSE(RulePattern("(a|aa)+c").fullMatch(name));
  EXPECT_TRUE(RulePattern("(a|aa)+").fullMatch(name));
  EXPECT_FALSE(RulePattern("(.*a){20}b").fullMatch(name));
}

TEST(RulePattern, TheFactoryNamesTheRule) {
  try {
    RuleMatcher({{"arm/.*", ".*", true}, {"(", ".*", false}});
    ADD_FAILURE() << "an invalid rule was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("graph rule 1: rule pattern '('"), std::string::npos)
        << e.what();
  }
  const RuleMatcher rules({{"arm/.*", "box/top", false}});
  EXPECT_FALSE(rules.allows("arm/gripper", "box/top"));
  EXPECT_TRUE(rules.allows("arm/gripper", "box/side"));
}

}  // namespace
}  // namespace afford
