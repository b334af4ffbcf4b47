/// @file rule_pattern.hpp
/// The regular expressions of graph rules, matched by RE2: time linear in the name matched
/// and memory bounded at compile time, whatever the pattern (no catastrophic backtracking).
///
/// Syntax: RE2's (https://github.com/google/re2/wiki/Syntax), which covers what rules use
/// (`.`, `*`, `+`, `?`, `{m,n}`, `[...]`, `(...)`, `|`, `\d`, `\w`); back-references and
/// look-around are refused with a message. A pattern always matches the whole name.
/// Patterns longer than InputLimits::maxPatternLength or with groups nested deeper than
/// InputLimits::maxPatternNesting are refused before RE2 sees them.
///
/// Thread safety: a RulePattern is immutable once built; fullMatch is safe from many threads.
#pragma once

#include <memory>
#include <string>
#include <string_view>

namespace re2 {
class RE2;
}

namespace afford {

class RulePattern {
 public:
  /// Compiles `pattern`. Throws std::invalid_argument naming the pattern (and what is wrong:
  /// RE2's message, the length or the nesting with its limit) when it cannot be used.
  explicit RulePattern(const std::string& pattern);

  /// Whether the pattern matches all of `name`.
  bool fullMatch(std::string_view name) const;

  const std::string& pattern() const { return pattern_; }

 private:
  std::string pattern_;
  std::shared_ptr<const re2::RE2> compiled_;
};

/// Throws as RulePattern's constructor does; for checking a pattern without keeping it.
void checkRulePattern(const std::string& pattern);

}  // namespace afford
