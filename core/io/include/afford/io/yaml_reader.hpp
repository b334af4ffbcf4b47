/// @file yaml_reader.hpp
/// Typed reads of a YAML document with the error quality of the scene file: every failure is an
/// ImportError naming the file, the 1-based line of the offending node and its key path, and
/// an unknown key suggests the closest valid one. Shared by the scene file
/// (scene/scene_file.hpp) and the campaign file (afford::campaign), so both report mistakes the
/// same way.
///
/// Thread safety: a YamlReader is a read-only view of a file name; reentrant.
#pragma once

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cstddef>
#include <string>
#include <vector>

#include "afford/io/import_error.hpp"

namespace afford {

/// Levenshtein distance between `a` and `b` (to suggest the valid name closest to a typo).
std::size_t editDistance(const std::string& a, const std::string& b);
/// The entry of `valid` within `maxDistance` edits of `name` (the nearest), empty when none.
std::string closestName(const std::string& name, const std::vector<std::string>& valid,
                        std::size_t maxDistance = 2);
/// `items` separated by `separator`.
std::string joined(const std::vector<std::string>& items, const char* separator = ", ");
/// What a node holds, for messages: "'text'", "a list", "a map", "nothing (null)".
std::string describeYaml(const YAML::Node& n);

/// Reads nodes of one YAML file; every failure throws ImportError at the node's line.
class YamlReader {
 public:
  /// `file` names the document in messages.
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }
  /// The location of `n` (line 0 when the node has no mark) with the key path `path`.
  SourceLocation at(const YAML::Node& n, const std::string& path) const;
  /// Throws ImportError at `n`.
  [[noreturn]] void fail(const YAML::Node& n, const std::string& path,
                         const std::string& message) const;

  /// Every key of `map` must be one of `valid`, given once; an unknown key names the closest
  /// valid one and lists them all.
  void checkKeys(const YAML::Node& map, const std::string& path,
                 const std::vector<std::string>& valid) const;
  const YAML::Node& requireMap(const YAML::Node& n, const std::string& path,
                               const char* what) const;
  const YAML::Node& requireList(const YAML::Node& n, const std::string& path,
                                const char* what) const;

  std::string text(const YAML::Node& n, const std::string& path) const;
  /// A non-empty name without blanks.
  std::string name(const YAML::Node& n, const std::string& path) const;
  /// A finite number.
  double number(const YAML::Node& n, const std::string& path) const;
  /// An integer of type Int, in its range.
  template <class Int>
  Int integer(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected an integer, got " + describeYaml(n));
    const std::string& s = n.Scalar();
    Int v = 0;
    const char* end = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), end, v);
    if (ec != std::errc() || ptr != end || s.empty())
      fail(n, path, "'" + s + "' is not an integer in range");
    return v;
  }
  bool boolean(const YAML::Node& n, const std::string& path) const;
  /// A list of exactly `count` numbers (any count when 0); `layout` says what they are.
  std::vector<double> numbers(const YAML::Node& n, const std::string& path, std::size_t count,
                              const std::string& layout) const;
  /// A map `parameter: value` as "KEY=VALUE" assignments in file order.
  std::vector<std::string> assignments(const YAML::Node& n, const std::string& path) const;

 private:
  std::string file_;
};

/// Parses `text` (named `sourceName` in messages); a syntax error throws ImportError at its
/// line.
YAML::Node parseYaml(const std::string& text, const std::string& sourceName);

}  // namespace afford
