#include "afford/graph/rule_pattern.hpp"

#include <re2/re2.h>

#include <stdexcept>

#include "afford/io/input_limits.hpp"

namespace afford {
namespace {

// Group nesting, counted outside character classes and escapes. RE2 parses without
// recursion, but a bound keeps messages and compile times small for hand-written rules.
std::size_t groupNesting(const std::string& pattern) {
  std::size_t depth = 0, deepest = 0;
  bool inClass = false;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    const char c = pattern[i];
    if (c == '\\') {
      ++i;
    } else if (inClass) {
      inClass = c != ']';
    } else if (c == '[') {
      inClass = true;
      if (i + 1 < pattern.size() && pattern[i + 1] == ']') ++i;  // "[]...]": ']' is literal
    } else if (c == '(') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ')' && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

std::string quoted(const std::string& pattern) {
  return pattern.size() <= 80 ? "'" + pattern + "'"
                              : "'" + pattern.substr(0, 60) + "...' (" +
                                    std::to_string(pattern.size()) + " characters)";
}

std::shared_ptr<const re2::RE2> compile(const std::string& pattern) {
  const InputLimits& limits = inputLimits();
  if (pattern.size() > limits.maxPatternLength)
    throw std::invalid_argument("rule pattern " + quoted(pattern) + " is " +
                                std::to_string(pattern.size()) +
                                " characters long, above the limit of " +
                                limitText(limits.maxPatternLength, "AFFORD_MAX_PATTERN_LENGTH"));
  if (const std::size_t nesting = groupNesting(pattern); nesting > limits.maxPatternNesting)
    throw std::invalid_argument("rule pattern " + quoted(pattern) + " nests groups " +
                                std::to_string(nesting) + " deep, above the limit of " +
                                limitText(limits.maxPatternNesting, "AFFORD_MAX_PATTERN_NESTING"));
  re2::RE2::Options options;
  options.set_log_errors(false);
  options.set_max_mem(8 << 20);  // the compiled program of any sane rule is a few KiB
  auto re = std::make_shared<const re2::RE2>(pattern, options);
  if (!re->ok())
    throw std::invalid_argument("rule pattern " + quoted(pattern) +
                                " is not a valid regular expression: " + re->error() +
                                " (RE2 syntax; back-references and look-around are not "
                                "supported)");
  return re;
}

}  // namespace

RulePattern::RulePattern(const std::string& pattern)
    : pattern_(pattern), compiled_(compile(pattern)) {}

bool RulePattern::fullMatch(std::string_view name) const {
  return re2::RE2::FullMatch(re2::StringPiece(name.data(), name.size()), *compiled_);
}

void checkRulePattern(const std::string& pattern) {
  compile(pattern);
}

}  // namespace afford
