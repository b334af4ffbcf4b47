/// @file parameters.hpp
/// Named, typed, range-checked parameters that planners and optimizers declare (OMPL's
/// declareParam), so that the CLI (`--param KEY=VALUE`) and the GUI build their editors from
/// the declarations with no per-planner code.
///
/// Thread safety: a ParameterSet is a value; const access from many threads is safe.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace afford {

/// Text: any string without a line break (signal names, lists of names).
enum class ParameterType { Bool, Int, Double, Choice, Text };
const char* toString(ParameterType type);

using ParameterValue = std::variant<bool, std::int64_t, double, std::string>;

struct ParameterSpec {
  std::string name;
  ParameterType type = ParameterType::Double;
  ParameterValue defaultValue = 0.0;
  /// Inclusive range for Int and Double.
  double minimum = -std::numeric_limits<double>::infinity();
  double maximum = std::numeric_limits<double>::infinity();
  /// Allowed values for Choice.
  std::vector<std::string> choices;
  std::string help;
};

/// "true", "3", "0.25", "rrt": the value as the CLI and the project file write it.
std::string formatParameterValue(const ParameterValue& value);

class ParameterSet {
 public:
  /// Throws std::invalid_argument for a duplicate name, a default of the wrong type or out of
  /// range, or a Choice without choices.
  void declare(ParameterSpec spec);
  const std::vector<ParameterSpec>& specs() const { return specs_; }
  bool has(const std::string& name) const;
  /// Throws std::invalid_argument listing the declared names when `name` is not one.
  const ParameterSpec& spec(const std::string& name) const;

  /// Sets a value after checking type and range (an Int is accepted for a Double). Throws
  /// std::invalid_argument naming the parameter, the value and the allowed range or choices.
  void set(const std::string& name, const ParameterValue& value);
  /// Parses `text` in the parameter's type, then set().
  void setFromString(const std::string& name, const std::string& text);
  /// Parses "KEY=VALUE".
  void setFromAssignment(const std::string& assignment);

  const ParameterValue& get(const std::string& name) const;
  bool getBool(const std::string& name) const;
  std::int64_t getInt(const std::string& name) const;
  double getDouble(const std::string& name) const;
  const std::string& getChoice(const std::string& name) const;
  const std::string& getText(const std::string& name) const { return getChoice(name); }
  /// Current values by name.
  std::map<std::string, ParameterValue> values() const;

 private:
  std::vector<ParameterSpec> specs_;
  std::map<std::string, ParameterValue> values_;
};

}  // namespace afford
