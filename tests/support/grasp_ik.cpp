#include "grasp_ik.hpp"

#include <Eigen/Dense>
#include <algorithm>

#include "afford/model/configuration.hpp"

namespace afford::test {
namespace {

// parentJoint_M_annotation for an annotation on `link`.
std::pair<JointIndex, SE3> onJoint(const Model& model, const std::string& link,
                                   const SE3& linkMannotation) {
  const Frame& f = model.frames.at(model.frameIndex(link));
  return {f.parentJoint, f.placement * linkMannotation};
}

}  // namespace

SE3 gripperPlacement(const Model& model, const Data& data, const GripperAnnotation& gripper) {
  const auto [joint, jointMgripper] = onJoint(model, gripper.link, gripper.position);
  return data.oMi[joint] * jointMgripper;
}

SE3 handlePlacement(const Model& model, const Data& data, const HandleAnnotation& handle) {
  const auto [joint, jointMhandle] = onJoint(model, handle.link, handle.position);
  return data.oMi[joint] * jointMhandle;
}

std::vector<int> gripperChainDofs(const Model& model, const GripperAnnotation& gripper) {
  const JointIndex tip = model.frames.at(model.frameIndex(gripper.link)).parentJoint;
  const int part = model.joints[tip].part;
  std::vector<int> dofs;
  for (JointIndex k = tip; k > 0; k = model.joints[k].parent) {
    const Joint& j = model.joints[k];
    if (j.part != part || j.nv != 1 || j.mimicMaster >= 0) continue;
    if (j.type != JointType::Revolute && j.type != JointType::Prismatic) continue;
    dofs.push_back(j.idxV);
  }
  std::reverse(dofs.begin(), dofs.end());
  return dofs;
}

std::optional<Vector> solveGraspIk(const Model& model, const GripperAnnotation& gripper,
                                   const SE3& target, const DofMask& mask, const Vector& q0,
                                   std::mt19937_64& rng,
                                   const std::function<bool(const Vector&)>& accept,
                                   const GraspIkOptions& options) {
  const std::vector<int> dofs = gripperChainDofs(model, gripper);
  const auto [joint, jointMgripper] = onJoint(model, gripper.link, gripper.position);
  std::vector<int> rows;
  for (int r = 0; r < 6; ++r)
    if (mask[r]) rows.push_back(r);
  const int m = static_cast<int>(rows.size()), n = static_cast<int>(dofs.size());
  if (n == 0) return std::nullopt;

  Data data(model);
  Matrix6X J(6, model.nv);
  Eigen::MatrixXd Jm(m, n);
  Eigen::VectorXd em(m);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int start = 0; start < options.maxStarts; ++start) {
    Vector q = q0;
    if (start > 0)
      for (int v : dofs) {
        // 1-DoF joints: configuration and velocity indices are the same joint's.
        const int iq = model.joints[model.jointOfV[v]].idxQ;
        const double lo = model.lowerPositionLimit[iq], hi = model.upperPositionLimit[iq];
        q[iq] = lo + (hi - lo) * unit(rng);
      }
    for (int it = 0; it < options.maxIterations; ++it) {
      forwardKinematics(model, data, q);
      const SE3 tMg = target.inverse() * (data.oMi[joint] * jointMgripper);
      const Vector6 e = log6(tMg);
      for (int r = 0; r < m; ++r) em[r] = e[rows[r]];
      if (em.norm() <= options.tolerance) {
        if (withinBounds(model, q) && accept(q)) return q;
        break;
      }
      computeJointPointJacobian(model, data, joint, jointMgripper, ReferenceFrame::Local, J);
      const Matrix6 Jlog = Jlog6(tMg);
      for (int c = 0; c < n; ++c) {
        const Vector6 col = Jlog * J.col(dofs[c]);
        for (int r = 0; r < m; ++r) Jm(r, c) = col[rows[r]];
      }
      const Eigen::MatrixXd A =
          Jm * Jm.transpose() + options.damping * Eigen::MatrixXd::Identity(m, m);
      Eigen::VectorXd dq = -Jm.transpose() * A.ldlt().solve(em);
      const double largest = dq.cwiseAbs().maxCoeff();
      if (largest > options.maxStep) dq *= options.maxStep / largest;
      Vector v = Vector::Zero(model.nv);
      for (int c = 0; c < n; ++c) v[dofs[c]] = dq[c];
      q = integrate(model, q, v);
      clampToBounds(model, q);
    }
  }
  return std::nullopt;
}

}  // namespace afford::test
