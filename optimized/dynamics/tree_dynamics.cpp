// Optimized dynamics: merged bodies, CRBA + L^T L + g in one pass (see tree_dynamics.hpp).
#include "optimized/dynamics/tree_dynamics.hpp"

#include <algorithm>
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
    b.revolute = joint.type == JointType::kRevolute;
    for (int r = 0; r < 3; ++r) b.axis_B[r] = joint.axis_J[r];
    b.mass = 0.0;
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
    const Eigen::Vector3d c = b.mass > 0.0 ? Eigen::Vector3d(h_B[i] / b.mass) : Eigen::Vector3d::Zero();
    const Eigen::Matrix3d I = I_Bo[i] - b.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    for (int r = 0; r < 3; ++r) b.c_B[r] = c[r];
    const double I6[6] = {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)};
    std::copy(I6, I6 + 6, b.I_B);
  }
  // Rows along the support paths, laid out from dof n-1 down to 0 so that the row after row k in
  // memory is row k-1, which the backward pass writes later: a row kernel may store up to
  // kRowPad - 1 entries past its end (fixed-width stores) without touching a finished row.
  depth_.assign(static_cast<std::size_t>(dof_), 0);
  row_.assign(static_cast<std::size_t>(dof_) + 1, 0);
  for (std::int32_t k = 0; k < dof_; ++k) depth_[k] = 1 + (lambda_[k] < 0 ? 0 : depth_[lambda_[k]]);
  for (std::int32_t k = dof_ - 1; k >= 0; --k) {
    row_[k] = static_cast<std::int32_t>(row_cols_.size());
    for (std::int32_t j = k; j != -1; j = lambda_[j]) row_cols_.push_back(j);
  }
  row_[dof_] = static_cast<std::int32_t>(row_cols_.size());
  const std::size_t row_entries = row_cols_.size();
  row_cols_.resize(row_entries + kRowPad, 0);  // read past the last row: a valid dof
  // Descendants of each dof, highest first (the order they are factored in).
  desc_begin_.assign(static_cast<std::size_t>(dof_) + 1, 0);
  for (std::int32_t k = 0; k < dof_; ++k) {
    desc_begin_[k] = static_cast<std::int32_t>(desc_rows_.size());
    for (std::int32_t i = dof_ - 1; i > k; --i)
      for (std::int32_t j = lambda_[i]; j != -1; j = lambda_[j])
        if (j == k) desc_rows_.push_back(row_[i] + depth_[i] - depth_[k]);
  }
  desc_begin_[dof_] = static_cast<std::int32_t>(desc_rows_.size());
  link_path_.assign(links + 1, 0);
  for (std::size_t l = 0; l < links; ++l) {
    link_path_[l] = static_cast<std::int32_t>(path_.size());
    for (std::int32_t j = dof_above[l]; j != -1; j = lambda_[j]) path_.push_back(j);
  }
  link_path_[links] = static_cast<std::int32_t>(path_.size());
  S_.resize(static_cast<std::size_t>(dof_));
  I_comp_.resize(static_cast<std::size_t>(dof_));
  H_.assign(row_entries + kRowPad, 0.0);
  L_.assign(row_entries + kRowPad, 0.0);
  g_ = Eigen::VectorXd::Zero(dof_);
  update_kernel_ = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? &updateAvx2Fma : &updateScalar;
}

namespace {

/// a * b + c, fused where the kernel is built for FMA (one rounding, same value to 1 ulp).
template <bool kFma>
[[gnu::always_inline]] inline double mulAdd(double a, double b, double c) {
  if constexpr (kFma) return __builtin_fma(a, b, c);
  else return a * b + c;
}

}  // namespace

/// Row k of the backward pass: H_kj = S_j^T F for the d entries of k's path (18), then L's row
/// (factorRow's pull form). W > 0: a fixed width of W >= d entries held in registers, loads and
/// stores W wide (the padding and the row layout make that safe, see the constructor); W = 0:
/// any depth, loops to d.
template <int W, bool kFma>
[[gnu::always_inline]] inline bool TreeDynamics::rowKernel(std::int32_t k, const double (&F)[6]) {
  const std::int32_t r = row_[k];
  const std::int32_t d = depth_[k];
  const std::int32_t n = W > 0 ? W : d;
  const std::int32_t* const __restrict cols = row_cols_.data() + r;
  const Motion* const __restrict S = S_.data();
  double* const __restrict H = H_.data() + r;
  double* const __restrict L = L_.data() + r;
  double acc_fixed[W > 0 ? W : 1];
  double* const __restrict acc = W > 0 ? acc_fixed : L;
  for (std::int32_t m = 0; m < n; ++m) {
    const double* const S_j = S[cols[m]].angular.data();  // [w; v] contiguous
    double H_kj = S_j[0] * F[0];
    for (int e = 1; e < 6; ++e) H_kj = mulAdd<kFma>(S_j[e], F[e], H_kj);
    H[m] = H_kj;
    acc[m] = H_kj;
  }
  // Featherstone RBDA Table 6.3 (LTL) with the updates pulled instead of pushed: row k of L is
  // (H_k - sum over the descendants i of L_ik L_i,path_k) / L_kk, L_kk = sqrt of the pivot. The
  // descendants' rows are final (k = n-1 ... 0) and each holds k's path contiguously from L_ik.
  const double* const L_all = L_.data();
  const std::int32_t* const desc_end = desc_rows_.data() + desc_begin_[k + 1];
  for (const std::int32_t* e = desc_rows_.data() + desc_begin_[k]; e != desc_end; ++e) {
    const double* const __restrict L_i = L_all + *e;  // L_i[m] = L(i, path_k[m])
    const double minus_l_ik = -L_i[0];
    for (std::int32_t m = 0; m < n; ++m) acc[m] = mulAdd<kFma>(minus_l_ik, L_i[m], acc[m]);
  }
  const double h_kk = acc[0];
  if (!(h_kk > 0.0) || !std::isfinite(h_kk)) return false;
  const double l_kk = std::sqrt(h_kk);
  const double inv = 1.0 / l_kk;
  for (std::int32_t m = 0; m < n; ++m) L[m] = acc[m] * inv;
  L[0] = l_kk;
  return true;
}

template <bool kFma>
[[gnu::always_inline]] inline bool TreeDynamics::updateImpl(std::span<const Eigen::Isometry3d> X_WL) {
  // Motion subspaces and each body's own inertia about O, in W.
  for (std::int32_t k = 0; k < dof_; ++k) {
    const Body& b = bodies_[k];
    const double* const X = X_WL[b.link].data();  // 4x4 column-major: R = X[0..2 | 4..6 | 8..10], p = X[12..14]
    const double R[3][3] = {{X[0], X[4], X[8]}, {X[1], X[5], X[9]}, {X[2], X[6], X[10]}};
    const double p[3] = {X[12], X[13], X[14]};
    double a[3], c[3];  // the joint's rotation leaves its axis fixed: a = R axis_B; COM c = X_WB c_B
    for (int r = 0; r < 3; ++r) {
      a[r] = R[r][0] * b.axis_B[0] + R[r][1] * b.axis_B[1] + R[r][2] * b.axis_B[2];
      c[r] = R[r][0] * b.c_B[0] + R[r][1] * b.c_B[1] + R[r][2] * b.c_B[2] + p[r];
    }
    Motion& S = S_[k];
    if (b.revolute) {  // S = [a; p x a]
      S.angular = {a[0], a[1], a[2]};
      S.linear = {p[1] * a[2] - p[2] * a[1], p[2] * a[0] - p[0] * a[2], p[0] * a[1] - p[1] * a[0]};
    } else {  // S = [0; a]
      S.angular.setZero();
      S.linear = {a[0], a[1], a[2]};
    }
    // Featherstone Ch. 2, parallel-axis theorem: I_O = R Ic R^T + m (c.c 1 - c c^T), h = m c.
    const double* const Ic = b.I_B;  // xx yy zz xy xz yz
    const double Icm[3][3] = {{Ic[0], Ic[3], Ic[4]}, {Ic[3], Ic[1], Ic[5]}, {Ic[4], Ic[5], Ic[2]}};
    double T[3][3];  // R Ic
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) T[r][q] = R[r][0] * Icm[0][q] + R[r][1] * Icm[1][q] + R[r][2] * Icm[2][q];
    const auto RIcRt = [&](int r, int q) { return T[r][0] * R[q][0] + T[r][1] * R[q][1] + T[r][2] * R[q][2]; };
    const double m = b.mass;
    const double mc[3] = {m * c[0], m * c[1], m * c[2]};
    Composite& I = I_comp_[k];
    I.mass = m;
    I.h[0] = mc[0];
    I.h[1] = mc[1];
    I.h[2] = mc[2];
    I.I[0] = RIcRt(0, 0) + mc[1] * c[1] + mc[2] * c[2];
    I.I[1] = RIcRt(1, 1) + mc[0] * c[0] + mc[2] * c[2];
    I.I[2] = RIcRt(2, 2) + mc[0] * c[0] + mc[1] * c[1];
    I.I[3] = RIcRt(0, 1) - mc[0] * c[1];
    I.I[4] = RIcRt(0, 2) - mc[0] * c[2];
    I.I[5] = RIcRt(1, 2) - mc[1] * c[2];
  }
  const double ng[3] = {-gravity_W_[0], -gravity_W_[1], -gravity_W_[2]};  // a_0 = [0; -g_W] (§5.3)
  for (std::int32_t k = dof_ - 1; k >= 0; --k) {
    // CRBA row k (§6.2): I^c_k is complete (every descendant has a higher index).  (18)
    const Composite& Ic = I_comp_[k];
    const double* const w = S_[k].angular.data();
    const double* const v = S_[k].linear.data();
    const double* const h = Ic.h;
    const double* const J = Ic.I;
    const double F[6] = {  // I^c S = [I_O w + h x v; m v + w x h]
        J[0] * w[0] + J[3] * w[1] + J[4] * w[2] + h[1] * v[2] - h[2] * v[1],
        J[3] * w[0] + J[1] * w[1] + J[5] * w[2] + h[2] * v[0] - h[0] * v[2],
        J[4] * w[0] + J[5] * w[1] + J[2] * w[2] + h[0] * v[1] - h[1] * v[0],
        Ic.mass * v[0] + w[1] * h[2] - w[2] * h[1],
        Ic.mass * v[1] + w[2] * h[0] - w[0] * h[2],
        Ic.mass * v[2] + w[0] * h[1] - w[1] * h[0]};
    bool ok;
    switch ((depth_[k] + 3) / 4) {  // fixed widths up to depth 16 (the bundled robots: 13)
      case 1: ok = rowKernel<4, kFma>(k, F); break;
      case 2: ok = rowKernel<8, kFma>(k, F); break;
      case 3: ok = rowKernel<12, kFma>(k, F); break;
      case 4: ok = rowKernel<16, kFma>(k, F); break;
      default: ok = rowKernel<0, kFma>(k, F); break;
    }
    if (!ok) return false;
    // g_k = S_k^T I^c_k a_0 = w . (h x a_0) + v . (m a_0).  (10), (32)
    g_[k] = w[0] * (h[1] * ng[2] - h[2] * ng[1]) + w[1] * (h[2] * ng[0] - h[0] * ng[2]) +
            w[2] * (h[0] * ng[1] - h[1] * ng[0]) + Ic.mass * (v[0] * ng[0] + v[1] * ng[1] + v[2] * ng[2]);
    if (lambda_[k] >= 0) {  // composite of the parent (§6.2): a plain sum in absolute coordinates
      Composite& P = I_comp_[lambda_[k]];
      P.mass += Ic.mass;
      for (int e = 0; e < 3; ++e) P.h[e] += h[e];
      for (int e = 0; e < 6; ++e) P.I[e] += J[e];
    }
  }
  return g_.allFinite();
}

bool TreeDynamics::updateScalar(TreeDynamics& t, std::span<const Eigen::Isometry3d> X_WL) {
  return t.updateImpl<false>(X_WL);
}

// The same code built for AVX2 + FMA (chosen at run time in the constructor, as the distance
// kernels are): the fixed-width row loops become 4-wide vector operations.
__attribute__((target("avx2,fma"))) bool TreeDynamics::updateAvx2Fma(TreeDynamics& t,
                                                                      std::span<const Eigen::Isometry3d> X_WL) {
  return t.updateImpl<true>(X_WL);
}

bool TreeDynamics::factorize(const Eigen::MatrixXd& M) {
  for (std::int32_t k = dof_ - 1; k >= 0; --k) {
    for (std::int32_t m = 0; m < depth_[k]; ++m) H_[row_[k] + m] = L_[row_[k] + m] = M(k, row_cols_[row_[k] + m]);
    if (!factorRow(k)) return false;
  }
  return true;
}

bool TreeDynamics::factorRow(std::int32_t k) {
  // rowKernel's factorization, on a row of H already in L_ (dense input).
  double* const __restrict L = L_.data() + row_[k];
  const std::int32_t d = depth_[k];
  for (std::int32_t e = desc_begin_[k]; e < desc_begin_[k + 1]; ++e) {
    const double* const __restrict L_i = L_.data() + desc_rows_[e];
    const double l_ik = L_i[0];
    for (std::int32_t m = 0; m < d; ++m) L[m] -= l_ik * L_i[m];
  }
  const double h_kk = L[0];
  if (!(h_kk > 0.0) || !std::isfinite(h_kk)) return false;
  const double l_kk = std::sqrt(h_kk);
  L[0] = l_kk;
  const double inv = 1.0 / l_kk;
  for (std::int32_t m = 1; m < d; ++m) L[m] *= inv;
  return true;
}

bool TreeDynamics::update(std::span<const Eigen::Isometry3d> X_WL) { return update_kernel_(*this, X_WL); }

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
