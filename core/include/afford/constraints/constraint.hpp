/// @file constraint.hpp
/// Implicit constraints (a function, selected rows and a comparison per row), explicit
/// constraints (joint values computed from other joint values), constraint sets, and the
/// factories that build grasp, pregrasp, placement, preplacement and their complements from
/// a Model's annotations.
///
/// Constraint objects are immutable and shared (`std::shared_ptr<const ...>`); right-hand
/// sides are not stored in them but in the Solver that uses them (the leaf a solver projects
/// into is a property of the query, not of the constraint).
#pragma once

#include "afford/constraints/functions.hpp"

namespace afford {

/// How a row of the error e = log(rhs⁻¹ f(q)) is compared.
enum class Comparison {
  EqualToZero,     ///< e = 0 with rhs fixed to the identity (never set from a configuration)
  Equality,        ///< e = 0 with a right-hand side (a parameter: set from a configuration)
  LessOrEqual,     ///< e ≤ 0 (rhs fixed to the identity)
  GreaterOrEqual,  ///< e ≥ 0 (rhs fixed to the identity)
};
const char* toString(Comparison c);

/// f(q) compared to a right-hand side on selected rows of the output tangent space.
class ImplicitConstraint {
 public:
  /// rows: indices into the output tangent (0 .. f.outputSpace().nv() - 1), increasing;
  /// comparison: one per row, or a single value for all. Throws std::invalid_argument.
  ImplicitConstraint(FunctionPtr function, std::vector<int> rows,
                     std::vector<Comparison> comparison);
  /// All rows of f with one comparison.
  ImplicitConstraint(FunctionPtr function, Comparison comparison);

  const std::string& name() const { return function_->name(); }
  const FunctionPtr& function() const { return function_; }
  const std::vector<int>& rows() const { return rows_; }
  const std::vector<Comparison>& comparison() const { return comparison_; }
  int dimension() const { return static_cast<int>(rows_.size()); }
  /// Whether some row is an Equality (its rhs is a parameter).
  bool hasParameter() const;
  bool hasInequality() const;

  /// The identity of the output space.
  Vector neutralRightHandSide() const { return function_->outputSpace().neutral(); }
  /// rhs = f(q) on Equality rows and the identity elsewhere (exact on R^n; on SO(3) the
  /// non-Equality selected components of log(f(q)) are set to zero before exponentiating).
  /// Runs forward kinematics at q into data.
  Vector rightHandSideFromConfiguration(const Model& model, Data& data, const Vector& q) const;

  /// Signed error on the selected rows (size dimension()), before inequality filtering.
  /// Requires forwardKinematics at q. `value` is scratch of size outputSpace().nq().
  void error(const Model& model, Data& data, const Vector& q, const Vector& rhs, Vector& e) const;
  /// Error and its Jacobian (dimension() x nv).
  void errorAndJacobian(const Model& model, Data& data, const Vector& q, const Vector& rhs,
                        Vector& e, Matrix& J) const;

 private:
  FunctionPtr function_;
  std::vector<int> rows_;
  std::vector<Comparison> comparison_;
};

using ImplicitPtr = std::shared_ptr<const ImplicitConstraint>;

/// Some joint's configuration computed from others: q_out = g(q_in, rhs).
///
/// The output is one joint; the inputs are the velocity coordinates g depends on (used to order
/// explicit constraints and to refuse cycles). Its implicit form, used when the output is
/// already determined by another explicit constraint, must define the same solution set.
class ExplicitConstraint {
 public:
  virtual ~ExplicitConstraint() = default;
  const std::string& name() const { return name_; }
  JointIndex outputJoint() const { return output_; }
  const std::vector<int>& inputVelocities() const { return inputV_; }
  /// The implicit constraint with the same solution set (same rhs space).
  const ImplicitPtr& implicitForm() const { return implicit_; }

  /// Writes the output joint's coordinates into q from the other coordinates of q.
  /// Requires forwardKinematics at q (the inputs are read from data).
  void computeOutput(const Model& model, Data& data, Vector& q, const Vector& rhs) const {
    doComputeOutput(model, data, q, rhs);
  }
  /// G (output nv x model nv): the output's tangent (body) velocity for a tangent vector of
  /// the inputs; columns of non-inputs are zero. Requires forwardKinematics at q.
  void outputJacobian(const Model& model, Data& data, const Vector& q, const Vector& rhs,
                      Matrix& G) const {
    doOutputJacobian(model, data, q, rhs, G);
  }

 protected:
  ExplicitConstraint(std::string name, JointIndex output, std::vector<int> inputV,
                     ImplicitPtr implicit)
      : name_(std::move(name)),
        output_(output),
        inputV_(std::move(inputV)),
        implicit_(std::move(implicit)) {}
  virtual void doComputeOutput(const Model& model, Data& data, Vector& q,
                               const Vector& rhs) const = 0;
  virtual void doOutputJacobian(const Model& model, Data& data, const Vector& q, const Vector& rhs,
                                Matrix& G) const = 0;

 private:
  std::string name_;
  JointIndex output_;
  std::vector<int> inputV_;
  ImplicitPtr implicit_;
};

using ExplicitPtr = std::shared_ptr<const ExplicitConstraint>;

/// A 6-DoF grasp of a free-flying object, explicit: world_M_root(q_obj) is computed as
/// world_M_gripper(q) * rhs⁻¹ * handle_M_root, where rhs = handle_M_gripper (identity for the
/// grasp itself). Its implicit form is the grasp relative transformation with all six rows.
class ExplicitRelativePose : public ExplicitConstraint {
 public:
  /// frame1 (the handle, on the object) must be attached to a floating joint whose parent is
  /// the universe; frame2 (the gripper) must not depend on that joint. Throws
  /// std::invalid_argument otherwise.
  ExplicitRelativePose(const Model& model, std::string name, AttachedFrame handle,
                       AttachedFrame gripper);

 protected:
  void doComputeOutput(const Model& model, Data& data, Vector& q, const Vector& rhs) const override;
  void doOutputJacobian(const Model& model, Data& data, const Vector& q, const Vector& rhs,
                        Matrix& G) const override;

 private:
  AttachedFrame handle_, gripper_;
};

/// A joint held at its right-hand side, q_joint = rhs: the explicit form of lockedJoint (its
/// implicit form is lockedJoint's JointValue with Equality rows, so rhs come from a
/// configuration the same way). It has no inputs: a solver removes the joint's velocities from
/// its free variables.
class ExplicitLockedJoint : public ExplicitConstraint {
 public:
  /// Throws std::invalid_argument for an unknown joint or one with no configuration.
  ExplicitLockedJoint(const Model& model, JointIndex joint);

 protected:
  void doComputeOutput(const Model& model, Data& data, Vector& q, const Vector& rhs) const override;
  void doOutputJacobian(const Model& model, Data& data, const Vector& q, const Vector& rhs,
                        Matrix& G) const override;
};

/// The constraints of a state or a transition. Sets merge (state + transition constraints):
/// shared constraints (same object) appear once.
struct ConstraintSet {
  std::vector<ImplicitPtr> implicitConstraints;
  std::vector<ExplicitPtr> explicitConstraints;

  ConstraintSet& add(ImplicitPtr c);
  ConstraintSet& add(ExplicitPtr c);
  ConstraintSet& merge(const ConstraintSet& other);
  static ConstraintSet merged(const ConstraintSet& a, const ConstraintSet& b);
};

// ---------------------------------------------------------------------------------------------
// Factories from annotations (names are the Model's prefixed names).

/// The grasp function: handle_M_(gripper shifted forward by `shift` along its x-axis), so that
/// shift = 0 is the grasp and shift = clearances the pregrasp. R^3 x SO(3), rows in the handle
/// frame.
FunctionPtr graspFunction(const Model& model, const std::string& gripper, const std::string& handle,
                          double shift = 0.0);
/// Mask rows (true entries of the DofMask) as row indices.
std::vector<int> maskRows(const DofMask& mask);

/// Grasp: the handle's masked rows equal to zero. When the mask is full and the handle's link
/// is the root of a free-flying object, returns the explicit formulation unless `implicit`.
ConstraintSet grasp(const Model& model, const std::string& gripper, const std::string& handle,
                    bool implicit = false);
/// Grasp complement: the free rows (handle mask complement) as Equality rows: the grasp
/// parameter. Empty set when the mask is full.
ConstraintSet graspComplement(const Model& model, const std::string& gripper,
                              const std::string& handle);
/// Pregrasp: the grasp with the gripper shifted back along its x-axis by both clearances.
ConstraintSet pregrasp(const Model& model, const std::string& gripper, const std::string& handle);

/// Placement: contact on one of the supports, normals opposed, inside with `margin`.
ConstraintSet placement(const Model& model, const std::string& objectContact,
                        const std::vector<std::string>& supportContacts, double margin = 0.0);
/// Placement complement: (x, y, θ) on the support as Equality rows: the placement parameter.
ConstraintSet placementComplement(const Model& model, const std::string& objectContact,
                                  const std::vector<std::string>& supportContacts);
/// Preplacement: the placement lifted by `distance` along the support normal.
ConstraintSet preplacement(const Model& model, const std::string& objectContact,
                           const std::vector<std::string>& supportContacts, double distance,
                           double margin = 0.0);
/// The same for an object that may rest on any polygon of several of its contact surfaces.
ConstraintSet placement(const Model& model, const std::vector<std::string>& objectContacts,
                        const std::vector<std::string>& supportContacts, double margin = 0.0);
ConstraintSet placementComplement(const Model& model,
                                  const std::vector<std::string>& objectContacts,
                                  const std::vector<std::string>& supportContacts);
ConstraintSet preplacement(const Model& model, const std::vector<std::string>& objectContacts,
                           const std::vector<std::string>& supportContacts, double distance,
                           double margin = 0.0);
/// The same with a distance per object contact: `distances[i]` lifts the polygons of
/// `objectContacts[i]`. Throws std::invalid_argument when the sizes differ.
ConstraintSet preplacement(const Model& model, const std::vector<std::string>& objectContacts,
                           const std::vector<std::string>& supportContacts,
                           const std::vector<double>& distances, double margin = 0.0);
/// Locked joint: the joint's value on its own group equals a rhs (Equality rows).
ConstraintSet lockedJoint(const Model& model, const std::string& joint);

/// `set` with every object that rests on a support that does not move replaced by a locked
/// joint, for projections and motions starting from `q` (HPP's placement-as-explicit
/// constraint). An object rests when `set` holds, for a free-flying root joint, both a
/// placement (rows z, rx, ry equal to zero, optionally inside ≤ 0, any lift) and its
/// complement (rows x, y, θ as Equality) built on the same contacts, the placement holds at q
/// within `tolerance`, and the support polygon the placement selects at q is on the world or
/// on an object locked the same way (a cube on a resting cube). Both constraints then fix the
/// object's pose once their rhs are taken from q, so the result has the same solutions near q
/// with six fewer unknowns per object and no placement function to evaluate; an explicit
/// constraint that already computes the object (an explicit grasp of a placed object) is
/// turned into its implicit form.
/// Preconditions: the rhs of every Equality row of the result is set from q
/// (Solver::setRightHandSideFromConfiguration(q)); a solver that needs another leaf for the
/// complement (a level-set target) must use `set` itself. q has model.nq values.
/// Thread safety: reentrant.
ConstraintSet lockRestingObjects(const Model& model, const ConstraintSet& set, const Vector& q,
                                 double tolerance = 1e-6);

}  // namespace afford
