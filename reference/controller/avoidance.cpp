// Pure math of the torque half: (14), (15), (27), (28), (33)-(37). See avoidance.hpp.
#include "reference/controller/avoidance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace sca::reference {

double repulsivePotential(double d, const FieldParameters& field) {
  if (d > field.d_start) return 0.0;
  if (d < 0.0) return field.F_max * field.d_start / 3.0 - field.F_max * d;  // linear extension
  const double gap = field.d_start - d;
  return field.F_max / (3.0 * field.d_start * field.d_start) * gap * gap * gap;  // (14)
}

double repulsiveForce(double d, const FieldParameters& field) {
  if (d > field.d_start) return 0.0;
  const double gap = field.d_start - std::max(d, 0.0);
  return field.F_max / (field.d_start * field.d_start) * gap * gap;  // (15)
}

double localStiffness(double d, const FieldParameters& field) {
  if (d > field.d_start) return 0.0;
  const double gap = field.d_start - std::max(d, 0.0);
  return 2.0 * field.F_max * gap / (field.d_start * field.d_start);  // (27)
}

bool doubleDiagonalizationDamping(const Eigen::Ref<const Eigen::MatrixXd>& M,
                                  const Eigen::Ref<const Eigen::MatrixXd>& K,
                                  const Eigen::Ref<const Eigen::VectorXd>& zeta,
                                  Eigen::Ref<Eigen::MatrixXd> D) {
  D.setZero();
  const Eigen::Index n = M.rows();
  if (M.cols() != n || K.rows() != n || K.cols() != n || zeta.size() != n || D.rows() != n ||
      D.cols() != n)
    return false;
  if (!M.allFinite() || !K.allFinite() || !zeta.allFinite()) return false;
  // M = L L^T; the generalized problem K v = lambda M v becomes A u = lambda u with
  // A = L^-1 K L^-T symmetric, u = L^T v.
  const Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd L = llt.matrixL();
  Eigen::MatrixXd A = L.triangularView<Eigen::Lower>().solve(K);
  A = L.triangularView<Eigen::Lower>().solve(A.transpose()).eval();
  A = 0.5 * (A + A.transpose()).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);  // ascending eigenvalues
  if (eig.info() != Eigen::Success) return false;
  // Q = V^T L^T: M = Q^T Q, K = Q^T diag(lambda) Q; D = Q^T diag(2 zeta sqrt(lambda)) Q.
  const Eigen::MatrixXd LV = L * eig.eigenvectors();
  // Eigenvalues within round-off of zero (|lambda| <= 64 eps lambda_max, which covers the slightly
  // negative lambda_1 of a semi-definite K) count as exactly 0: sqrt() would otherwise turn
  // eps-sized noise into damping of order sqrt(eps).
  const double lambda_max = eig.eigenvalues().cwiseAbs().maxCoeff();
  const double zero_tol = 64.0 * std::numeric_limits<double>::epsilon() * lambda_max;
  Eigen::VectorXd modal(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double lambda = eig.eigenvalues()(k);
    modal(k) = lambda > zero_tol ? 2.0 * zeta(k) * std::sqrt(lambda) : 0.0;
  }
  D = LV * modal.asDiagonal() * LV.transpose();
  return D.allFinite();
}

double relativeModeMass(double inv_mass_a, double inv_mass_b, double inv_mass_ab) {
  const double w_Minv_w = inv_mass_a + inv_mass_b - 2.0 * inv_mass_ab;  // w^T M_d^-1 w
  if (!(w_Minv_w > 0.0)) return std::numeric_limits<double>::infinity();
  return 1.0 / w_Minv_w;
}

double relativeModeDamping(double k, double m_rel, double zeta_2) {
  if (!(k > 0.0) || !std::isfinite(m_rel) || !(m_rel > 0.0)) return 0.0;
  return 2.0 * zeta_2 * std::sqrt(k * m_rel);  // (28), rank-one closed form (DESIGN.md)
}

double pairKineticEnergy(double d_dot_a, double d_dot_b, double inv_mass_a, double inv_mass_b) {
  // 1/2 g(z) M_d z^2 = 1/2 g(z) z^2 / (J M^-1 J^T); 0 for an immovable point.       (33), (34)
  const auto term = [](double z, double inv_mass) {
    if (approachGate(z) == 0.0 || z == 0.0 || !(inv_mass > 0.0)) return 0.0;
    return 0.5 * z * z / inv_mass;
  };
  const double e = term(d_dot_a, inv_mass_a) + term(-d_dot_b, inv_mass_b);
  return std::isfinite(e) ? e : std::numeric_limits<double>::max();
}

double storedEnergy(double d, const FieldParameters& field) {
  return repulsivePotential(0.0, field) - repulsivePotential(d, field);  // (35)
}

double kineticEnergyDistance(double e_pair, const FieldParameters& field) {
  const double e_max = field.F_max * field.d_start / 3.0;  // E_rep(0)
  if (!(e_pair <= e_max)) return field.d_start;            // (36), second case (and NaN)
  if (e_pair <= 0.0) return 0.0;                           // nothing to absorb (exact, no cbrt)
  const double ds = field.d_start;
  const double cube = ds * ds * ds - 3.0 * ds * ds * std::max(e_pair, 0.0) / field.F_max;
  return std::clamp(ds - std::cbrt(std::max(cube, 0.0)), 0.0, ds);  // (36), closed-form inverse
}

double overshootDistance(double d_dot_a, double d_dot_b, const OvershootModel& model) {
  return model.constant + model.per_speed * closingSpeed(d_dot_a, d_dot_b);  // IV.G.2
}

PairAction emergencyAction(double d, bool approaching, double d_ke, double d_os, double d_geom,
                           double d_start) {
  // Reconstructed (37) (DESIGN.md); the paper's equation is missing from its text.
  if (!(d > d_geom)) return PairAction::kBrakeGeometric;             // (37.1), also NaN d
  if (approaching && d <= d_os) return PairAction::kBrakeOvershoot;   // (37.2)
  if (approaching && d <= d_ke) return PairAction::kMaxForce;         // (37.3)
  return d > d_start ? PairAction::kOutside : PairAction::kField;     // (37.4)
}

}  // namespace sca::reference
