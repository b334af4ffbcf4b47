/// @file center_of_mass.hpp
/// Centre of mass of a set of links (a whole robot, or the subtrees of chosen joints: HPP's
/// CenterOfMassComputation and addPartialCom) and its Jacobian, from the URDF inertials
/// (Model::inertials), as free functions over (Model, Data) like kinematics.hpp.
///
/// Thread safety: a MassSelection is immutable after construction and shared between threads;
/// the functions are reentrant on distinct Data objects.
#pragma once

#include <string>
#include <vector>

#include "afford/model/kinematics.hpp"

namespace afford {

/// The links whose mass counts, folded per joint: each joint carries the mass and the first
/// moment (mass × centre, in the joint frame) of the selected links it moves rigidly.
class MassSelection {
 public:
  /// Every link of part `part` that has a mass. Throws std::invalid_argument naming the part
  /// (and saying what to add to its URDF) when none has.
  static MassSelection ofPart(const Model& model, int part);
  /// The links moved by any of `roots` (their subtrees; HPP's addPartialCom). Throws
  /// std::invalid_argument for an empty list, a bad index, or subtrees without mass.
  static MassSelection ofSubtrees(const Model& model, const std::vector<JointIndex>& roots);

  double totalMass() const { return totalMass_; }
  /// Joints carrying selected mass, increasing.
  const std::vector<JointIndex>& joints() const { return joints_; }
  /// Indexed by joint (size Model::joints): selected mass and first moment (joint frame).
  const std::vector<double>& jointMass() const { return mass_; }
  const std::vector<Vector3>& jointMoment() const { return moment_; }
  /// What was selected, for messages: "the links of part 'romeo'", "the subtree of ...".
  const std::string& description() const { return description_; }

 private:
  MassSelection(const Model& model, const std::vector<char>& selectedBodies,
                std::string description);
  std::vector<JointIndex> joints_;
  std::vector<double> mass_;
  std::vector<Vector3> moment_;
  double totalMass_ = 0.0;
  std::string description_;
};

/// The selection's centre of mass in the world. Requires forwardKinematics at q (reads
/// data.oMi only). Precondition: `selection` was built for `model`.
Vector3 centerOfMass(const Model& model, const Data& data, const MassSelection& selection);

/// J (3 x nv, world axes) such that d/dt centerOfMass(integrate(q, t v)) = J v at t = 0, and
/// the centre of mass itself (returned). Requires forwardKinematics at q; uses data's
/// subtreeMass/subtreeMoment as scratch. O(number of joints).
Vector3 centerOfMassJacobian(const Model& model, Data& data, const MassSelection& selection,
                             Matrix3X& J);

}  // namespace afford
