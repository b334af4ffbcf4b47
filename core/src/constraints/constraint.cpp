#include "afford/constraints/constraint.hpp"
#include "afford/constraints/functions.hpp"
#include "afford/model/configuration.hpp"

#include <algorithm>
#include <stdexcept>

namespace afford {

const char* toString(Comparison c) {
  switch (c) {
    case Comparison::EqualToZero:
      return "equal-to-zero";
    case Comparison::Equality:
      return "equality";
    case Comparison::LessOrEqual:
      return "less-or-equal";
    case Comparison::GreaterOrEqual:
      return "greater-or-equal";
  }
  return "?";
}

ImplicitConstraint::ImplicitConstraint(FunctionPtr function, std::vector<int> rows,
                                       std::vector<Comparison> comparison)
    : function_(std::move(function)), rows_(std::move(rows)), comparison_(std::move(comparison)) {
  if (!function_) throw std::invalid_argument("ImplicitConstraint: null function");
  const int nv = function_->outputSpace().nv();
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    if (rows_[k] < 0 || rows_[k] >= nv || (k > 0 && rows_[k] <= rows_[k - 1]))
      throw std::invalid_argument("constraint '" + name() + "': rows must be increasing in [0, " +
                                  std::to_string(nv) + ")");
  }
  if (comparison_.size() == 1 && rows_.size() != 1)
    comparison_.assign(rows_.size(), comparison_.front());
  if (comparison_.size() != rows_.size())
    throw std::invalid_argument("constraint '" + name() +
                                "': " + std::to_string(comparison_.size()) +
                                " comparison types for " + std::to_string(rows_.size()) + " rows");
}

ImplicitConstraint::ImplicitConstraint(FunctionPtr function, Comparison comparison)
    : ImplicitConstraint(
          function,
          [&] {
            std::vector<int> r(function ? function->outputSpace().nv() : 0);
            for (std::size_t k = 0; k < r.size(); ++k) r[k] = static_cast<int>(k);
            return r;
          }(),
          std::vector<Comparison>{comparison}) {}

bool ImplicitConstraint::hasParameter() const {
  return std::find(comparison_.begin(), comparison_.end(), Comparison::Equality) !=
         comparison_.end();
}

bool ImplicitConstraint::hasInequality() const {
  for (Comparison c : comparison_)
    if (c == Comparison::LessOrEqual || c == Comparison::GreaterOrEqual) return true;
  return false;
}

Vector ImplicitConstraint::rightHandSideFromConfiguration(const Model& model, Data& data,
                                                          const Vector& q) const {
  const OutputSpace& space = function_->outputSpace();
  if (!hasParameter()) return space.neutral();
  forwardKinematics(model, data, q);
  Vector value;
  function_->value(model, data, q, value);
  Vector e = space.difference(space.neutral(), value);
  for (std::size_t k = 0; k < rows_.size(); ++k)
    if (comparison_[k] != Comparison::Equality) e[rows_[k]] = 0.0;
  return space.integrate(space.neutral(), e);
}

void ImplicitConstraint::error(const Model& model, Data& data, const Vector& q, const Vector& rhs,
                               Vector& e) const {
  Vector value;
  function_->value(model, data, q, value);
  const Vector full = function_->outputSpace().difference(rhs, value);
  e.resize(dimension());
  for (int k = 0; k < dimension(); ++k) e[k] = full[rows_[k]];
}

void ImplicitConstraint::errorAndJacobian(const Model& model, Data& data, const Vector& q,
                                          const Vector& rhs, Vector& e, Matrix& J) const {
  const OutputSpace& space = function_->outputSpace();
  Vector value;
  function_->value(model, data, q, value);
  const Vector full = space.difference(rhs, value);
  Matrix Jf;
  function_->jacobian(model, data, q, Jf);
  e.resize(dimension());
  J.resize(dimension(), model.nv);
  if (space.isVectorSpace()) {
    for (int k = 0; k < dimension(); ++k) {
      e[k] = full[rows_[k]];
      J.row(k) = Jf.row(rows_[k]);
    }
    return;
  }
  Matrix D;
  space.dDifference(rhs, value, D);
  const Matrix DJ = D * Jf;
  for (int k = 0; k < dimension(); ++k) {
    e[k] = full[rows_[k]];
    J.row(k) = DJ.row(rows_[k]);
  }
}

// ---------------------------------------------------------------------------------------------

namespace {

std::vector<int> supportingVelocities(const Model& model, JointIndex joint) {
  std::vector<int> v;
  for (JointIndex k = joint; k > 0; k = model.joints[k].parent) {
    const Joint& j = model.joints[k];
    const Joint& src = j.mimicMaster >= 0 ? model.joints[j.mimicMaster] : j;
    for (int i = 0; i < src.nv; ++i) v.push_back(src.idxV + i);
  }
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

ImplicitPtr fullRelativePose(const std::string& name, const AttachedFrame& handle,
                             const AttachedFrame& gripper) {
  auto f = std::make_shared<RelativeTransformation>(name, handle, gripper);
  return std::make_shared<ImplicitConstraint>(f, Comparison::EqualToZero);
}

// A rhs on R^3 x SO(3) is stored like a floating joint's configuration.
SE3 rhsPose(const Vector& rhs) {
  return floatingPose(rhs, 0);
}

}  // namespace

ExplicitRelativePose::ExplicitRelativePose(const Model& model, std::string name,
                                           AttachedFrame handle, AttachedFrame gripper)
    : ExplicitConstraint(name, handle.joint, supportingVelocities(model, gripper.joint),
                         fullRelativePose(name, handle, gripper)),
      handle_(handle),
      gripper_(gripper) {
  const Joint& j = model.joints.at(handle.joint);
  if (j.type != JointType::Floating || j.parent != 0 || j.mimicMaster >= 0)
    throw std::invalid_argument("explicit grasp '" + this->name() + "': joint '" + j.name +
                                "' is not a free-flying root joint");
  if (model.supports(handle.joint, gripper.joint))
    throw std::invalid_argument("explicit grasp '" + this->name() +
                                "': the gripper moves with the grasped object");
}

void ExplicitRelativePose::doComputeOutput(const Model& model, Data& data, Vector& q,
                                           const Vector& rhs) const {
  const Joint& j = model.joints[handle_.joint];
  const SE3 oMg = data.oMi[gripper_.joint] * gripper_.placement;
  // world_M_handle = world_M_gripper * rhs⁻¹ and world_M_handle = P M(q) jMh.
  const SE3 M = j.placement.inverse() * oMg * rhsPose(rhs).inverse() * handle_.placement.inverse();
  setFloatingPose(q, j.idxQ, M);
}

void ExplicitRelativePose::doOutputJacobian(const Model& model, Data& data, const Vector&,
                                            const Vector& rhs, Matrix& G) const {
  // M = A X C with X the gripper pose: body twist of M = Ad(C⁻¹) (body twist of X),
  // C⁻¹ = jMh * rhs.
  Matrix6X Jg;
  computeJointPointJacobian(model, data, gripper_.joint, gripper_.placement, ReferenceFrame::Local,
                            Jg);
  G = (handle_.placement * rhsPose(rhs)).adjoint() * Jg;
}

// ---------------------------------------------------------------------------------------------

ConstraintSet& ConstraintSet::add(ImplicitPtr c) {
  if (std::find(implicitConstraints.begin(), implicitConstraints.end(), c) ==
      implicitConstraints.end())
    implicitConstraints.push_back(std::move(c));
  return *this;
}

ConstraintSet& ConstraintSet::add(ExplicitPtr c) {
  if (std::find(explicitConstraints.begin(), explicitConstraints.end(), c) ==
      explicitConstraints.end())
    explicitConstraints.push_back(std::move(c));
  return *this;
}

ConstraintSet& ConstraintSet::merge(const ConstraintSet& other) {
  for (const auto& c : other.implicitConstraints) add(c);
  for (const auto& c : other.explicitConstraints) add(c);
  return *this;
}

ConstraintSet ConstraintSet::merged(const ConstraintSet& a, const ConstraintSet& b) {
  ConstraintSet out = a;
  out.merge(b);
  return out;
}

// ---------------------------------------------------------------------------------------------

namespace {

const GripperAnnotation& findGripper(const Model& model, const std::string& name) {
  for (const auto& g : model.grippers)
    if (g.name == name) return g;
  throw std::invalid_argument("no gripper named '" + name + "'");
}
const HandleAnnotation& findHandle(const Model& model, const std::string& name) {
  for (const auto& h : model.handles)
    if (h.name == name) return h;
  throw std::invalid_argument("no handle named '" + name + "'");
}
const ContactAnnotation& findContact(const Model& model, const std::string& name) {
  for (const auto& c : model.contacts)
    if (c.name == name) return c;
  throw std::invalid_argument("no contact surface named '" + name + "'");
}
std::vector<ContactAnnotation> findContacts(const Model& model,
                                            const std::vector<std::string>& names) {
  std::vector<ContactAnnotation> out;
  for (const auto& n : names) out.push_back(findContact(model, n));
  return out;
}

}  // namespace

std::vector<int> maskRows(const DofMask& mask) {
  std::vector<int> rows;
  for (int i = 0; i < 6; ++i)
    if (mask[i]) rows.push_back(i);
  return rows;
}

FunctionPtr graspFunction(const Model& model, const std::string& gripper, const std::string& handle,
                          double shift) {
  findGripper(model, gripper);
  findHandle(model, handle);
  const std::string name = (shift == 0.0 ? "grasp " : "pregrasp ") + gripper + " > " + handle;
  return std::make_shared<RelativeTransformation>(
      name, AttachedFrame::of(model, handle),
      AttachedFrame::of(model, gripper, SE3::translation(Vector3(shift, 0, 0))));
}

ConstraintSet grasp(const Model& model, const std::string& gripper, const std::string& handle,
                    bool implicit) {
  const HandleAnnotation& h = findHandle(model, handle);
  const std::vector<int> rows = maskRows(h.mask);
  ConstraintSet set;
  if (rows.empty()) return set;
  const AttachedFrame hf = AttachedFrame::of(model, handle);
  const AttachedFrame gf = AttachedFrame::of(model, gripper);
  const Joint& j = model.joints[hf.joint];
  const bool explicitPossible = rows.size() == 6 && j.type == JointType::Floating &&
                                j.parent == 0 && !model.supports(hf.joint, gf.joint);
  if (explicitPossible && !implicit) {
    set.add(
        std::make_shared<ExplicitRelativePose>(model, "grasp " + gripper + " > " + handle, hf, gf));
    return set;
  }
  set.add(std::make_shared<ImplicitConstraint>(graspFunction(model, gripper, handle), rows,
                                               std::vector<Comparison>{Comparison::EqualToZero}));
  return set;
}

ConstraintSet graspComplement(const Model& model, const std::string& gripper,
                              const std::string& handle) {
  const HandleAnnotation& h = findHandle(model, handle);
  const std::vector<int> rows = maskRows(h.complement());
  ConstraintSet set;
  if (rows.empty()) return set;
  auto f = std::make_shared<RelativeTransformation>("grasp complement " + gripper + " > " + handle,
                                                    AttachedFrame::of(model, handle),
                                                    AttachedFrame::of(model, gripper));
  set.add(
      std::make_shared<ImplicitConstraint>(f, rows, std::vector<Comparison>{Comparison::Equality}));
  return set;
}

ConstraintSet pregrasp(const Model& model, const std::string& gripper, const std::string& handle) {
  const GripperAnnotation& g = findGripper(model, gripper);
  const HandleAnnotation& h = findHandle(model, handle);
  ConstraintSet set;
  const std::vector<int> rows = maskRows(h.mask);
  if (rows.empty()) return set;
  set.add(std::make_shared<ImplicitConstraint>(
      graspFunction(model, gripper, handle, g.clearance + h.clearance), rows,
      std::vector<Comparison>{Comparison::EqualToZero}));
  return set;
}

namespace {
std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : "+") + n;
  return s;
}

ConstraintSet placementRows(const Model& model, const std::vector<std::string>& objectContacts,
                            const std::vector<std::string>& supportContacts, double margin,
                            const std::vector<double>& lifts, const char* prefix) {
  auto f = std::make_shared<ContactPlacement>(std::string(prefix) + joined(objectContacts), model,
                                              findContacts(model, objectContacts),
                                              findContacts(model, supportContacts), margin, lifts);
  ConstraintSet set;
  set.add(std::make_shared<ImplicitConstraint>(
      f,
      std::vector<int>{ContactPlacement::kTz, ContactPlacement::kRx, ContactPlacement::kRy,
                       ContactPlacement::kInside},
      std::vector<Comparison>{Comparison::EqualToZero, Comparison::EqualToZero,
                              Comparison::EqualToZero, Comparison::LessOrEqual}));
  return set;
}
}  // namespace

ConstraintSet placement(const Model& model, const std::string& objectContact,
                        const std::vector<std::string>& supportContacts, double margin) {
  return placement(model, std::vector<std::string>{objectContact}, supportContacts, margin);
}

ConstraintSet placement(const Model& model, const std::vector<std::string>& objectContacts,
                        const std::vector<std::string>& supportContacts, double margin) {
  return placementRows(model, objectContacts, supportContacts, margin,
                       std::vector<double>(objectContacts.size(), 0.0), "placement ");
}

ConstraintSet preplacement(const Model& model, const std::string& objectContact,
                           const std::vector<std::string>& supportContacts, double distance,
                           double margin) {
  return preplacement(model, std::vector<std::string>{objectContact}, supportContacts, distance,
                      margin);
}

ConstraintSet preplacement(const Model& model, const std::vector<std::string>& objectContacts,
                           const std::vector<std::string>& supportContacts, double distance,
                           double margin) {
  return placementRows(model, objectContacts, supportContacts, margin,
                       std::vector<double>(objectContacts.size(), distance), "preplacement ");
}

ConstraintSet preplacement(const Model& model, const std::vector<std::string>& objectContacts,
                           const std::vector<std::string>& supportContacts,
                           const std::vector<double>& distances, double margin) {
  if (distances.size() != objectContacts.size())
    throw std::invalid_argument("preplacement of " + joined(objectContacts) + ": " +
                                std::to_string(distances.size()) + " distances for " +
                                std::to_string(objectContacts.size()) + " contacts");
  return placementRows(model, objectContacts, supportContacts, margin, distances, "preplacement ");
}

ConstraintSet placementComplement(const Model& model, const std::string& objectContact,
                                  const std::vector<std::string>& supportContacts) {
  return placementComplement(model, std::vector<std::string>{objectContact}, supportContacts);
}

ConstraintSet placementComplement(const Model& model,
                                  const std::vector<std::string>& objectContacts,
                                  const std::vector<std::string>& supportContacts) {
  auto f = std::make_shared<ContactPlacement>("placement complement " + joined(objectContacts),
                                              model, findContacts(model, objectContacts),
                                              findContacts(model, supportContacts));
  ConstraintSet set;
  set.add(std::make_shared<ImplicitConstraint>(
      f,
      std::vector<int>{ContactPlacement::kTx, ContactPlacement::kTy, ContactPlacement::kRz,
                       ContactPlacement::kSurface},
      std::vector<Comparison>{Comparison::Equality}));
  return set;
}

ConstraintSet lockedJoint(const Model& model, const std::string& joint) {
  auto f = std::make_shared<JointValue>(model, model.jointIndex(joint));
  ConstraintSet set;
  set.add(std::make_shared<ImplicitConstraint>(f, Comparison::Equality));
  return set;
}

ExplicitLockedJoint::ExplicitLockedJoint(const Model& model, JointIndex joint)
    : ExplicitConstraint("locked " + model.joints.at(joint).name, joint, {},
                         std::make_shared<ImplicitConstraint>(
                             std::make_shared<JointValue>(model, joint), Comparison::Equality)) {
  if (model.joints.at(joint).nq == 0)
    throw std::invalid_argument("locked joint '" + model.joints.at(joint).name +
                                "' has no configuration");
}

void ExplicitLockedJoint::doComputeOutput(const Model& model, Data&, Vector& q,
                                          const Vector& rhs) const {
  const Joint& j = model.joints[outputJoint()];
  q.segment(j.idxQ, j.nq) = rhs;
}

void ExplicitLockedJoint::doOutputJacobian(const Model& model, Data&, const Vector&, const Vector&,
                                           Matrix& G) const {
  G.setZero(model.joints[outputJoint()].nv, model.nv);
}

namespace {

/// A placement-like constraint (rows z, rx, ry [, inside]) or a complement (rows x, y, θ
/// [, surface]).
enum class PlacementRole { None, Placement, Complement };

PlacementRole placementRole(const ImplicitConstraint& c) {
  using CP = ContactPlacement;
  const std::vector<int>& r = c.rows();
  const std::vector<Comparison>& cmp = c.comparison();
  if (r == std::vector<int>{CP::kTx, CP::kTy, CP::kRz, CP::kSurface} ||
      r == std::vector<int>{CP::kTx, CP::kTy, CP::kRz}) {
    for (Comparison x : cmp)
      if (x != Comparison::Equality) return PlacementRole::None;
    return PlacementRole::Complement;
  }
  if (r.size() < 3 || r[0] != CP::kTz || r[1] != CP::kRx || r[2] != CP::kRy)
    return PlacementRole::None;
  if (r.size() > 4 || (r.size() == 4 && r[3] != CP::kInside)) return PlacementRole::None;
  for (int k = 0; k < 3; ++k)
    if (cmp[k] != Comparison::EqualToZero) return PlacementRole::None;
  if (r.size() == 4 && cmp[3] != Comparison::LessOrEqual) return PlacementRole::None;
  return PlacementRole::Placement;
}

bool sameContacts(const ContactPlacement& a, const ContactPlacement& b) {
  auto same = [](const std::vector<ContactPlacement::Polygon>& x,
                 const std::vector<ContactPlacement::Polygon>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i].frame.joint != y[i].frame.joint ||
          !x[i].frame.placement.isApprox(y[i].frame.placement, 1e-12))
        return false;
    return true;
  };
  return same(a.objectPolygons(), b.objectPolygons()) &&
         same(a.supportPolygons(), b.supportPolygons());
}

}  // namespace

ConstraintSet lockRestingObjects(const Model& model, const ConstraintSet& set, const Vector& q,
                                 double tolerance) {
  if (q.size() != model.nq)
    throw std::invalid_argument("lockRestingObjects: configuration of size " +
                                std::to_string(q.size()) +
                                " for a model with nq = " + std::to_string(model.nq));
  struct Resting {
    std::size_t placement, complement;
    JointIndex object, support;
  };
  Data data(model);
  forwardKinematics(model, data, q);
  std::vector<Resting> candidates;
  const auto& implicit = set.implicitConstraints;
  for (std::size_t i = 0; i < implicit.size(); ++i) {
    if (placementRole(*implicit[i]) != PlacementRole::Placement) continue;
    const auto* f = dynamic_cast<const ContactPlacement*>(implicit[i]->function().get());
    if (!f || f->objectPolygons().empty()) continue;
    const JointIndex object = f->objectPolygons().front().frame.joint;
    bool oneBody = true;
    for (const auto& p : f->objectPolygons()) oneBody = oneBody && p.frame.joint == object;
    const Joint& j = model.joints.at(object);
    if (!oneBody || j.type != JointType::Floating || j.parent != 0 || j.mimicMaster >= 0) continue;
    std::size_t complement = implicit.size();
    for (std::size_t k = 0; k < implicit.size() && complement == implicit.size(); ++k) {
      if (placementRole(*implicit[k]) != PlacementRole::Complement) continue;
      const auto* g = dynamic_cast<const ContactPlacement*>(implicit[k]->function().get());
      if (g && sameContacts(*f, *g)) complement = k;
    }
    if (complement == implicit.size()) continue;
    Vector e;
    implicit[i]->error(model, data, q, implicit[i]->neutralRightHandSide(), e);
    bool holds = true;
    for (int r = 0; r < e.size(); ++r)
      holds = holds && (implicit[i]->comparison()[r] == Comparison::LessOrEqual
                            ? e[r] <= tolerance
                            : std::abs(e[r]) <= tolerance);
    if (!holds) continue;
    const JointIndex support = f->supportPolygons()[f->selectPair(data).second].frame.joint;
    candidates.push_back({i, complement, object, support});
  }
  // An object is locked when its support is on the world, or on an object locked itself, or
  // when the supports of resting objects form a cycle: a cube between two others may select
  // the upper one as its support (both faces touch), and the cube above selects it back. The
  // graph's constraints then let the pair float together, which no solution needs; locking
  // keeps the subset in which they stay where they are.
  std::vector<int> candidateOf(model.joints.size(), -1);
  for (std::size_t c = 0; c < candidates.size(); ++c)
    if (candidateOf[candidates[c].object] < 0)
      candidateOf[candidates[c].object] = static_cast<int>(c);
  std::vector<char> locked(model.joints.size(), 0);
  std::vector<char> taken(candidates.size(), 0);
  for (std::size_t c0 = 0; c0 < candidates.size(); ++c0) {
    if (candidateOf[candidates[c0].object] != static_cast<int>(c0)) continue;
    std::vector<int> chain;
    std::vector<char> onChain(candidates.size(), 0);
    bool anchored = false;
    for (int c = static_cast<int>(c0);;) {
      if (taken[c]) {
        anchored = true;
        break;
      }
      if (onChain[c]) {
        anchored = true;  // a cycle of resting objects
        break;
      }
      onChain[c] = 1;
      chain.push_back(c);
      const JointIndex s = candidates[c].support;
      if (s == 0) {
        anchored = true;
        break;
      }
      if (candidateOf[s] < 0) break;  // carried by a joint that may move
      c = candidateOf[s];
    }
    if (!anchored) continue;
    for (int c : chain) {
      taken[c] = 1;
      locked[candidates[c].object] = 1;
    }
  }
  std::vector<char> dropImplicit(implicit.size(), 0);
  for (std::size_t c = 0; c < candidates.size(); ++c)
    if (taken[c])
      dropImplicit[candidates[c].placement] = dropImplicit[candidates[c].complement] = 1;
  ConstraintSet out;
  for (std::size_t i = 0; i < implicit.size(); ++i)
    if (!dropImplicit[i]) out.implicitConstraints.push_back(implicit[i]);
  for (const auto& x : set.explicitConstraints) {
    if (locked[x->outputJoint()] && x->outputJoint() != 0)
      out.implicitConstraints.push_back(x->implicitForm());
    else
      out.explicitConstraints.push_back(x);
  }
  for (JointIndex j = 1; j < static_cast<JointIndex>(model.joints.size()); ++j)
    if (locked[j])
      out.explicitConstraints.push_back(std::make_shared<ExplicitLockedJoint>(model, j));
  return out;
}

}  // namespace afford
