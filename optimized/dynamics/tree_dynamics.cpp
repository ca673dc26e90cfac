// Optimized dynamics: merged bodies, CRBA + L^T L + g in one pass (see tree_dynamics.hpp).
#include "optimized/dynamics/tree_dynamics.hpp"

#include <cmath>

namespace sca::optimized {

TreeDynamics::TreeDynamics(const Model& model) : dof_(model.dof()), gravity_W_(model.params.gravity_W) {
  const Kinematics& kin = model.kinematics;
  const std::size_t links = kin.links.size();
  // Bodies: per link the dof of the nearest movable joint at or above it and the link's pose in
  // that body's frame B (a product of fixed joint origins). Parents precede children (model.hpp).
  std::vector<std::int32_t> dof_above(links, -1);
  std::vector<Eigen::Isometry3d> X_BL(links, Eigen::Isometry3d::Identity());
  bodies_.resize(static_cast<std::size_t>(dof_));
  lambda_.assign(static_cast<std::size_t>(dof_), -1);
  for (const Joint& joint : kin.joints) {
    const LinkIndex c = joint.child_link;
    if (joint.q_index == kNoIndex) {
      dof_above[c] = dof_above[joint.parent_link];
      X_BL[c] = X_BL[joint.parent_link] * joint.X_PJ;
      continue;
    }
    dof_above[c] = joint.q_index;
    lambda_[joint.q_index] = dof_above[joint.parent_link];
    Body& b = bodies_[joint.q_index];
    b.link = c;
    b.type = joint.type;
    b.axis_B = joint.axis_J;
    b.mass = 0.0;
    b.p_B_com.setZero();
    b.I_com_B.setZero();
  }
  // Merged inertia of each body in B: first moment and rotational inertia about B's origin
  // summed over its links (parallel-axis theorem), then moved to the merged COM.
  std::vector<Eigen::Vector3d> h_B(static_cast<std::size_t>(dof_), Eigen::Vector3d::Zero());
  std::vector<Eigen::Matrix3d> I_Bo(static_cast<std::size_t>(dof_), Eigen::Matrix3d::Zero());
  for (std::size_t l = 1; l < links; ++l) {
    const std::int32_t i = dof_above[l];
    if (i < 0) continue;  // welded to the fixed root: no effect on M or g
    const Inertia& in = kin.links[l].inertia;
    const Eigen::Matrix3d& R = X_BL[l].linear();
    const Eigen::Vector3d c = X_BL[l] * in.p_L_com;
    bodies_[i].mass += in.mass;
    h_B[i] += in.mass * c;
    I_Bo[i] += R * in.I_com_L * R.transpose() + in.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  for (std::int32_t i = 0; i < dof_; ++i) {
    Body& b = bodies_[i];
    if (b.mass > 0.0) b.p_B_com = h_B[i] / b.mass;
    const Eigen::Vector3d& c = b.p_B_com;
    b.I_com_B = I_Bo[i] - b.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  // Rows along the support paths.
  depth_.assign(static_cast<std::size_t>(dof_), 0);
  row_.assign(static_cast<std::size_t>(dof_) + 1, 0);
  for (std::int32_t k = 0; k < dof_; ++k) {
    depth_[k] = 1 + (lambda_[k] < 0 ? 0 : depth_[lambda_[k]]);
    row_[k] = static_cast<std::int32_t>(row_cols_.size());
    for (std::int32_t j = k; j != -1; j = lambda_[j]) row_cols_.push_back(j);
  }
  row_[dof_] = static_cast<std::int32_t>(row_cols_.size());
  link_path_.assign(links + 1, 0);
  for (std::size_t l = 0; l < links; ++l) {
    link_path_[l] = static_cast<std::int32_t>(path_.size());
    for (std::int32_t j = dof_above[l]; j != -1; j = lambda_[j]) path_.push_back(j);
  }
  link_path_[links] = static_cast<std::int32_t>(path_.size());
  S_.resize(static_cast<std::size_t>(dof_));
  I_comp_.resize(static_cast<std::size_t>(dof_));
  H_.assign(row_cols_.size(), 0.0);
  L_.assign(row_cols_.size(), 0.0);
  g_ = Eigen::VectorXd::Zero(dof_);
}

bool TreeDynamics::update(std::span<const Eigen::Isometry3d> X_WL) {
  // Motion subspaces and each body's own inertia about O, in W.
  for (std::int32_t k = 0; k < dof_; ++k) {
    const Body& b = bodies_[k];
    const Eigen::Isometry3d& X_WB = X_WL[b.link];
    const Eigen::Matrix3d& R = X_WB.linear();
    const Eigen::Vector3d axis_W = R * b.axis_B;  // the joint's rotation leaves its axis fixed
    if (b.type == JointType::kRevolute) S_[k] = {axis_W, X_WB.translation().cross(axis_W)};  // S = [a; p x a]
    else S_[k] = {Eigen::Vector3d::Zero(), axis_W};                                          // S = [0; a]
    // Featherstone Ch. 2, parallel-axis theorem: I_O = R Ic R^T + m (c.c 1 - c c^T), h = m c.
    const Eigen::Vector3d c = X_WB * b.p_B_com;
    SpatialInertia& I = I_comp_[k];
    I.mass = b.mass;
    I.h = b.mass * c;
    I.I_O.noalias() = R * b.I_com_B * R.transpose();
    I.I_O.diagonal().array() += b.mass * c.squaredNorm();
    I.I_O.noalias() -= b.mass * c * c.transpose();
  }
  std::fill(L_.begin(), L_.end(), 0.0);
  const Eigen::Vector3d minus_g = -gravity_W_;  // a_0 = [0; -g_W] (§5.3)
  for (std::int32_t k = dof_ - 1; k >= 0; --k) {
    // CRBA row k (§6.2): I^c_k is complete (every descendant has a higher index).  (18)
    const SpatialInertia& Ic = I_comp_[k];
    const Motion& S = S_[k];
    const Eigen::Vector3d F_n = Ic.I_O * S.angular + Ic.h.cross(S.linear);
    const Eigen::Vector3d F_f = Ic.mass * S.linear + S.angular.cross(Ic.h);
    const std::int32_t r = row_[k];
    const std::int32_t d = depth_[k];
    for (std::int32_t m = 0; m < d; ++m) {
      const Motion& S_j = S_[row_cols_[r + m]];
      const double H_kj = S_j.angular.dot(F_n) + S_j.linear.dot(F_f);
      H_[r + m] = H_kj;
      L_[r + m] += H_kj;  // minus what the descendants of k already took off
    }
    // g_k = S_k^T I^c_k a_0.  (10), (32)
    g_[k] = S.angular.dot(Ic.h.cross(minus_g)) + S.linear.dot(Ic.mass * minus_g);
    if (lambda_[k] >= 0) {  // composite of the parent (§6.2): a plain sum in absolute coordinates
      SpatialInertia& P = I_comp_[lambda_[k]];
      P.mass += Ic.mass;
      P.h += Ic.h;
      P.I_O += Ic.I_O;
    }
  }
  if (!g_.allFinite()) return false;
  return factorRows();
}

bool TreeDynamics::factorize(const Eigen::MatrixXd& M) {
  for (std::int32_t k = 0; k < dof_; ++k)
    for (std::int32_t m = 0; m < depth_[k]; ++m) H_[row_[k] + m] = L_[row_[k] + m] = M(k, row_cols_[row_[k] + m]);
  return factorRows();
}

bool TreeDynamics::factorRows() {
  // Featherstone RBDA Table 6.3 (LTL), k = n-1 ... 0: L_kk = sqrt(H_kk), L_ki = H_ki / L_kk for
  // the ancestors i of k, then H_ij -= L_ki L_kj for the ancestors j of i (i included). Row k of
  // L_ holds H_k minus the updates of k's descendants, which all come earlier in this order.
  for (std::int32_t k = dof_ - 1; k >= 0; --k) {
    const std::int32_t r = row_[k];
    const std::int32_t d = depth_[k];
    const double h_kk = L_[r];
    if (!(h_kk > 0.0) || !std::isfinite(h_kk)) return false;
    const double l_kk = std::sqrt(h_kk);
    L_[r] = l_kk;
    const double inv = 1.0 / l_kk;
    for (std::int32_t m = 1; m < d; ++m) L_[r + m] *= inv;
    for (std::int32_t m_i = 1; m_i < d; ++m_i) {
      const double l_ki = L_[r + m_i];
      double* const row_i = L_.data() + row_[row_cols_[r + m_i]] - m_i;  // row_i[m_j] = L(i, path_k[m_j])
      for (std::int32_t m_j = m_i; m_j < d; ++m_j) row_i[m_j] -= l_ki * L_[r + m_j];
    }
  }
  return true;
}

void TreeDynamics::massMatrix(Eigen::Ref<Eigen::MatrixXd> M) const {
  M.setZero();
  for (std::int32_t k = 0; k < dof_; ++k)
    for (std::int32_t m = 0; m < depth_[k]; ++m) {
      const std::int32_t j = row_cols_[row_[k] + m];
      M(k, j) = M(j, k) = H_[row_[k] + m];
    }
}

double TreeDynamics::projectedJacobian(LinkIndex link, const Eigen::Vector3d& p_W, const Eigen::Vector3d& e_W,
                                       const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::VectorXd& J) const {
  // (19), (23): e^T (v_j + w_j x p) = e . v_j + (p x e) . w_j.
  const Eigen::Vector3d p_x_e = p_W.cross(e_W);
  double d_dot = 0.0;
  for (const std::int32_t j : path(link)) {
    const double J_j = e_W.dot(S_[j].linear) + p_x_e.dot(S_[j].angular);
    J[j] = J_j;
    d_dot += J_j * qd[j];
  }
  return d_dot;
}

void TreeDynamics::pointJacobian(LinkIndex link, const Eigen::Vector3d& p_W, Eigen::Ref<Eigen::Matrix3Xd> J_W) const {
  J_W.setZero();
  for (const std::int32_t j : path(link)) J_W.col(j) = S_[j].linear + S_[j].angular.cross(p_W);  // (19)
}

double TreeDynamics::inverseMass(LinkIndex link, const Eigen::VectorXd& J, Eigen::VectorXd& x) const {
  // Back substitution L^T x = J^T along the path, descendants first: row j of L^T holds L_jj and
  // L_ij for the descendants i of j, so entries off the path stay 0.     (25)
  const std::span<const std::int32_t> p = path(link);
  const auto n = static_cast<std::int32_t>(p.size());
  for (std::int32_t s = 0; s < n; ++s) x[p[s]] = J[p[s]];
  double sum = 0.0;
  for (std::int32_t s = 0; s < n; ++s) {
    const std::int32_t i = p[s];
    const double* const row_i = L_.data() + row_[i];  // row_i[m] = L(i, m-th ancestor of i) = L(i, p[s + m])
    const double x_i = x[i] / row_i[0];
    x[i] = x_i;
    sum += x_i * x_i;
    for (std::int32_t m = 1; s + m < n; ++m) x[p[s + m]] -= row_i[m] * x_i;
  }
  return sum;
}

}  // namespace sca::optimized
