/// @file finger_joints.hpp
/// The finger joints of a gripper, with their open and closed values, as a robot's URDF and
/// SRDF state them when the SRDF gives no Afford `<finger>` element: HPP's `<gripper>` names
/// only a frame, MoveIt's `<end_effector>` names the hand's group, and `<group_state>`s name
/// its open and closed configurations.
///
/// Thread safety: reentrant (pure functions of their arguments).
#pragma once

#include <string>
#include <vector>

#include "afford/model/description.hpp"

namespace afford {

/// The finger joints of a gripper on `link` of `robot`, derived as follows.
///  1. The hand body: from `link` up through fixed joints to the first link whose parent
///     joint moves (a tool frame beside the fingers belongs to the hand that carries them).
///  2. Candidates: the revolute and prismatic joints below the hand body, mimic joints
///     excepted (they follow their master).
///  3. When an SRDF `end_effector` group (links, joints, chains, subgroups) holds `link`, or
///     the end effector's parent link is fixed to `link` (up to the hand body), and the group
///     shares candidates, only those shared candidates are kept.
///  4. Values: from a `group_state` whose name contains "open" (resp. "clos"), any case, that
///     gives the joint one value; else from the joint's limits: `closed` is the limit nearer
///     zero and `open` the other (prismatic fingers at 0 touch, revolute fingers at 0 are
///     straight), which is a guess to check in the studio's inspector.
/// Empty when `link` is not a link of `robot`, is its root link, or has no candidates.
std::vector<FingerJoint> fingerJointsOf(const RobotDescription& robot,
                                        const SemanticDescription& semantics,
                                        const std::string& link);

/// Throws std::invalid_argument starting with `who` when `finger` names no revolute or
/// prismatic joint of `robot` (a mimic joint is refused: it follows its master; the message
/// lists the joints that can be fingers), or an open or closed value outside its limits.
void checkFingerJoint(const RobotDescription& robot, const FingerJoint& finger,
                      const std::string& who);

/// Sets the fingers of every gripper of `semantics` that has none to fingerJointsOf its link.
void completeFingerJoints(const RobotDescription& robot, SemanticDescription& semantics);

}  // namespace afford
