#include "afford/planning/parameters.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace afford {

const char* toString(ParameterType type) {
  switch (type) {
    case ParameterType::Bool:
      return "bool";
    case ParameterType::Int:
      return "int";
    case ParameterType::Double:
      return "double";
    case ParameterType::Choice:
      return "choice";
    case ParameterType::Text:
      return "text";
  }
  return "?";
}

std::string formatParameterValue(const ParameterValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return v;
        } else {
          // Shortest text that reads back to the same value.
          char buf[64];
          const auto r = std::to_chars(buf, buf + sizeof(buf), v);
          return std::string(buf, r.ptr);
        }
      },
      value);
}

namespace {

std::string rangeText(const ParameterSpec& s) {
  std::ostringstream os;
  if (s.type == ParameterType::Choice) {
    os << "one of";
    for (const auto& c : s.choices) os << " " << c;
  } else if (s.type == ParameterType::Bool) {
    os << "true or false";
  } else if (s.type == ParameterType::Text) {
    os << "on one line";
  } else {
    os << "in [" << s.minimum << ", " << s.maximum << "]";
  }
  return os.str();
}

// The value converted to the spec's type, or throws.
ParameterValue checked(const ParameterSpec& s, const ParameterValue& v) {
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("parameter '" + s.name + "' = " + formatParameterValue(v) + ": " +
                                 why + " (expected " + toString(s.type) + " " + rangeText(s) + ")");
  };
  switch (s.type) {
    case ParameterType::Bool:
      if (!std::holds_alternative<bool>(v)) throw bad("not a boolean");
      return v;
    case ParameterType::Int: {
      if (!std::holds_alternative<std::int64_t>(v)) throw bad("not an integer");
      const double x = static_cast<double>(std::get<std::int64_t>(v));
      if (x < s.minimum || x > s.maximum) throw bad("out of range");
      return v;
    }
    case ParameterType::Double: {
      double x;
      if (std::holds_alternative<double>(v))
        x = std::get<double>(v);
      else if (std::holds_alternative<std::int64_t>(v))
        x = static_cast<double>(std::get<std::int64_t>(v));
      else
        throw bad("not a number");
      if (std::isnan(x)) throw bad("NaN");
      if (x < s.minimum || x > s.maximum) throw bad("out of range");
      return x;
    }
    case ParameterType::Choice: {
      if (!std::holds_alternative<std::string>(v)) throw bad("not a name");
      for (const auto& c : s.choices)
        if (c == std::get<std::string>(v)) return v;
      throw bad("not an allowed choice");
    }
    case ParameterType::Text: {
      if (!std::holds_alternative<std::string>(v)) throw bad("not a text");
      if (std::get<std::string>(v).find_first_of("\r\n") != std::string::npos)
        throw bad("holds a line break");
      return v;
    }
  }
  throw bad("unknown type");
}

}  // namespace

ParameterSpec ParameterSpec::real(std::string name, double defaultValue, ParameterRange range,
                                  std::string help) {
  return {std::move(name), ParameterType::Double, defaultValue, range.minimum, range.maximum, {},
          std::move(help)};
}

ParameterSpec ParameterSpec::integer(std::string name, std::int64_t defaultValue,
                                     ParameterRange range, std::string help) {
  return {std::move(name), ParameterType::Int, defaultValue, range.minimum, range.maximum, {},
          std::move(help)};
}

ParameterSpec ParameterSpec::boolean(std::string name, bool defaultValue, std::string help) {
  ParameterSpec s;
  s.name = std::move(name);
  s.type = ParameterType::Bool;
  s.defaultValue = defaultValue;
  s.help = std::move(help);
  return s;
}

ParameterSpec ParameterSpec::choice(std::string name, std::string defaultValue,
                                    std::vector<std::string> choices, std::string help) {
  ParameterSpec s;
  s.name = std::move(name);
  s.type = ParameterType::Choice;
  s.defaultValue = std::move(defaultValue);
  s.choices = std::move(choices);
  s.help = std::move(help);
  return s;
}

void ParameterSet::declare(ParameterSpec spec) {
  if (spec.name.empty()) throw std::invalid_argument("a parameter needs a name");
  if (values_.count(spec.name))
    throw std::invalid_argument("parameter '" + spec.name + "' is declared twice");
  if (spec.type == ParameterType::Choice && spec.choices.empty())
    throw std::invalid_argument("choice parameter '" + spec.name + "' has no choices");
  if (spec.minimum > spec.maximum)
    throw std::invalid_argument("parameter '" + spec.name + "' has an empty range");
  ParameterValue v = checked(spec, spec.defaultValue);
  spec.defaultValue = v;
  values_[spec.name] = v;
  specs_.push_back(std::move(spec));
}

bool ParameterSet::has(const std::string& name) const {
  return values_.count(name) > 0;
}

const ParameterSpec& ParameterSet::spec(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return s;
  std::string known;
  for (const auto& s : specs_) known += (known.empty() ? "" : ", ") + s.name;
  throw std::invalid_argument("no parameter named '" + name +
                              "' (declared: " + (known.empty() ? "none" : known) + ")");
}

void ParameterSet::set(const std::string& name, const ParameterValue& value) {
  values_[spec(name).name] = checked(spec(name), value);
}

void ParameterSet::setFromString(const std::string& name, const std::string& text) {
  const ParameterSpec& s = spec(name);
  auto bad = [&](const char* what) {
    return std::invalid_argument("parameter '" + name + "' = '" + text + "': not " + what +
                                 " (expected " + toString(s.type) + " " + rangeText(s) + ")");
  };
  switch (s.type) {
    case ParameterType::Bool:
      if (text == "true" || text == "1" || text == "yes" || text == "on") return set(name, true);
      if (text == "false" || text == "0" || text == "no" || text == "off") return set(name, false);
      throw bad("a boolean");
    case ParameterType::Int: {
      std::size_t used = 0;
      long long x = 0;
      try {
        x = std::stoll(text, &used);
      } catch (const std::exception&) {
        throw bad("an integer");
      }
      if (used != text.size()) throw bad("an integer");
      return set(name, static_cast<std::int64_t>(x));
    }
    case ParameterType::Double: {
      std::size_t used = 0;
      double x = 0;
      try {
        x = std::stod(text, &used);
      } catch (const std::exception&) {
        throw bad("a number");
      }
      if (used != text.size()) throw bad("a number");
      return set(name, x);
    }
    case ParameterType::Choice:
    case ParameterType::Text:
      return set(name, text);
  }
}

void ParameterSet::setFromAssignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("parameter assignment '" + assignment + "': expected KEY=VALUE");
  setFromString(assignment.substr(0, eq), assignment.substr(eq + 1));
}

const ParameterValue& ParameterSet::get(const std::string& name) const {
  return values_.at(spec(name).name);
}

bool ParameterSet::getBool(const std::string& name) const {
  return std::get<bool>(get(name));
}
std::int64_t ParameterSet::getInt(const std::string& name) const {
  return std::get<std::int64_t>(get(name));
}
double ParameterSet::getDouble(const std::string& name) const {
  return std::get<double>(get(name));
}
const std::string& ParameterSet::getChoice(const std::string& name) const {
  return std::get<std::string>(get(name));
}

std::map<std::string, ParameterValue> ParameterSet::values() const {
  return values_;
}

}  // namespace afford
