/// @file geometry.hpp
/// Annotation helpers that look at a link's collision geometry: a contact surface from a
/// picked face, and handle proposals for primitive shapes and simple meshes. They compute
/// values; the user accepts them through addContact / addHandle.
///
/// Thread safety: reentrant.
#pragma once

#include "afford/cell/cell.hpp"

namespace afford::editor {

struct FaceContactOptions {
  /// Neighbouring triangles join when their normals differ by less than this angle and
  /// their vertices are within `planeTolerance` of the picked triangle's plane.
  double normalToleranceRadians = 1e-3;
  double planeTolerance = 1e-6;  ///< metres, relative to the mesh size (times its extent)
  /// Vertices closer than this (times the mesh extent) are one vertex: meshes from STL files
  /// repeat vertices per triangle.
  double weldTolerance = 1e-9;
};

/// A contact surface from a face of a link's collision geometry `geometry` (index among the
/// link's <collision> elements): for a mesh, `face` is a triangle; every triangle connected
/// to it through shared edges with the same plane joins, and the contact is the convex hull
/// of their vertices, counter-clockwise seen from outside (normal out of the body). For a
/// Box, `face` is 0..5 for +x, -x, +y, -y, +z, -z; for a Cylinder, 0 is the +z cap and 1 the
/// -z cap (as an inscribed 32-gon). Points in the link frame.
/// Throws std::invalid_argument naming the link, geometry or face when out of range, for a
/// sphere (no flat face), or for a degenerate triangle.
ContactAnnotation contactFromFace(const CellPart& part, const std::string& link, int geometry,
                                  int face, const std::string& name,
                                  const FaceContactOptions& options = FaceContactOptions());

/// Area and unit normal of a convex contact polygon (the first polygon of `contact`).
double polygonArea(const ContactAnnotation& contact, Vector3* normal = nullptr);

struct HandleSuggestionOptions {
  double maxOpening = 0.1;  ///< widest the gripper opens: thicker shapes get no handle
  /// How far inside the face approached the handle frame sits (where the gripper frame
  /// goes): 3.5 cm for the example arm's hand (fingers 6 cm long, frame 1 cm past the tips).
  /// Clamped to the middle of thin shapes.
  double depth = 0.035;
  double clearance = 0.03;  ///< handle clearance of the proposals
};

struct HandleProposal {
  HandleAnnotation handle;
  std::string description;  ///< e.g. "box face +z, fingers across y"
};

/// Handle proposals for the collision geometries of `link`, following the HPP convention of
/// the example handles (x into the object along the approach, y the closing direction):
///  - Box (and a mesh, by its bounding box): from each face, closing across each other axis
///    whose width is at most maxOpening; fully constrained.
///  - Cylinder (axis z): from the side, the handle on the axis with the rotation about the
///    axis free (handle z along it, mask rz free), when its diameter fits; from each cap with
///    the rotation about the approach free (mask rx free).
///  - Sphere: at its centre, every rotation free, when its diameter fits.
/// Names are "<link>_<geometry index>_<what>". Throws std::invalid_argument for an unknown link.
std::vector<HandleProposal> suggestHandles(const CellPart& part, const std::string& link,
                                           const HandleSuggestionOptions& options = {});

/// The finger joints of a gripper on `link` of the part as its URDF and SRDF state them
/// (fingerJointsOf in model/finger_joints.hpp: the joints below the hand body, narrowed by an
/// SRDF end_effector, open and closed values from its group_states or the joint limits), for
/// the end-effector helper to propose. Throws std::invalid_argument for an unknown link and
/// what the URDF and SRDF parsers throw.
std::vector<FingerJoint> suggestFingers(const CellPart& part, const std::string& link);

}  // namespace afford::editor
