/// @file robot_trajectory.hpp
/// From a cell's composite trajectory to the part one robot's controller executes
/// (post_processor.hpp): the robot's own joints in controller order — the joints on the chain
/// from its base to its grippers (finger joints beside the gripper frame are the gripper's,
/// driven by its I/O, not axes) — with the velocity and acceleration limits the run used, and
/// every gripper event of the cell with the robot's role in it.
///
/// Thread safety: reentrant (pure functions of their arguments).
#pragma once

#include <string>
#include <vector>

#include "afford/model/model.hpp"
#include "afford/planning/post_processor.hpp"
#include "afford/planning/time_parametrization.hpp"
#include "afford/planning/trajectory_export.hpp"

namespace afford {

/// The robot prefixes of the model (parts of kind Robot), in model order.
std::vector<std::string> robotNames(const Model& model);

/// The joints `robot` exports, in controller order (base to tool): every joint of the part
/// with a configuration (mimic joints excluded) that supports one of its grippers' links; all
/// of them when the robot has no gripper. Throws std::invalid_argument when `robot` is not a
/// robot of the model (the message lists the robots).
std::vector<JointIndex> programJointsOf(const Model& model, const std::string& robot);

/// The RobotTrajectory of `robot` from the samples of a run solved on `model` (times,
/// configurations of size nq, velocities of size nv, the cell's gripper events by name).
/// Limits are effectiveLimits(model, timing): pass the options the run was timed with.
/// Sync points are the events where a robot's gripper acts on an object another robot holds
/// just before or just after the event's stop (the gripper events that follow each other
/// without motion); they are named sync1, sync2, … in time order. Throws std::invalid_argument for
/// an unknown robot (listing the robots), a robot joint that is planar or floating, samples of the
/// wrong size, or an event naming an unknown gripper.
RobotTrajectory robotTrajectoryOf(const Model& model, const std::string& robot,
                                  const std::vector<double>& times,
                                  const std::vector<Vector>& configurations,
                                  const std::vector<Vector>& velocities,
                                  const std::vector<TrajectoryEventExport>& events,
                                  const ProgramHeader& header,
                                  const TimeParametrizationOptions& timing = {});

}  // namespace afford
