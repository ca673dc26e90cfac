// Reference dynamics: CRBA mass matrix, gravity torques, point Jacobians and RNEA, all in world
// coordinates (Featherstone 2008; see reference_dynamics.hpp for the section map).
#include "reference/dynamics/reference_dynamics.hpp"

#include <algorithm>
#include <cassert>
#include <memory>
#include <stdexcept>
#include <string>

#include "sca/kinematics.hpp"
#include "src/registry.hpp"

namespace sca::reference {
namespace {

// Spatial cross products in Plücker coordinates (Featherstone Ch. 2, crm / crf):
//   v x m  = [w x m_w ; w x m_v + v x m_w]   (motion by motion, crm)
//   v x* f = [w x n + v x f ; w x f]          (force by motion, crf)
Motion crossMotion(const Motion& v, const Motion& m) {
  return {v.angular.cross(m.angular), v.angular.cross(m.linear) + v.linear.cross(m.angular)};
}
Force crossForce(const Motion& v, const Force& f) {
  return {v.angular.cross(f.moment) + v.linear.cross(f.force), v.angular.cross(f.force)};
}
Motion operator+(const Motion& a, const Motion& b) { return {a.angular + b.angular, a.linear + b.linear}; }
Motion operator*(const Motion& m, double s) { return {m.angular * s, m.linear * s}; }
Force operator+(const Force& a, const Force& b) { return {a.moment + b.moment, a.force + b.force}; }

/// Inertia of a link about O in world coordinates from its COM form in the link frame
/// (Featherstone Ch. 2, rigid-body inertia; parallel-axis theorem): Ibar_O = R Ic R^T + m (c.c 1 - c c^T).
SpatialInertia worldInertia(const Inertia& inertia, const Eigen::Isometry3d& X_WL) {
  const Eigen::Matrix3d& R = X_WL.linear();
  const Eigen::Vector3d c = X_WL * inertia.p_L_com;
  SpatialInertia I;
  I.mass = inertia.mass;
  I.h = inertia.mass * c;
  I.I_O.noalias() = R * inertia.I_com_L * R.transpose();
  I.I_O.diagonal().array() += inertia.mass * c.squaredNorm();
  I.I_O.noalias() -= inertia.mass * c * c.transpose();
  return I;
}

}  // namespace

ReferenceDynamics::ReferenceDynamics(const Model& model)
    : kinematics_(model.kinematics),
      gravity_W_(model.params.gravity_W),
      X_WL_(kinematics_.links.size(), Eigen::Isometry3d::Identity()),
      I_body_(kinematics_.links.size()),
      I_comp_(kinematics_.links.size()),
      v_(kinematics_.links.size()),
      a_(kinematics_.links.size()),
      f_(kinematics_.links.size()),
      link_of_dof_(kinematics_.dof(), kNoIndex),
      lambda_(kinematics_.dof(), -1),
      S_(kinematics_.dof()),
      dof_above_link_(kinematics_.links.size(), -1) {
  // The parent array λ of the movable joints (Featherstone §4.1, "λ(i)"): the nearest movable
  // joint above a joint's parent link. Fixed joints are skipped, their links keep the dof above.
  for (const Joint& joint : kinematics_.joints) {
    if (joint.q_index == kNoIndex) {
      dof_above_link_[joint.child_link] = dof_above_link_[joint.parent_link];
      continue;
    }
    link_of_dof_[joint.q_index] = joint.child_link;
    lambda_[joint.q_index] = dof_above_link_[joint.parent_link];
    dof_above_link_[joint.child_link] = joint.q_index;
  }
  computeLinkPoses(model, Eigen::VectorXd::Zero(kinematics_.dof()), X_WL_);
  setConfiguration(Eigen::VectorXd::Zero(kinematics_.dof()), std::vector<Eigen::Isometry3d>(X_WL_));
}

void ReferenceDynamics::setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                         std::span<const Eigen::Isometry3d> X_WL) {
  assert(q.size() == kinematics_.dof() && X_WL.size() == X_WL_.size() &&
         "DynamicsBackend::setConfiguration: q.size() == dof, X_WL.size() == links");
  (void)q;  // the poses (2) carry the configuration: forward kinematics ran once, in the caller
  std::copy(X_WL.begin(), X_WL.end(), X_WL_.begin());
  I_body_[0] = worldInertia(kinematics_.links[0].inertia, X_WL_[0]);
  for (const Joint& joint : kinematics_.joints) {
    const Eigen::Isometry3d& X_WLc = X_WL_[joint.child_link];
    // The joint axis in W: the child frame L is the joint frame J moved along / about axis_J,
    // which that motion leaves fixed, so axis_W = R_WL axis_J.
    const Eigen::Vector3d axis_W = X_WLc.linear() * joint.axis_J;
    switch (joint.type) {
      case JointType::kRevolute:
        // Revolute joint about the line through the joint origin p_WJ = p_WL along axis_W
        // (Featherstone Ch. 4, joint models, in W): S = [a; p x a], the velocity of the body
        // point at O being a x (O - p).
        S_[joint.q_index] = {axis_W, X_WLc.translation().cross(axis_W)};
        break;
      case JointType::kPrismatic: S_[joint.q_index] = {Eigen::Vector3d::Zero(), axis_W}; break;  // S = [0; a]
      case JointType::kFixed: break;
    }
    I_body_[joint.child_link] = worldInertia(kinematics_.links[joint.child_link].inertia, X_WLc);
  }
  // Composite inertias I^c_i = I_i + sum of the children's I^c (§6.2, Table 6.2 first loop).
  // In absolute coordinates the sum needs no transform.
  for (std::size_t k = 0; k < I_comp_.size(); ++k) I_comp_[k] = I_body_[k];
  for (auto joint = kinematics_.joints.rbegin(); joint != kinematics_.joints.rend(); ++joint)
    I_comp_[joint->parent_link] += I_comp_[joint->child_link];
}

void ReferenceDynamics::massMatrix(Eigen::Ref<Eigen::MatrixXd> M) {
  // CRBA (Featherstone §6.2, Table 6.2): F = I^c_i S_i, H_ii = S_i^T F, and H_ij = H_ji = S_j^T F
  // for every j on the support path of i (j = λ(i), λ(λ(i)), ...). Other entries are zero.  (18)
  M.setZero();
  for (std::int32_t i = kinematics_.dof() - 1; i >= 0; --i) {
    const Force F = I_comp_[link_of_dof_[i]] * S_[i];
    M(i, i) = dot(S_[i], F);
    for (std::int32_t j = lambda_[i]; j != -1; j = lambda_[j]) {
      const double H_ij = dot(S_[j], F);
      M(i, j) = H_ij;
      M(j, i) = H_ij;
    }
  }
}

void ReferenceDynamics::gravityTorques(Eigen::Ref<Eigen::VectorXd> g) {
  // RNEA with qd = qdd = 0 (§5.3) collapses onto the composite inertias: gravity enters as the
  // fictitious base acceleration a_0 = [0; -g_W] (§5.3), every body then has a_i = a_0, and the
  // force transmitted across joint i is I^c_i a_0. So g_i = S_i^T I^c_i a_0 = dV/dq_i.  (10), (32)
  const Motion a_0{Eigen::Vector3d::Zero(), -gravity_W_};
  for (std::int32_t i = 0; i < kinematics_.dof(); ++i) g[i] = dot(S_[i], I_comp_[link_of_dof_[i]] * a_0);
}

void ReferenceDynamics::pointJacobian(LinkIndex link, const Eigen::Vector3d& p_L,
                                      Eigen::Ref<Eigen::Matrix3Xd> J_W) {
  // Column i of J_x (19) is the velocity of the point p_W due to unit qd_i: for the spatial
  // motion S_i = [w; v_O], p_dot = v_O + w x p_W (Ch. 2). Only the support path contributes.
  J_W.setZero();
  const Eigen::Vector3d p_W = X_WL_[link] * p_L;
  for (std::int32_t i = dof_above_link_[link]; i != -1; i = lambda_[i])
    J_W.col(i) = S_[i].linear + S_[i].angular.cross(p_W);
}

void ReferenceDynamics::inverseDynamics(const Eigen::Ref<const Eigen::VectorXd>& qd,
                                        const Eigen::Ref<const Eigen::VectorXd>& qdd,
                                        Eigen::Ref<Eigen::VectorXd> tau) {
  // RNEA (Featherstone §5.3, Table 5.1) in absolute coordinates. S_i is fixed in body i, so
  // d/dt S_i = v_i x S_i and the velocity-product term of a_i is v_i x (S_i qd_i).
  v_[0] = Motion{};
  a_[0] = Motion{Eigen::Vector3d::Zero(), -gravity_W_};  // gravity as base acceleration (§5.3)
  f_[0] = Force{};
  for (const Joint& joint : kinematics_.joints) {
    const LinkIndex p = joint.parent_link, c = joint.child_link;
    if (joint.q_index == kNoIndex) {
      v_[c] = v_[p];
      a_[c] = a_[p];
    } else {
      const Motion& S = S_[joint.q_index];
      const Motion v_J = S * qd[joint.q_index];
      v_[c] = v_[p] + v_J;
      a_[c] = a_[p] + S * qdd[joint.q_index] + crossMotion(v_[c], v_J);
    }
    f_[c] = I_body_[c] * a_[c] + crossForce(v_[c], I_body_[c] * v_[c]);
  }
  for (auto joint = kinematics_.joints.rbegin(); joint != kinematics_.joints.rend(); ++joint) {
    if (joint->q_index != kNoIndex) tau[joint->q_index] = dot(S_[joint->q_index], f_[joint->child_link]);
    f_[joint->parent_link] = f_[joint->parent_link] + f_[joint->child_link];
  }
}

namespace {
const detail::DynamicsRegistry::Registrar kReg{
    "reference",
    "CRBA mass matrix, composite-inertia gravity, support-path Jacobians, RNEA (Featherstone "
    "2008) in world coordinates; allocation-free",
    [](const Model& m) -> std::unique_ptr<DynamicsBackend> { return std::make_unique<ReferenceDynamics>(m); }};
}  // namespace

}  // namespace sca::reference
