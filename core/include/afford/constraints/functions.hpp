/// @file functions.hpp
/// The numerical functions of manipulation planning: relative transformation (with position
/// and orientation as special cases), locked joint, and placement of a contact polygon on
/// support polygons. Each computes its value and its analytic Jacobian (conventions in
/// function.hpp; derivations in docs/constraints.md).
///
/// Thread safety: immutable after construction; see DifferentiableFunction.
#pragma once

#include "afford/constraints/function.hpp"

namespace afford {

/// A frame rigidly attached to a joint: joint_M_point.
struct AttachedFrame {
  JointIndex joint = 0;
  SE3 placement;  ///< joint_M_frame
  /// The frame `frame` of the model composed with frame_M_offset.
  static AttachedFrame of(const Model& model, FrameIndex frame, const SE3& offset = SE3());
  static AttachedFrame of(const Model& model, const std::string& frame, const SE3& offset = SE3());
};

/// M(q) = ref1(q)⁻¹ ref2(q): the pose of frame 2 in frame 1.
/// Output (what):
///  - Full: R^3 x SO(3), tangent rows (tx, ty, tz, rx, ry, rz): translation of frame 2's origin
///    in frame 1's axes, rotation in the right tangent of SO(3); the error to a rhs is
///    (t - t*, log3(R*ᵀ R)).
///  - Position: R^3 (tx, ty, tz).
///  - Orientation: SO(3) (rx, ry, rz).
/// Frame 1 on the universe (joint 0) gives world positions/orientations.
class RelativeTransformation : public DifferentiableFunction {
 public:
  enum class Part { Full, Position, Orientation };
  RelativeTransformation(std::string name, AttachedFrame frame1, AttachedFrame frame2,
                         Part part = Part::Full);
  const AttachedFrame& frame1() const { return f1_; }
  const AttachedFrame& frame2() const { return f2_; }
  Part part() const { return part_; }

 protected:
  void doValue(const Model& model, Data& data, const Vector& q, Vector& out) const override;
  void doJacobian(const Model& model, Data& data, const Vector& q, Matrix& J) const override;

 private:
  AttachedFrame f1_, f2_;
  Part part_;
};

/// The configuration of one joint, on the joint's own group: R (revolute, prismatic), SO(2)
/// (continuous), SE(2) (planar), SE(3) (floating). J is the identity on the joint's columns.
class JointValue : public DifferentiableFunction {
 public:
  JointValue(const Model& model, JointIndex joint);
  JointIndex joint() const { return joint_; }
  std::optional<double> hessianBound() const override;

 protected:
  void doValue(const Model& model, Data& data, const Vector& q, Vector& out) const override;
  void doJacobian(const Model& model, Data& data, const Vector& q, Matrix& J) const override;

 private:
  JointIndex joint_;
  int idxQ_, nq_, idxV_, nv_;
};

/// Placement of an object's contact polygon on one of a set of support polygons.
///
/// Each polygon gets a frame: origin at its centroid, z along its normal (out of its body),
/// x along its first edge. The object frame is flipped (rotation π about x) so that its z points
/// into the object; at a placement it coincides in z with the support frame's z. Among all
/// (object polygon, support polygon) pairs, the function uses the one whose object centroid is
/// closest to the support polygon (height above the plane plus distance outside the polygon) —
/// a piecewise-smooth choice, stable while the object stays above one polygon. Support
/// polygons facing down in the world cost more (0.1 per unit of 1 - n_z), so that a cube
/// sandwiched between two others selects the one below it, not the one resting on it.
///
/// Output R^3 x SO(3) x R, tangent rows (rows 0-5 in the support polygon's parameter frame,
/// see Polygon::parameterFrame):
///  0 tx, 1 ty (contact centroid in the support frame: the placement parameter x, y),
///  2 tz (height above the plane minus `lift`),
///  3 rx, 4 ry (tilt: normals opposed when 0), 5 rz (θ: placement parameter),
///  6 inside: max over the support polygon's edges of the outward signed distance of the
///    centroid, plus `margin` (≤ 0 when the centroid is inside with the margin),
///  7 surface: which object face rests on which support surface (surfacePair), piecewise
///    constant, zero Jacobian. Without it, (x, y, θ) on the table and the same numbers on a
///    cube's top face would be one leaf: a level-set target "on cube_a at (0, 0, 0)" was
///    projected onto the table's centre as often as onto cube_a.
/// Placement = rows {2, 3, 4} equal to zero and row 6 ≤ 0; complement = rows {0, 1, 5, 7}: the
/// leaf of a placement names its support surface and the object's face too.
class ContactPlacement : public DifferentiableFunction {
 public:
  /// Throws std::invalid_argument when a polygon has fewer than three points or is degenerate,
  /// or a link is unknown.
  ContactPlacement(std::string name, const Model& model, const ContactAnnotation& object,
                   const std::vector<ContactAnnotation>& supports, double margin = 0.0,
                   double lift = 0.0);
  /// An object that may rest on any polygon of several contact annotations (a cube on any of
  /// its documented faces).
  ContactPlacement(std::string name, const Model& model,
                   const std::vector<ContactAnnotation>& objects,
                   const std::vector<ContactAnnotation>& supports, double margin = 0.0,
                   double lift = 0.0);
  /// The same with a lift per object annotation (`lifts[i]` for `objects[i]`; preplacement
  /// distances per contact). Throws std::invalid_argument when the sizes differ or a lift is
  /// negative or not finite.
  ContactPlacement(std::string name, const Model& model,
                   const std::vector<ContactAnnotation>& objects,
                   const std::vector<ContactAnnotation>& supports, double margin,
                   const std::vector<double>& lifts);

  struct Polygon {
    AttachedFrame frame;                    ///< joint_M_polygon frame (z = normal out of the body)
    std::vector<Eigen::Vector2d> vertices;  ///< in the polygon frame, counter-clockwise
    /// Support polygons: the frame the placement parameter (x, y, θ) is measured in. Shared by
    /// every polygon of the same link with the same normal (origin: the link origin projected
    /// on the plane; x: the link's x-axis projected), so that one place on a table with
    /// several pads has one parameter value, whichever pad is selected. Same z as `frame`.
    AttachedFrame parameterFrame;
    /// Object polygons: the face (same link and normal); support polygons: the support
    /// surface (same parameter frame). Numbered from 0 in each list.
    int surface = 0;
    /// Object polygons: the height above the support plane the function sets (row kTz is
    /// the height minus this lift).
    double lift = 0.0;
  };
  const std::vector<Polygon>& objectPolygons() const { return object_; }
  const std::vector<Polygon>& supportPolygons() const { return supports_; }
  /// The (object, support) pair the function uses at the current data.
  std::pair<int, int> selectPair(const Data& data) const;
  /// The value of row kSurface for a pair: object face × number of support surfaces + support
  /// surface. Throws std::out_of_range for a bad polygon index.
  int surfacePair(int objectPolygon, int supportPolygon) const;
  bool isDiscreteRow(int row) const override { return row == kSurface; }

  static constexpr int kTx = 0, kTy = 1, kTz = 2, kRx = 3, kRy = 4, kRz = 5, kInside = 6,
                       kSurface = 7;

 protected:
  void doValue(const Model& model, Data& data, const Vector& q, Vector& out) const override;
  void doJacobian(const Model& model, Data& data, const Vector& q, Matrix& J) const override;

 private:
  double insideValue(const Polygon& s, const Eigen::Vector2d& p, int* edge) const;
  std::vector<Polygon> object_, supports_;
  int supportSurfaces_ = 1;
  double margin_;
};

}  // namespace afford
