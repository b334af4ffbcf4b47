/// @file parameters.hpp
/// Named, typed, range-checked parameters that planners and optimizers declare (OMPL's
/// declareParam), so that the CLI (`--param KEY=VALUE`) and the GUI build their editors from
/// the declarations with no per-planner code.
///
/// Thread safety: a ParameterSet is a value; const access from many threads is safe.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace afford {

/// Text: any string without a line break (signal names, lists of names).
enum class ParameterType { Bool, Int, Double, Choice, Text };
const char* toString(ParameterType type);

using ParameterValue = std::variant<bool, std::int64_t, double, std::string>;

/// Inclusive range of an Int or Double parameter.
struct ParameterRange {
  double minimum = -std::numeric_limits<double>::infinity();
  double maximum = std::numeric_limits<double>::infinity();
};

struct ParameterSpec {
  /// Named builders: `ParameterSpec::real("range", 0.8, {1e-3, 100.0}, "step")` reads better
  /// than the positional aggregate. They do not check; ParameterSet::declare does.
  static ParameterSpec real(std::string name, double defaultValue, ParameterRange range,
                            std::string help);
  static ParameterSpec integer(std::string name, std::int64_t defaultValue, ParameterRange range,
                               std::string help);
  static ParameterSpec boolean(std::string name, bool defaultValue, std::string help);
  static ParameterSpec choice(std::string name, std::string defaultValue,
                              std::vector<std::string> choices, std::string help);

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

/// Binds the fields of a settings struct to declared parameters, so that each default is
/// written once, as the field's initializer in `Settings`: specs() declares them (default from
/// `Settings{}`), read() fills a Settings from a ParameterSet holding those declarations.
///
///   struct Settings { double range = 0.8; Projector projector = Projector::Progressive; };
///   ParameterBindings<Settings> b;
///   b.real(&Settings::range, "range", {1e-3, 100.0}, "step")
///    .choice(&Settings::projector, "projector", {{"progressive", Projector::Progressive},
///                                                {"dichotomy", Projector::Dichotomy}}, "...");
///
/// Preconditions: `Settings` is default-constructible; a choice field's default is one of its
/// values (else specs() throws std::logic_error naming the parameter). Thread safety: a
/// value; const access (specs, read) from many threads is safe.
template <class Settings>
class ParameterBindings {
 public:
  ParameterBindings& real(double Settings::*field, std::string name, ParameterRange range,
                          std::string help) {
    specs_.push_back(
        ParameterSpec::real(std::move(name), Settings{}.*field, range, std::move(help)));
    readers_.push_back([field, n = specs_.back().name](const ParameterSet& ps, Settings& s) {
      s.*field = ps.getDouble(n);
    });
    return *this;
  }

  template <class Integer>
  ParameterBindings& integer(Integer Settings::*field, std::string name, ParameterRange range,
                             std::string help) {
    static_assert(std::is_integral_v<Integer> && !std::is_same_v<Integer, bool>);
    specs_.push_back(ParameterSpec::integer(
        std::move(name), static_cast<std::int64_t>(Settings{}.*field), range, std::move(help)));
    readers_.push_back([field, n = specs_.back().name](const ParameterSet& ps, Settings& s) {
      s.*field = static_cast<Integer>(ps.getInt(n));
    });
    return *this;
  }

  ParameterBindings& boolean(bool Settings::*field, std::string name, std::string help) {
    specs_.push_back(ParameterSpec::boolean(std::move(name), Settings{}.*field, std::move(help)));
    readers_.push_back([field, n = specs_.back().name](const ParameterSet& ps, Settings& s) {
      s.*field = ps.getBool(n);
    });
    return *this;
  }

  /// A Choice whose names map to values of the field's type (an enum, usually).
  template <class Value>
  ParameterBindings& choice(Value Settings::*field, std::string name,
                            std::vector<std::pair<std::string, Value>> values, std::string help) {
    std::vector<std::string> names;
    std::string defaultName;
    const Value defaultValue = Settings{}.*field;
    for (const auto& [text, value] : values) {
      names.push_back(text);
      if (value == defaultValue && defaultName.empty()) defaultName = text;
    }
    if (defaultName.empty())
      throw std::logic_error("parameter '" + name + "': the default is none of its choices");
    specs_.push_back(ParameterSpec::choice(std::move(name), std::move(defaultName),
                                           std::move(names), std::move(help)));
    readers_.push_back([field, values = std::move(values), n = specs_.back().name](
                           const ParameterSet& ps, Settings& s) {
      const std::string& chosen = ps.getChoice(n);
      for (const auto& [text, value] : values)
        if (text == chosen) s.*field = value;
    });
    return *this;
  }

  const std::vector<ParameterSpec>& specs() const { return specs_; }

  /// The settings with every bound field read from `ps`. Throws std::invalid_argument when
  /// `ps` lacks a bound parameter.
  Settings read(const ParameterSet& ps) const {
    Settings s{};
    for (const auto& r : readers_) r(ps, s);
    return s;
  }

 private:
  std::vector<ParameterSpec> specs_;
  std::vector<std::function<void(const ParameterSet&, Settings&)>> readers_;
};

}  // namespace afford
