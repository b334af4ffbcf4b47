// What `afford info` shows of the task's collision statements and preplacement distances.
#pragma once

#include <nlohmann/json.hpp>

#include "afford/cell/cell.hpp"
#include "afford/planning/planner.hpp"

namespace afford::cli {

/// The pair-type margins, each margin statement with the number of active geometry pairs it
/// decides, the disabled pairs with the filter that keeps each off, every geometry pair
/// counted by filter verdict, and the preplacement distances.
nlohmann::json collisionJson(const TaskModel& task, const Problem& problem);
/// The same as text lines, indented under "collision:".
void printCollision(const nlohmann::json& collision);

}  // namespace afford::cli
