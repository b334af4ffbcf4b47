/// @file finger_motion.hpp
/// The finger joints' motion at gripper events (private to core/src/planning): the planner's
/// path keeps every finger open (planningLocks); the time parametrization sets them closed
/// while their gripper holds and moves them during each event's dwell on a quintic
/// (minimum-jerk) profile, so that the exported trajectory drives the fingers instead of
/// letting them drift.
#pragma once

#include <vector>

#include "afford/model/model.hpp"
#include "afford/planning/time_parametrization.hpp"

namespace afford::detail {

/// The shortest time in which gripper `gripper`'s fingers go between open and closed on the
/// quintic profile within `vmax` and `amax` (per velocity coordinate; limits that are not
/// positive and finite do not bound). 0 for a gripper without fingers.
double fingerMotionDuration(const Model& model, int gripper, const Vector& vmax,
                            const Vector& amax);

/// Sets every gripper's finger coordinates in `trajectory`: closed at samples where
/// `held[k][g] >= 0` (the gripper holds), open elsewhere (empty `held[k]`: the sample is left
/// as it is), with zero velocity; then inserts `samplesPerMotion - 1` samples (the last event
/// of a stop) or `samplesPerMotion` (the others) inside the dwell of each event whose gripper
/// has fingers (event m starts at sample eventSample[m], the last sample before the
/// dwell), in which only the acting gripper's fingers move. Events at one stop move one after
/// the other, in their order. Updates times, configurations, velocities, parameters,
/// segments, transitions and stops. Preconditions: held.size() == trajectory.size(),
/// eventSample.size() == trajectory.events.size(), samplesPerMotion >= 1.
void driveFingers(const Model& model, const std::vector<std::vector<int>>& held,
                  const std::vector<std::size_t>& eventSample, int samplesPerMotion,
                  Trajectory& trajectory);

}  // namespace afford::detail
