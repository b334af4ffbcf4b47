#include "scene_checks.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "afford/constraints/balance.hpp"
#include "afford/graph/rule_pattern.hpp"
#include "afford/graph/state_rules.hpp"
#include "afford/io/input_limits.hpp"
#include "afford/io/package_resolver.hpp"
#include "afford/io/srdf.hpp"
#include "afford/io/urdf.hpp"
#include "afford/io/value_check.hpp"
#include "afford/io/yaml_reader.hpp"
#include "afford/model/finger_joints.hpp"

namespace afford::detail {
namespace {

std::string unknownJoint(const std::string& joint, const CellDescription& cell,
                         const Model& model) {
  const std::string prefix = joint.substr(0, joint.find('/'));
  std::vector<std::string> parts, joints;
  for (const CellPart& p : cell.parts) parts.push_back(p.prefix);
  if (joint.find('/') == std::string::npos ||
      std::find(parts.begin(), parts.end(), prefix) == parts.end())
    return "'" + joint + "' is neither a part nor a prefixed joint (parts: " + joined(parts) +
           "; joints are named part/joint)";
  for (const Joint& j : model.joints)
    if (j.name.rfind(prefix + "/", 0) == 0 && j.nq > 0) joints.push_back(j.name);
  return "no joint '" + joint + "' in the model (movable joints of '" + prefix +
         "': " + (joints.empty() ? std::string("none") : joined(joints)) + ")";
}

/// Grippers and handles of the grasps, and locked joints with their values (within
/// limits), checked with the lines they are written at.
void checkTaskNames(const Model& model, const CellDescription& cell,
                    const std::vector<NamedEntry>& grasps, const std::vector<NamedEntry>& locks) {
  const auto closest = [](const std::string& name, const auto& list) {
    std::string best;
    std::size_t distance = 4;
    std::string all;
    for (const auto& a : list) {
      all += (all.empty() ? "" : ", ") + a.name;
      if (const std::size_t d = editDistance(name, a.name); d < distance)
        distance = d, best = a.name;
    }
    return (best.empty() ? std::string() : " (did you mean '" + best + "'?)") + "; the cell has " +
           (all.empty() ? std::string("none") : all);
  };
  for (const NamedEntry& e : grasps) {
    if (e.kind == NamedEntry::Kind::Gripper &&
        std::none_of(model.grippers.begin(), model.grippers.end(),
                     [&](const auto& g) { return g.name == e.name; }))
      throw ImportError(e.where, "no gripper '" + e.name + "'" + closest(e.name, model.grippers));
    if (e.kind == NamedEntry::Kind::Handle &&
        std::none_of(model.handles.begin(), model.handles.end(),
                     [&](const auto& h) { return h.name == e.name; }))
      throw ImportError(e.where, "no handle '" + e.name + "'" + closest(e.name, model.handles));
  }
  for (const NamedEntry& e : locks) {
    const auto joint = model.findJoint(e.name);
    if (!joint) throw ImportError(e.where, unknownJoint(e.name, cell, model));
    try {
      checkWithinLimits(model, *joint, e.values, "locked joint '" + e.name + "'");
    } catch (const std::invalid_argument& error) {
      throw ImportError(e.where, error.what());
    }
  }
}

}  // namespace

void checkSceneAgainstModel(
    SceneFile& scene, const std::string& file, const ImportOptions& importOptions,
    const std::vector<ValueEntry>& initial, const std::vector<ValueEntry>& goal,
    const std::vector<ValueEntry>& goalConfiguration, const std::vector<NamedEntry>& grasps,
    const std::vector<NamedEntry>& locks, const std::vector<SourceLocation>& balanceAt,
    const std::vector<JointLimitEntry>& limitsAt, const CollisionPlaces& collisionAt) {
  // Without values and overrides: they are checked here, with lines.
  CellDescription bare = scene.cell;
  bare.initialJointValues.clear();
  bare.goalJointValues.clear();
  bare.task.jointLimits.clear();
  Cell cell;
  try {
    cell = buildCell(bare, importOptions);
  } catch (const std::invalid_argument& e) {
    throw ImportError(SourceLocation{file, 0, ""},
                      std::string("the cell does not build: ") + e.what());
  }
  Model model = *cell.model;
  const std::vector<JointLimitOverride>& overrides = scene.cell.task.jointLimits;
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    if (!model.findJoint(overrides[i].joint))
      throw ImportError(limitsAt[i].where, unknownJoint(overrides[i].joint, scene.cell, model));
    try {
      applyJointLimits(model, {overrides[i]});
    } catch (const std::invalid_argument& error) {
      throw ImportError(limitsAt[i].where, error.what());
    }
  }
  const auto overridden = [&](const std::string& joint) {
    return std::any_of(overrides.begin(), overrides.end(), [&](const JointLimitOverride& o) {
      return o.joint == joint && !o.lower.empty();
    });
  };
  Vector q = cell.initialConfiguration;
  for (const auto* list : {&initial, &goal, &goalConfiguration})
    for (const ValueEntry& e : *list) {
      const auto joint = model.findJoint(e.joint);
      if (!joint) throw ImportError(e.where, unknownJoint(e.joint, scene.cell, model));
      try {
        setJointConfiguration(model, *joint, e.values, q);
        if (overridden(e.joint))
          checkWithinLimits(model, *joint, e.values,
                            "'" + e.joint + "' (limits overridden by joint_limits)");
      } catch (const std::invalid_argument& error) {
        throw ImportError(e.where, error.what());
      }
    }
  checkTaskNames(model, scene.cell, grasps, locks);
  checkCollisionEntries(model, scene.cell.task, collisionAt);
  for (std::size_t i = 0; i < scene.cell.task.balance.size(); ++i) {
    try {
      balanceConstraints(model, scene.cell.task.balance[i], q);
    } catch (const std::invalid_argument& error) {
      throw ImportError(balanceAt[i], error.what());
    }
  }
  for (std::size_t i = 0; i < scene.cell.graphRules.size(); ++i) {
    const GraphRule& rule = scene.cell.graphRules[i];
    const auto matchesAny = [](const std::string& pattern, const auto& annotations) {
      const RulePattern re(pattern);
      return std::any_of(annotations.begin(), annotations.end(),
                         [&](const auto& a) { return re.fullMatch(a.name); });
    };
    if (!matchesAny(rule.grippers, model.grippers) || !matchesAny(rule.handles, model.handles))
      scene.warnings.push_back(ImportError::format(
          SourceLocation{file, 0, "rules[" + std::to_string(i) + "]"},
          "the rule matches no " +
              std::string(matchesAny(rule.grippers, model.grippers) ? "handle" : "gripper") +
              " of the cell (names are prefixed, e.g. 'arm/gripper'), so it has no effect"));
  }
  scene.warnings.insert(scene.warnings.end(), model.warnings.begin(), model.warnings.end());
}

}  // namespace afford::detail
