#include "afford/model/kinematics.hpp"

#include <cassert>
#include <cmath>

#include "afford/model/configuration.hpp"

namespace afford {
namespace {

// Rotation of angle (c, s) about a unit axis: R = I + s K + (1 - c) K^2.
Matrix3 axisRotation(const Vector3& a, double c, double s) {
  const double t = 1.0 - c;
  Matrix3 R;
  R << c + t * a.x() * a.x(), t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), c + t * a.y() * a.y(), t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), c + t * a.z() * a.z();
  return R;
}

SE3 jointMotion(const Model& model, const Joint& j, const Vector& q) {
  switch (j.type) {
    case JointType::Revolute: {
      const double x = j.mimicMaster >= 0
                           ? jointValue(model, j.mimicMaster, q) * j.mimicMultiplier + j.mimicOffset
                           : q[j.idxQ];
      return SE3(axisRotation(j.axis, std::cos(x), std::sin(x)), Vector3::Zero());
    }
    case JointType::Continuous:
      if (j.mimicMaster >= 0) {
        const double x = jointValue(model, j.mimicMaster, q) * j.mimicMultiplier + j.mimicOffset;
        return SE3(axisRotation(j.axis, std::cos(x), std::sin(x)), Vector3::Zero());
      }
      return SE3(axisRotation(j.axis, q[j.idxQ], q[j.idxQ + 1]), Vector3::Zero());
    case JointType::Prismatic: {
      const double x = j.mimicMaster >= 0
                           ? jointValue(model, j.mimicMaster, q) * j.mimicMultiplier + j.mimicOffset
                           : q[j.idxQ];
      return SE3(Matrix3::Identity(), x * j.axis);
    }
    case JointType::Planar: {
      const int i = j.idxQ;
      Matrix3 R = Matrix3::Identity();
      R(0, 0) = q[i + 2];
      R(0, 1) = -q[i + 3];
      R(1, 0) = q[i + 3];
      R(1, 1) = q[i + 2];
      return SE3(R, Vector3(q[i], q[i + 1], 0.0));
    }
    case JointType::Floating: {
      const int i = j.idxQ;
      const Quaternion quat(q[i + 6], q[i + 3], q[i + 4], q[i + 5]);
      return SE3(quat.toRotationMatrix(), Vector3(q[i], q[i + 1], q[i + 2]));
    }
    case JointType::Fixed:
      break;
  }
  return SE3();
}

}  // namespace

void forwardKinematics(const Model& model, Data& data, const Vector& q) {
  assert(q.size() == model.nq);
  assert(data.oMi.size() == model.joints.size());
  data.oMi[0] = SE3();
  const std::size_t n = model.joints.size();
  for (std::size_t i = 1; i < n; ++i) {
    const Joint& j = model.joints[i];
    data.oMi[i] = data.oMi[j.parent] * j.placement * jointMotion(model, j, q);
  }
}

void updateFramePlacements(const Model& model, Data& data) {
  const std::size_t n = model.frames.size();
  for (std::size_t f = 0; f < n; ++f) {
    const Frame& fr = model.frames[f];
    data.oMf[f] = data.oMi[fr.parentJoint] * fr.placement;
  }
}

void framesForwardKinematics(const Model& model, Data& data, const Vector& q) {
  forwardKinematics(model, data, q);
  updateFramePlacements(model, data);
}

SE3 framePlacement(const Model& model, const Data& data, FrameIndex frame) {
  const Frame& fr = model.frames[frame];
  return data.oMi[fr.parentJoint] * fr.placement;
}

void computeJointPointJacobian(const Model& model, Data& data, JointIndex joint,
                               const SE3& jointMpoint, ReferenceFrame reference, Matrix6X& J) {
  J.setZero(6, model.nv);
  // Spatial (world) columns: Ad(world_M_k) S_k for every joint k supporting `joint`.
  for (JointIndex k = joint; k > 0; k = model.joints[k].parent) {
    const Joint& jk = model.joints[k];
    const SE3& M = data.oMi[k];
    int col = jk.idxV;
    double scale = 1.0;
    if (jk.mimicMaster >= 0) {
      col = model.joints[jk.mimicMaster].idxV;
      scale = jk.mimicMultiplier;
    }
    switch (jk.type) {
      case JointType::Revolute:
      case JointType::Continuous: {
        const Vector3 w = M.R * jk.axis;
        J.block<3, 1>(0, col) += scale * M.t.cross(w);
        J.block<3, 1>(3, col) += scale * w;
        break;
      }
      case JointType::Prismatic:
        J.block<3, 1>(0, col) += scale * (M.R * jk.axis);
        break;
      case JointType::Planar: {
        J.block<3, 1>(0, col) = M.R.col(0);
        J.block<3, 1>(0, col + 1) = M.R.col(1);
        const Vector3 w = M.R.col(2);
        J.block<3, 1>(0, col + 2) = M.t.cross(w);
        J.block<3, 1>(3, col + 2) = w;
        break;
      }
      case JointType::Floating: {
        J.block<3, 3>(0, col) = M.R;
        J.block<3, 3>(3, col + 3) = M.R;
        J.block<3, 3>(0, col + 3) = skew(M.t) * M.R;
        break;
      }
      case JointType::Fixed:
        break;
    }
  }
  if (reference == ReferenceFrame::World) return;
  const SE3 oMp = data.oMi[joint] * jointMpoint;
  // Velocity of the point: v_O + w x p = v_O - p x w.
  J.topRows<3>() -= skew(oMp.t) * J.bottomRows<3>();
  if (reference == ReferenceFrame::Local) {
    J.topRows<3>() = oMp.R.transpose() * J.topRows<3>();
    J.bottomRows<3>() = oMp.R.transpose() * J.bottomRows<3>();
  }
}

void computeFrameJacobian(const Model& model, Data& data, FrameIndex frame,
                          ReferenceFrame reference, Matrix6X& J) {
  const Frame& fr = model.frames[frame];
  computeJointPointJacobian(model, data, fr.parentJoint, fr.placement, reference, J);
}

}  // namespace afford
