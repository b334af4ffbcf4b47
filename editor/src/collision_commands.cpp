// The task's collision statements and preplacement distances as commands: pair-type margins,
// margins per part, link or pair of them, disabled pairs and preplacement distances
// (TaskModel::pairTypeMargins, marginOverrides, disabledPairs, preplacementDistances).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "afford/editor/commands.hpp"
#include "afford/graph/factory.hpp"
#include "cell_access.hpp"

namespace afford::editor {

using nlohmann::json;

namespace {

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string text(const json& v, const char* what) {
  if (!v.is_string())
    throw std::invalid_argument(std::string("command log: '") + what + "' is not a string");
  return v.get<std::string>();
}

bool sameBodies(const MarginOverride& m, const std::string& first, const std::string& second) {
  return (m.first == first && m.second == second) ||
         (!second.empty() && m.first == second && m.second == first);
}

bool samePair(const DisabledPair& d, const DisabledPair& e) {
  return (d.link1 == e.link1 && d.link2 == e.link2) || (d.link1 == e.link2 && d.link2 == e.link1);
}

/// An edit of the task alone.
class TaskEdit : public SliceCommand {
 protected:
  std::vector<Change> changes() const override { return {{ChangeKind::Task, ""}}; }
};

class SetPairTypeMargin : public TaskEdit {
 public:
  SetPairTypeMargin(PairType type, double margin) : type_(type), margin_(margin) {}
  std::string type() const override { return "set-type-margin"; }
  json parameters() const override { return {{"pairType", toString(type_)}, {"margin", margin_}}; }
  std::string description() const override {
    return std::string("set the ") + toString(type_) + " margin";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    if (!(margin_ >= 0.0) || !std::isfinite(margin_))
      throw std::invalid_argument(std::string("set-type-margin ") + toString(type_) + ": margin " +
                                  number(margin_) + " (must be finite and >= 0, metres)");
    Slice s = capture(state);
    s.task.pairTypeMargins.of(type_) = margin_;
    return s;
  }

 private:
  PairType type_;
  double margin_;
};

class SetMarginOverride : public TaskEdit {
 public:
  explicit SetMarginOverride(MarginOverride statement) : statement_(std::move(statement)) {}
  std::string type() const override { return "set-margin"; }
  json parameters() const override {
    return {
        {"first", statement_.first}, {"second", statement_.second}, {"margin", statement_.margin}};
  }
  std::string description() const override {
    return "set the margin of '" + statement_.first +
           (statement_.second.empty() ? "" : "' / '" + statement_.second) + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    checkMarginOverrides(*buildCell(state.cell, importOptions()).model, {statement_}, "set-margin");
    Slice s = capture(state);
    auto& list = s.task.marginOverrides;
    const auto same = [&](const MarginOverride& m) {
      return sameBodies(m, statement_.first, statement_.second);
    };
    if (auto it = std::find_if(list.begin(), list.end(), same); it != list.end())
      *it = statement_;
    else
      list.push_back(statement_);
    return s;
  }

 private:
  MarginOverride statement_;
};

class RemoveMarginOverride : public TaskEdit {
 public:
  RemoveMarginOverride(std::string first, std::string second)
      : first_(std::move(first)), second_(std::move(second)) {}
  std::string type() const override { return "remove-margin"; }
  json parameters() const override { return {{"first", first_}, {"second", second_}}; }
  std::string description() const override {
    return "remove the margin of '" + first_ + (second_.empty() ? "" : "' / '" + second_) + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    Slice s = capture(state);
    if (!std::erase_if(s.task.marginOverrides,
                       [&](const MarginOverride& m) { return sameBodies(m, first_, second_); }))
      throw std::invalid_argument("remove-margin: no margin is stated for '" + first_ +
                                  (second_.empty() ? "" : "' / '" + second_) +
                                  "' (afford info lists the statements)");
    return s;
  }

 private:
  std::string first_, second_;
};

class DisableCollisionPair : public TaskEdit {
 public:
  explicit DisableCollisionPair(DisabledPair pair) : pair_(std::move(pair)) {}
  std::string type() const override { return "disable-collision"; }
  json parameters() const override { return {{"link1", pair_.link1}, {"link2", pair_.link2}}; }
  std::string description() const override {
    return "disable collisions of '" + pair_.link1 + "' / '" + pair_.link2 + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    Slice s = capture(state);
    s.task.disabledPairs.push_back(pair_);
    // Refuses unknown links, the same link twice and a pair already disabled.
    checkDisabledPairs(*buildCell(state.cell, importOptions()).model, s.task.disabledPairs,
                       "disable-collision");
    return s;
  }

 private:
  DisabledPair pair_;
};

class EnableCollisionPair : public TaskEdit {
 public:
  explicit EnableCollisionPair(DisabledPair pair) : pair_(std::move(pair)) {}
  std::string type() const override { return "enable-collision"; }
  json parameters() const override { return {{"link1", pair_.link1}, {"link2", pair_.link2}}; }
  std::string description() const override {
    return "check collisions of '" + pair_.link1 + "' / '" + pair_.link2 + "' again";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    Slice s = capture(state);
    if (!std::erase_if(s.task.disabledPairs,
                       [&](const DisabledPair& d) { return samePair(d, pair_); }))
      throw std::invalid_argument("enable-collision: the task does not disable '" + pair_.link1 +
                                  "' / '" + pair_.link2 +
                                  "' (pairs a part's SRDF disables are edited in its SRDF)");
    return s;
  }

 private:
  DisabledPair pair_;
};

class SetPreplacementDistance : public TaskEdit {
 public:
  explicit SetPreplacementDistance(PreplacementDistance statement)
      : statement_(std::move(statement)) {}
  std::string type() const override { return "set-preplacement"; }
  json parameters() const override {
    return {{"object", statement_.object},
            {"contact", statement_.contact},
            {"distance", statement_.distance}};
  }
  std::string description() const override {
    return "set the preplacement distance of '" +
           (statement_.contact.empty() ? statement_.object : statement_.contact) + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    checkPreplacementDistances(*buildCell(state.cell, importOptions()).model, {statement_});
    Slice s = capture(state);
    auto& list = s.task.preplacementDistances;
    const auto same = [&](const PreplacementDistance& p) {
      return p.object == statement_.object && p.contact == statement_.contact;
    };
    if (auto it = std::find_if(list.begin(), list.end(), same); it != list.end())
      *it = statement_;
    else
      list.push_back(statement_);
    return s;
  }

 private:
  PreplacementDistance statement_;
};

class RemovePreplacementDistance : public TaskEdit {
 public:
  RemovePreplacementDistance(std::string object, std::string contact)
      : object_(std::move(object)), contact_(std::move(contact)) {}
  std::string type() const override { return "remove-preplacement"; }
  json parameters() const override { return {{"object", object_}, {"contact", contact_}}; }
  std::string description() const override {
    return "remove the preplacement distance of '" + (contact_.empty() ? object_ : contact_) + "'";
  }

 protected:
  Slice compute(const ProjectState& state) const override {
    Slice s = capture(state);
    if (!std::erase_if(s.task.preplacementDistances, [&](const PreplacementDistance& p) {
          return p.object == object_ && p.contact == contact_;
        }))
      throw std::invalid_argument("remove-preplacement: no distance is stated for '" + object_ +
                                  (contact_.empty() ? "" : "', contact '" + contact_) + "'");
    return s;
  }

 private:
  std::string object_, contact_;
};

}  // namespace

CommandPtr setPairTypeMargin(PairType type, double margin) {
  return std::make_unique<SetPairTypeMargin>(type, margin);
}
CommandPtr setMarginOverride(MarginOverride statement) {
  return std::make_unique<SetMarginOverride>(std::move(statement));
}
CommandPtr removeMarginOverride(std::string first, std::string second) {
  return std::make_unique<RemoveMarginOverride>(std::move(first), std::move(second));
}
CommandPtr disableCollisionPair(DisabledPair pair) {
  return std::make_unique<DisableCollisionPair>(std::move(pair));
}
CommandPtr enableCollisionPair(DisabledPair pair) {
  return std::make_unique<EnableCollisionPair>(std::move(pair));
}
CommandPtr setPreplacementDistance(PreplacementDistance statement) {
  return std::make_unique<SetPreplacementDistance>(std::move(statement));
}
CommandPtr removePreplacementDistance(std::string object, std::string contact) {
  return std::make_unique<RemovePreplacementDistance>(std::move(object), std::move(contact));
}

CommandPtr collisionCommandFromJson(const std::string& type, const json& p) {
  const auto field = [&](const char* name) { return text(parameter(p, name), name); };
  const auto real = [&](const char* name) {
    const json& v = parameter(p, name);
    if (!v.is_number())
      throw std::invalid_argument(std::string("command log: '") + name + "' is not a number");
    return v.get<double>();
  };
  if (type == "set-type-margin")
    return setPairTypeMargin(pairTypeFromString(field("pairType")), real("margin"));
  if (type == "set-margin")
    return setMarginOverride({field("first"), field("second"), real("margin")});
  if (type == "remove-margin") return removeMarginOverride(field("first"), field("second"));
  if (type == "disable-collision") return disableCollisionPair({field("link1"), field("link2")});
  if (type == "enable-collision") return enableCollisionPair({field("link1"), field("link2")});
  if (type == "set-preplacement")
    return setPreplacementDistance({field("object"), field("contact"), real("distance")});
  if (type == "remove-preplacement")
    return removePreplacementDistance(field("object"), field("contact"));
  return nullptr;
}

}  // namespace afford::editor
