// Forward kinematics (2), shared by every implementation: one depth-first pass over the tree.
#include "sca/kinematics.hpp"

namespace sca {

Eigen::Isometry3d jointMotion(const Joint& joint, double q) {
  Eigen::Isometry3d X_JL = Eigen::Isometry3d::Identity();
  switch (joint.type) {
    case JointType::kRevolute: X_JL.linear() = Eigen::AngleAxisd(q, joint.axis_J).toRotationMatrix(); break;
    case JointType::kPrismatic: X_JL.translation() = q * joint.axis_J; break;
    case JointType::kFixed: break;
  }
  return X_JL;
}

void computeLinkPoses(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                      std::span<Eigen::Isometry3d> X_WL) {
  const Kinematics& k = model.kinematics;
  X_WL[0].setIdentity();
  // Depth-first order: the parent link's pose is always computed before its child's.
  for (const Joint& joint : k.joints) {
    const double q_j = joint.q_index == kNoIndex ? 0.0 : q[joint.q_index];
    X_WL[joint.child_link] = X_WL[joint.parent_link] * joint.X_PJ * jointMotion(joint, q_j);
  }
}

}  // namespace sca

// setDynamicsConfiguration: the one function here that needs the dynamics interface.
#include "sca/dynamics.hpp"

namespace sca {

void setDynamicsConfiguration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                              std::span<Eigen::Isometry3d> X_WL, DynamicsBackend& dynamics) {
  computeLinkPoses(model, q, X_WL);  // (2)
  dynamics.setConfiguration(q, X_WL);
}

}  // namespace sca
