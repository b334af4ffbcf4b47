#include "afford/io/yaml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include <yaml-cpp/depthguard.h>

#include "afford/io/value_check.hpp"

namespace afford {
using YAML::Node;

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string closestName(const std::string& name, const std::vector<std::string>& valid,
                        std::size_t maxDistance) {
  std::string closest;
  std::size_t best = maxDistance + 1;
  for (const std::string& v : valid)
    if (const std::size_t d = editDistance(name, v); d < best) best = d, closest = v;
  return closest;
}

std::string joined(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const std::string& s : items) {
    if (!out.empty()) out += separator;
    out += s;
  }
  return out;
}

std::string describeYaml(const Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an undefined value";
  }
}

SourceLocation YamlReader::at(const Node& n, const std::string& path) const {
  const int line = n.Mark().is_null() ? 0 : n.Mark().line + 1;
  return SourceLocation{file_, line, path};
}

void YamlReader::fail(const Node& n, const std::string& path, const std::string& message) const {
  throw ImportError(at(n, path), message);
}

void YamlReader::checkKeys(const Node& map, const std::string& path,
                           const std::vector<std::string>& valid) const {
  std::map<std::string, int> seen;
  for (const auto& item : map) {
    const Node key = item.first;
    if (!key.IsScalar())
      fail(key, path, "a key is " + describeYaml(key) + "; keys are plain names: " + joined(valid));
    const std::string name = key.Scalar();
    const std::string where = path.empty() ? name : path + "." + name;
    if (std::find(valid.begin(), valid.end(), name) == valid.end()) {
      const std::string closest = closestName(name, valid);
      fail(key, where,
           "unknown key '" + name + "'" +
               (closest.empty() ? "" : " (did you mean '" + closest + "'?)") + "; valid keys" +
               (path.empty() ? "" : " of " + path) + ": " + joined(valid));
    }
    const int line = at(key, "").line;
    if (auto [it, fresh] = seen.emplace(name, line); !fresh)
      fail(key, where,
           "key '" + name + "' given twice (first at line " + std::to_string(it->second) +
               "); keep one");
  }
}

const Node& YamlReader::requireMap(const Node& n, const std::string& path, const char* what) const {
  if (!n.IsMap()) fail(n, path, std::string("expected ") + what + ", got " + describeYaml(n));
  return n;
}

const Node& YamlReader::requireList(const Node& n, const std::string& path,
                                    const char* what) const {
  if (!n.IsSequence()) fail(n, path, std::string("expected ") + what + ", got " + describeYaml(n));
  return n;
}

std::string YamlReader::text(const Node& n, const std::string& path) const {
  if (!n.IsScalar()) fail(n, path, "expected a text value, got " + describeYaml(n));
  return n.Scalar();
}

std::string YamlReader::name(const Node& n, const std::string& path) const {
  const std::string s = text(n, path);
  if (s.empty() || std::any_of(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); }))
    fail(n, path,
         "name '" + io::printableName(s) + "' is empty or contains blanks; use a plain name");
  if (const auto problem = io::nameProblem(s))
    fail(n, path,
         "name '" + io::printableName(s) + "' has " + *problem +
             "; names must be UTF-8 text without control characters");
  return s;
}

double YamlReader::number(const Node& n, const std::string& path) const {
  if (!n.IsScalar()) fail(n, path, "expected a number, got " + describeYaml(n));
  const std::string& s = n.Scalar();
  double v = 0.0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data() + (s.size() > 1 && s[0] == '+'), end, v);
  if (ec != std::errc() || ptr != end || s.empty()) fail(n, path, "'" + s + "' is not a number");
  if (!std::isfinite(v)) fail(n, path, "'" + s + "' is not a finite number");
  return v;
}

bool YamlReader::boolean(const Node& n, const std::string& path) const {
  if (n.IsScalar()) {
    std::string s = n.Scalar();
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    if (s == "true") return true;
    if (s == "false") return false;
  }
  fail(n, path, "expected true or false, got " + describeYaml(n));
}

std::vector<double> YamlReader::numbers(const Node& n, const std::string& path, std::size_t count,
                                        const std::string& layout) const {
  if (!n.IsSequence())
    fail(n, path,
         "expected a list of " + std::to_string(count) + " numbers (" + layout + "), got " +
             describeYaml(n));
  if (count != 0 && n.size() != count)
    fail(n, path,
         "expected " + std::to_string(count) + " numbers (" + layout + "), got " +
             std::to_string(n.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(number(n[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<std::string> YamlReader::assignments(const Node& n, const std::string& path) const {
  requireMap(n, path, "a map of parameter: value");
  std::vector<std::string> out;
  for (const auto& item : n) {
    const Node keyNode = item.first, value = item.second;
    const std::string key = text(keyNode, path);
    out.push_back(key + "=" + text(value, path + "." + key));
  }
  return out;
}

Node parseYaml(const std::string& text, const std::string& sourceName) {
  try {
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ImportError(SourceLocation{sourceName, e.mark.is_null() ? 0 : e.mark.line + 1, ""},
                      "YAML nested " + std::to_string(e.depth()) +
                          " levels deep, the parser's limit; a file like this needs a few levels");
  } catch (const YAML::ParserException& e) {
    throw ImportError(SourceLocation{sourceName, e.mark.is_null() ? 0 : e.mark.line + 1, ""},
                      "YAML syntax error: " + e.msg);
  }
}

}  // namespace afford
