/// @file srdf_writer.hpp
/// SRDF output with HPP's manipulation annotations: the inverse of parseSrdfString
/// (srdf.hpp), so that `parse(write(s))` gives `s` back field by field (warnings and
/// sourcePath excepted; numbers are written in their shortest form that reads back exactly,
/// quaternions are normalized by the parser as they already are).
///
/// Written, in this order under `<robot name>`: `<group>` (children `<link>`, `<joint>`,
/// `<chain>`, `<group>`), `<group_state>` (`<joint name value>`), `<end_effector name
/// parent_link group [parent_group]>`, `<disable_collisions link1 link2 [reason]>`, then
/// `<gripper name clearance>` (`<position>`, `<link>`, `<disable_collision link>`, `<finger
/// joint open closed>`), `<handle name clearance>` (`<position>`, `<link>`, `<mask>`,
/// `<mask_complement>` when set, `<approaching_direction>` when not the default +x) and
/// `<contact name>` (`<link>`, `<point>`, `<shape>`). Positions use the text form
/// `x y z qw qx qy qz` (quaternion w first), which every HPP version reads.
///
/// Thread safety: reentrant.
#pragma once

#include <string>

#include "afford/model/description.hpp"

namespace afford {

/// The SRDF document of `semantics`.
std::string writeSrdf(const SemanticDescription& semantics);

/// The SRDF text `srdf` (named `srdfName` in messages) with its `<gripper>`, `<handle>` and
/// `<contact>` elements replaced by `annotations`: every other element (comments, groups,
/// virtual joints, end effectors and every other tag) is kept as written, so exporting an
/// annotated part loses nothing of the integrator's file. For an empty `srdf` the document
/// holds only the annotations, under the name of the `<robot>` of the URDF text `urdf` (named
/// `urdfName`). Throws ImportError for malformed XML.
std::string writeAnnotatedSrdf(const std::string& srdf, const std::string& srdfName,
                               const std::string& urdf, const std::string& urdfName,
                               const PartAnnotations& annotations);

}  // namespace afford
