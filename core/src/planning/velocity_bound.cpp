#include "afford/planning/velocity_bound.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <variant>

#include "afford/model/configuration.hpp"

namespace afford {
namespace {

// Largest |M.act(x)| over the corners of the box c ± h (the norm is convex, so its maximum
// over the box, which contains the shape, is at a corner).
double boxRadius(const SE3& M, const Vector3& c, const Vector3& h) {
  double r = 0.0;
  for (int k = 0; k < 8; ++k) {
    const Vector3 x(c.x() + (k & 1 ? h.x() : -h.x()), c.y() + (k & 2 ? h.y() : -h.y()),
                    c.z() + (k & 4 ? h.z() : -h.z()));
    r = std::max(r, M.act(x).norm());
  }
  return r;
}

double shapeRadius(const GeometryObject& g) {
  struct Visitor {
    const GeometryObject& g;
    double operator()(const Box& b) const {
      return boxRadius(g.placement, Vector3::Zero(), 0.5 * b.size.cwiseAbs());
    }
    double operator()(const Cylinder& c) const {
      return boxRadius(g.placement, Vector3::Zero(),
                       Vector3(c.radius, c.radius, 0.5 * c.length).cwiseAbs());
    }
    double operator()(const Sphere& s) const { return g.placement.t.norm() + std::abs(s.radius); }
    double operator()(const MeshShape& m) const {
      if (!m.mesh || m.mesh->vertices.empty())
        throw std::invalid_argument("BodyVelocityBounds: collision geometry '" + g.name +
                                    "' has a mesh without vertices");
      double r = 0.0;
      for (const Vector3& v : m.mesh->vertices) r = std::max(r, g.placement.act(v).norm());
      return r;
    }
  };
  return std::visit(Visitor{g}, g.shape);
}

// Velocity of a 1-DoF joint per unit s, mimic joints resolved.
double oneDofVelocity(const Model& model, const Joint& j, const Vector& v) {
  if (j.mimicMaster >= 0)
    return j.mimicMultiplier * oneDofVelocity(model, model.joints[j.mimicMaster], v);
  return v[j.idxV];
}

double boundOf(const Model& model, const Joint& j, int k, double fallback) {
  const double lo = model.lowerPositionLimit[j.idxQ + k], hi = model.upperPositionLimit[j.idxQ + k];
  if (!std::isfinite(lo) || !std::isfinite(hi)) return fallback;
  return std::max(std::abs(lo), std::abs(hi));
}

}  // namespace

BodyVelocityBounds::BodyVelocityBounds(std::shared_ptr<const Model> model)
    : model_(std::move(model)) {
  if (!model_) throw std::invalid_argument("BodyVelocityBounds: the model is null");
  for (const GeometryObject& g : model_->collisionGeometries) {
    radius_.push_back(shapeRadius(g));
    std::vector<JointIndex> chain;
    for (JointIndex k = g.parentJoint; k > 0; k = model_->joints[k].parent) chain.push_back(k);
    offset_.push_back(partialSize_);
    partialSize_ += static_cast<int>(chain.size()) + 1;
    chain_.push_back(std::move(chain));
  }
}

int BodyVelocityBounds::jointsBelowCommonAncestor(int g, int other) const {
  const auto& a = chain_.at(g);
  const auto& b = chain_.at(other);
  // Chains end at the root: compare from the top down.
  std::size_t common = 0;
  while (common < a.size() && common < b.size() &&
         a[a.size() - 1 - common] == b[b.size() - 1 - common])
    ++common;
  return static_cast<int>(a.size() - common);
}

void BodyVelocityBounds::compute(const Vector& qa, const Vector& v, Vector& bounds) const {
  SegmentVelocityBounds b;
  compute(qa, v, b);
  bounds = std::move(b.perGeometry);
}

void BodyVelocityBounds::compute(const Vector& qa, const Vector& v,
                                 SegmentVelocityBounds& out) const {
  const Model& m = *model_;
  if (qa.size() != m.nq || v.size() != m.nv) {
    std::ostringstream os;
    os << "BodyVelocityBounds::compute: sizes " << qa.size() << " and " << v.size()
       << ", expected nq = " << m.nq << " and nv = " << m.nv;
    throw std::invalid_argument(os.str());
  }
  const std::size_t nj = m.joints.size();
  // Per joint: |ν|, |ω| and τ (bound on the joint's own translation over the segment).
  std::vector<double> lin(nj, 0.0), ang(nj, 0.0), tau(nj, 0.0);
  Vector qb;
  bool haveQb = false;
  for (std::size_t i = 1; i < nj; ++i) {
    const Joint& j = m.joints[i];
    const double axis = j.axis.norm();
    switch (j.type) {
      case JointType::Revolute:
      case JointType::Continuous:
        ang[i] = std::abs(oneDofVelocity(m, j, v)) * axis;
        break;
      case JointType::Prismatic: {
        lin[i] = std::abs(oneDofVelocity(m, j, v)) * axis;
        if (!haveQb) {
          qb = integrate(m, qa, v);
          haveQb = true;
        }
        const double xa = jointValue(m, static_cast<JointIndex>(i), qa);
        const double xb = jointValue(m, static_cast<JointIndex>(i), qb);
        tau[i] = std::max(std::abs(xa), std::abs(xb)) * axis;
        break;
      }
      case JointType::Planar: {
        lin[i] = v.segment<2>(j.idxV).norm();
        ang[i] = std::abs(v[j.idxV + 2]);
        const double along = qa.segment<2>(j.idxQ).norm() + lin[i];
        const double bx = boundOf(m, j, 0, along), by = boundOf(m, j, 1, along);
        tau[i] = std::min(along, std::hypot(bx, by));
        break;
      }
      case JointType::Floating: {
        lin[i] = v.segment<3>(j.idxV).norm();
        ang[i] = v.segment<3>(j.idxV + 3).norm();
        const double along = qa.segment<3>(j.idxQ).norm() + lin[i];
        const Vector3 b(boundOf(m, j, 0, along), boundOf(m, j, 1, along), boundOf(m, j, 2, along));
        tau[i] = std::min(along, b.norm());
        break;
      }
      case JointType::Fixed:
        break;
    }
  }
  const int ng = static_cast<int>(m.collisionGeometries.size());
  out.perGeometry.setZero(ng);
  out.partial.assign(partialSize_, 0.0);
  for (int g = 0; g < ng; ++g) {
    double rho = radius_[g], V = 0.0;
    double* partial = out.partial.data() + offset_[g];
    int i = 0;
    for (JointIndex k : chain_[g]) {
      V += lin[k] + ang[k] * rho;
      partial[++i] = V;
      rho += m.joints[k].placement.t.norm() + tau[k];
    }
    out.perGeometry[g] = V;
  }
}

}  // namespace afford
