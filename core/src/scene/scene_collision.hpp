// The scene file's collision and preplacement keys of the task (`margins`,
// `disabled_collisions`, `preplacement`): read with the place of each entry, then checked
// against the built model with that place, as scene_checks does for the other task keys.
#pragma once

#include <vector>

#include "afford/cell/cell.hpp"
#include "afford/io/yaml_reader.hpp"

namespace afford::detail {

/// Where each statement of the three keys is written, in TaskModel order (margin overrides
/// only: pair-type margins are checked as they are read).
struct CollisionPlaces {
  std::vector<SourceLocation> marginOverrides, disabledPairs, preplacementDistances;
};

/// `margins`: a list of {pair_type: robot-object, margin: m} and {bodies: name | [name, name],
/// margin: m}. Fills task.pairTypeMargins and task.marginOverrides.
void readMargins(const YamlReader& reader, const YAML::Node& n, TaskModel& task,
                 CollisionPlaces& places);
/// `disabled_collisions`: a list of [link, link].
void readDisabledPairs(const YamlReader& reader, const YAML::Node& n, TaskModel& task,
                       CollisionPlaces& places);
/// `preplacement`: a list of {object: prefix, contact: prefix/contact, distance: d}.
void readPreplacementDistances(const YamlReader& reader, const YAML::Node& n, TaskModel& task,
                               CollisionPlaces& places);

/// Checks the names of the statements against `model` (the same checks buildProblem makes),
/// throwing ImportError at the statement's place.
void checkCollisionEntries(const Model& model, const TaskModel& task,
                           const CollisionPlaces& places);

}  // namespace afford::detail
