#include "afford/constraints/functions.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace afford {
namespace {

void setQuaternion(Vector& out, int i, const Matrix3& R) {
  Quaternion q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  out[i] = q.x();
  out[i + 1] = q.y();
  out[i + 2] = q.z();
  out[i + 3] = q.w();
}

SE3 placementOf(const Data& data, const AttachedFrame& f) {
  return data.oMi[f.joint] * f.placement;
}

// Rows (tx, ty, tz, rx, ry, rz) of d(ref1⁻¹ ref2): translation in ref1 axes, rotation in the
// right tangent of ref1_R_ref2 (see docs/constraints.md).
void relativeJacobian(const Model& model, Data& data, const AttachedFrame& f1,
                      const AttachedFrame& f2, Eigen::Ref<Matrix> J) {
  const SE3 M1 = placementOf(data, f1), M2 = placementOf(data, f2);
  Matrix6X J2;
  computeJointPointJacobian(model, data, f2.joint, f2.placement, ReferenceFrame::LocalWorldAligned,
                            J2);
  if (f1.joint == 0) {
    J.topRows<3>() = M1.R.transpose() * J2.topRows<3>();
    J.bottomRows<3>() = M2.R.transpose() * J2.bottomRows<3>();
    return;
  }
  Matrix6X J1;
  computeJointPointJacobian(model, data, f1.joint, f1.placement, ReferenceFrame::LocalWorldAligned,
                            J1);
  const Matrix3 S = skew(M2.t - M1.t);
  J.topRows<3>() = M1.R.transpose() * (J2.topRows<3>() - J1.topRows<3>() + S * J1.bottomRows<3>());
  J.bottomRows<3>() = M2.R.transpose() * (J2.bottomRows<3>() - J1.bottomRows<3>());
}

OutputSpace relativeSpace(RelativeTransformation::Part part) {
  OutputSpace s;
  if (part != RelativeTransformation::Part::Orientation) s.append(OutputFactor::Rn, 3);
  if (part != RelativeTransformation::Part::Position) s.append(OutputFactor::SO3);
  return s;
}

OutputSpace jointSpace(const Model& model, JointIndex j) {
  const Joint& jt = model.joints.at(j);
  if (jt.nv == 0) throw std::invalid_argument("joint '" + jt.name + "' has no configuration");
  OutputSpace s;
  switch (jt.type) {
    case JointType::Revolute:
    case JointType::Prismatic:
      s.append(OutputFactor::Rn, 1);
      break;
    case JointType::Continuous:
      s.append(OutputFactor::SO2);
      break;
    case JointType::Planar:
      s.append(OutputFactor::SE2);
      break;
    case JointType::Floating:
      s.append(OutputFactor::SE3);
      break;
    case JointType::Fixed:
      throw std::invalid_argument("joint '" + jt.name + "' is fixed");
  }
  return s;
}

OutputSpace placementSpace() {
  OutputSpace s;
  s.append(OutputFactor::Rn, 3).append(OutputFactor::SO3).append(OutputFactor::Rn, 2);
  return s;
}

}  // namespace

AttachedFrame AttachedFrame::of(const Model& model, FrameIndex frame, const SE3& offset) {
  const Frame& f = model.frames.at(frame);
  return AttachedFrame{f.parentJoint, f.placement * offset};
}

AttachedFrame AttachedFrame::of(const Model& model, const std::string& frame, const SE3& offset) {
  return of(model, model.frameIndex(frame), offset);
}

// ---------------------------------------------------------------------------------------------

RelativeTransformation::RelativeTransformation(std::string name, AttachedFrame frame1,
                                               AttachedFrame frame2, Part part)
    : DifferentiableFunction(std::move(name), relativeSpace(part)),
      f1_(frame1),
      f2_(frame2),
      part_(part) {}

void RelativeTransformation::doValue(const Model&, Data& data, const Vector&, Vector& out) const {
  const SE3 M = placementOf(data, f1_).inverse() * placementOf(data, f2_);
  out.resize(outputSpace().nq());
  switch (part_) {
    case Part::Full:
      out.head<3>() = M.t;
      setQuaternion(out, 3, M.R);
      break;
    case Part::Position:
      out = M.t;
      break;
    case Part::Orientation:
      setQuaternion(out, 0, M.R);
      break;
  }
}

void RelativeTransformation::doJacobian(const Model& model, Data& data, const Vector&,
                                        Matrix& J) const {
  if (part_ == Part::Full) {
    J.resize(6, model.nv);
    relativeJacobian(model, data, f1_, f2_, J);
    return;
  }
  Matrix J6(6, model.nv);
  relativeJacobian(model, data, f1_, f2_, J6);
  J = part_ == Part::Position ? Matrix(J6.topRows<3>()) : Matrix(J6.bottomRows<3>());
}

// ---------------------------------------------------------------------------------------------

JointValue::JointValue(const Model& model, JointIndex joint)
    : DifferentiableFunction(model.joints.at(joint).name, jointSpace(model, joint)),
      joint_(joint),
      idxQ_(model.joints[joint].idxQ),
      nq_(model.joints[joint].nq),
      idxV_(model.joints[joint].idxV),
      nv_(model.joints[joint].nv) {}

std::optional<double> JointValue::hessianBound() const {
  // R^n and SO(2): the error is affine in the tangent coordinates.
  const OutputFactor f = outputSpace().segments().front().factor;
  if (f == OutputFactor::Rn || f == OutputFactor::SO2) return 0.0;
  return std::nullopt;
}

void JointValue::doValue(const Model&, Data&, const Vector& q, Vector& out) const {
  out = q.segment(idxQ_, nq_);
}

void JointValue::doJacobian(const Model& model, Data&, const Vector&, Matrix& J) const {
  J.setZero(nv_, model.nv);
  J.block(0, idxV_, nv_, nv_).setIdentity();
}

// ---------------------------------------------------------------------------------------------

namespace {

ContactPlacement::Polygon makePolygon(const Model& model, const ContactAnnotation& c,
                                      const std::vector<int>& idx, bool flip) {
  const std::string what = "contact '" + c.name + "'";
  if (idx.size() < 3) throw std::invalid_argument(what + ": a polygon needs three points");
  std::vector<Vector3> p;
  for (int i : idx) {
    if (i < 0 || i >= static_cast<int>(c.points.size()))
      throw std::invalid_argument(what + ": point index " + std::to_string(i) + " out of range");
    p.push_back(c.points[i]);
  }
  Vector3 centroid = Vector3::Zero(), normal = Vector3::Zero();
  for (std::size_t k = 0; k < p.size(); ++k) {
    centroid += p[k];
    normal += p[k].cross(p[(k + 1) % p.size()]);  // Newell
  }
  centroid /= static_cast<double>(p.size());
  if (normal.norm() < 1e-12) throw std::invalid_argument(what + ": degenerate polygon");
  normal.normalize();
  Vector3 x = p[1] - p[0];
  x -= x.dot(normal) * normal;
  if (x.norm() < 1e-12) throw std::invalid_argument(what + ": degenerate first edge");
  x.normalize();
  Matrix3 R;
  R.col(0) = x;
  R.col(1) = normal.cross(x);
  R.col(2) = normal;
  SE3 linkMpoly(R, centroid);
  ContactPlacement::Polygon out;
  for (const Vector3& v : p) out.vertices.push_back(linkMpoly.actInv(v).head<2>());
  if (flip) linkMpoly = linkMpoly * SE3(exp3(M_PI * Vector3::UnitX()), Vector3::Zero());
  out.frame = AttachedFrame::of(model, c.link, linkMpoly);
  // The parameter frame: same plane and normal, a placement independent of the polygon.
  Vector3 px = Vector3::UnitX() - normal.x() * normal;
  if (px.norm() < 1e-6) px = Vector3::UnitY() - normal.y() * normal;
  px.normalize();
  Matrix3 Rp;
  Rp.col(0) = px;
  Rp.col(1) = normal.cross(px);
  Rp.col(2) = normal;
  out.parameterFrame = AttachedFrame::of(model, c.link, SE3(Rp, centroid.dot(normal) * normal));
  return out;
}

}  // namespace

ContactPlacement::ContactPlacement(std::string name, const Model& model,
                                   const ContactAnnotation& object,
                                   const std::vector<ContactAnnotation>& supports, double margin,
                                   double lift)
    : ContactPlacement(std::move(name), model, std::vector<ContactAnnotation>{object}, supports,
                       margin, lift) {}

ContactPlacement::ContactPlacement(std::string name, const Model& model,
                                   const std::vector<ContactAnnotation>& objects,
                                   const std::vector<ContactAnnotation>& supports, double margin,
                                   double lift)
    : ContactPlacement(std::move(name), model, objects, supports, margin,
                       std::vector<double>(objects.size(), lift)) {}

ContactPlacement::ContactPlacement(std::string name, const Model& model,
                                   const std::vector<ContactAnnotation>& objects,
                                   const std::vector<ContactAnnotation>& supports, double margin,
                                   const std::vector<double>& lifts)
    : DifferentiableFunction(std::move(name), placementSpace()), margin_(margin) {
  if (lifts.size() != objects.size())
    throw std::invalid_argument("placement '" + this->name() +
                                "': " + std::to_string(lifts.size()) + " lifts for " +
                                std::to_string(objects.size()) + " object contacts");
  std::string names;
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const ContactAnnotation& object = objects[k];
    if (!std::isfinite(lifts[k]))
      throw std::invalid_argument("placement '" + this->name() + "': the lift of contact '" +
                                  object.name + "' is not finite");
    names += (names.empty() ? "" : ", ") + object.name;
    for (const auto& poly : object.polygons) {
      object_.push_back(makePolygon(model, object, poly, true));
      object_.back().lift = lifts[k];
    }
  }
  for (const auto& s : supports)
    for (const auto& poly : s.polygons) supports_.push_back(makePolygon(model, s, poly, false));
  if (object_.empty()) throw std::invalid_argument("contact '" + names + "' has no polygon");
  if (supports_.empty())
    throw std::invalid_argument("placement of '" + names + "': no support polygon");
  // Surfaces: object polygons of one link with the same normal are one face; support polygons
  // sharing a parameter frame (one link, one normal) are one support surface.
  auto group = [](std::vector<Polygon>& polygons, auto same) {
    int groups = 0;
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      polygons[i].surface = -1;
      for (std::size_t j = 0; j < i && polygons[i].surface < 0; ++j)
        if (same(polygons[i], polygons[j])) polygons[i].surface = polygons[j].surface;
      if (polygons[i].surface < 0) polygons[i].surface = groups++;
    }
    return groups;
  };
  group(object_, [](const Polygon& a, const Polygon& b) {
    return a.frame.joint == b.frame.joint &&
           a.frame.placement.R.col(2).isApprox(b.frame.placement.R.col(2), 1e-9);
  });
  supportSurfaces_ = group(supports_, [](const Polygon& a, const Polygon& b) {
    return a.parameterFrame.joint == b.parameterFrame.joint &&
           a.parameterFrame.placement.isApprox(b.parameterFrame.placement, 1e-9);
  });
}

int ContactPlacement::surfacePair(int objectPolygon, int supportPolygon) const {
  return object_.at(objectPolygon).surface * supportSurfaces_ +
         supports_.at(supportPolygon).surface;
}

double ContactPlacement::insideValue(const Polygon& s, const Eigen::Vector2d& p, int* edge) const {
  double best = -std::numeric_limits<double>::infinity();
  const std::size_t n = s.vertices.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d e = s.vertices[(k + 1) % n] - s.vertices[k];
    const Eigen::Vector2d nrm = Eigen::Vector2d(e.y(), -e.x()).normalized();
    const double d = nrm.dot(p - s.vertices[k]);
    if (d > best) {
      best = d;
      if (edge) *edge = static_cast<int>(k);
    }
  }
  return best;
}

std::pair<int, int> ContactPlacement::selectPair(const Data& data) const {
  std::pair<int, int> best{0, 0};
  double bestCost = std::numeric_limits<double>::infinity();
  for (std::size_t o = 0; o < object_.size(); ++o) {
    const SE3 Mo = placementOf(data, object_[o].frame);
    for (std::size_t s = 0; s < supports_.size(); ++s) {
      const SE3 Ms = placementOf(data, supports_[s].frame);
      const Vector3 p = Ms.actInv(Mo.t);
      const double out = insideValue(supports_[s], p.head<2>(), nullptr);
      const double cost = std::abs(p.z() - object_[o].lift) + std::max(0.0, out) +
                          0.1 * (1.0 - Ms.R.col(2).dot(Mo.R.col(2))) + 0.1 * (1.0 - Ms.R(2, 2));
      if (cost < bestCost) {
        bestCost = cost;
        best = {static_cast<int>(o), static_cast<int>(s)};
      }
    }
  }
  return best;
}

void ContactPlacement::doValue(const Model&, Data& data, const Vector&, Vector& out) const {
  const auto [o, s] = selectPair(data);
  const SE3 oMobject = placementOf(data, object_[o].frame);
  const SE3 Mp = placementOf(data, supports_[s].parameterFrame).inverse() * oMobject;
  const SE3 M = placementOf(data, supports_[s].frame).inverse() * oMobject;
  out.resize(9);
  out.head<3>() = Mp.t;  // Mp.t.z() == M.t.z(): both frames lie in the support's plane
  out[2] -= object_[o].lift;
  setQuaternion(out, 3, Mp.R);
  out[7] = insideValue(supports_[s], M.t.head<2>(), nullptr) + margin_;
  out[8] = surfacePair(o, s);
}

void ContactPlacement::doJacobian(const Model& model, Data& data, const Vector&, Matrix& J) const {
  const auto [o, s] = selectPair(data);
  J.setZero(8, model.nv);  // row kSurface is piecewise constant: zero
  relativeJacobian(model, data, supports_[s].parameterFrame, object_[o].frame, J.topRows<6>());
  Matrix6X Jpoly(6, model.nv);
  relativeJacobian(model, data, supports_[s].frame, object_[o].frame, Jpoly);
  const SE3 M =
      placementOf(data, supports_[s].frame).inverse() * placementOf(data, object_[o].frame);
  int k = 0;
  insideValue(supports_[s], M.t.head<2>(), &k);
  const auto& v = supports_[s].vertices;
  const Eigen::Vector2d e = v[(k + 1) % v.size()] - v[k];
  const Eigen::Vector2d nrm = Eigen::Vector2d(e.y(), -e.x()).normalized();
  J.row(6) = nrm.x() * Jpoly.row(0) + nrm.y() * Jpoly.row(1);
}

}  // namespace afford
