#pragma once
/// @file
/// Pure math of the torque half (steps 8 and 12 of DESIGN.md, paper Section IV): repulsive
/// potential and force, local stiffness, double-diagonalization damping, the energy logic and the
/// (reconstructed) emergency decision. No backends, no allocation except in the general
/// double-diagonalization routine (used outside the cycle and by tests).
///
/// Sign conventions (DESIGN.md, Fig. 5): e points from x_i to x_j; d_dot_i = e^T x_dot_i and
/// d_dot_j = e^T x_dot_j are positive along e; the relative rate is d_dot = d_dot_j - d_dot_i.

#include <Eigen/Core>

#include "sca/pipeline.hpp"

namespace sca::reference {

/// Field shape (14)-(15) of one pair: onset distance and maximum force.
struct FieldParameters {
  double d_start = 0.15;  ///< [m], > 0
  double F_max = 25.0;    ///< [N], > 0
};

/// Repulsion potential (14): E = F_max/(3 d_start^2) (d_start - d)^3 for 0 <= d <= d_start, 0
/// beyond. Extension (not in the paper) for overlapping volumes, d < 0: E_rep(0) - F_max d, the
/// potential of the clamped force F_max, so that F = -dE/dd holds everywhere (the brakes engage
/// long before, (37.1)).
double repulsivePotential(double d, const FieldParameters& field);

/// Repulsive force (15) = -dE/dd: F_max/d_start^2 (d - d_start)^2 for d <= d_start, else 0.
/// Clamped at F_max for d < 0 (same reason as above).
double repulsiveForce(double d, const FieldParameters& field);

/// Local stiffness k(d) = d^2 E / dd^2 = 2 F_max (d_start - d)/d_start^2 (27), 0 beyond d_start.
/// Continuous at d_start, so damping switches on smoothly. For d < 0 held at k(0) (not the 0 of
/// the linear extension above): overlapping links keep their damping.
double localStiffness(double d, const FieldParameters& field);

/// General double diagonalization (Albu-Schaeffer et al. 2004, the paper's [19]) for a symmetric
/// positive-definite M and a symmetric positive semi-definite K (same size n):
/// find Q with M = Q^T Q and K = Q^T diag(lambda) Q, then D = Q^T diag(2 zeta_k sqrt(lambda_k)) Q.
/// The generalized eigenvalues are sorted ascending and zeta[k] belongs to the k-th smallest.
/// Eigenvalues within round-off of 0 (|lambda| <= 64 eps lambda_max, including the slightly
/// negative lambda_1 of a semi-definite K) are set to 0: never NaN, no sqrt(eps) ghost damping.
/// @return false (and D = 0) when M is not positive definite or an input is non-finite.
bool doubleDiagonalizationDamping(const Eigen::Ref<const Eigen::MatrixXd>& M,
                                  const Eigen::Ref<const Eigen::MatrixXd>& K,
                                  const Eigen::Ref<const Eigen::VectorXd>& zeta,
                                  Eigen::Ref<Eigen::MatrixXd> D);

/// Relative-mode mass of a pair, m_rel = 1 / (w^T M_d^-1 w) with w = [1, -1]^T, from the entries
/// of the 2x2 inverse reflected mass M_d^-1 = [[a, b], [b, c]] = [J_i; J_j] M^-1 [J_i; J_j]^T.
/// Diagonal (17): b = 0, so m_rel = 1/(1/M_d,i + 1/M_d,j). An immovable point (J = 0, e.g. on the
/// floor) has a = 0: M_d = infinity and m_rel is the other point's mass. Returns +infinity when
/// the relative mode cannot move at all (w^T M_d^-1 w <= 0).
double relativeModeMass(double inv_mass_a, double inv_mass_b, double inv_mass_ab = 0.0);

/// Closed form of (28) for the rank-one stiffness K* = k w w^T (27) (DESIGN.md): the common mode
/// has lambda_1 = 0 (zeta_1 has no effect) and D* = c w w^T with c = 2 zeta_2 sqrt(k m_rel).
/// Holds for any symmetric positive-definite 2x2 M_d (diagonal (17) or coupled), with m_rel from
/// relativeModeMass. Returns the coefficient c [N s/m]; 0 when k = 0 or m_rel is not finite.
double relativeModeDamping(double k, double m_rel, double zeta_2);

/// g() of (34): 1 for z >= 0, else 0.
inline double approachGate(double z) { return z >= 0.0 ? 1.0 : 0.0; }

/// Kinetic energy stored in the approach of the two contact points (33):
/// E_pair = 1/2 (g(d_dot_i) M_d,i d_dot_i^2 + g(-d_dot_j) M_d,j d_dot_j^2).
/// Written with the inverse masses (J M^-1 J^T) so that an immovable point (inverse mass 0,
/// d_dot 0) contributes 0 instead of infinity * 0.
double pairKineticEnergy(double d_dot_a, double d_dot_b, double inv_mass_a, double inv_mass_b);

/// Energy the field can still absorb between d and contact (35): E_rep(0) - E_rep(d).
double storedEnergy(double d, const FieldParameters& field);

/// Kinetic-energy distance (36): E_stored^-1(E_pair) for E_pair <= E_rep(0), else d_start.
/// Closed form: d_ke = d_start - cbrt(d_start^3 - 3 d_start^2 E_pair / F_max).
double kineticEnergyDistance(double e_pair, const FieldParameters& field);

/// Closing speed of the pair, max(0, d_dot_i - d_dot_j) = max(0, -d_dot) [m/s].
inline double closingSpeed(double d_dot_a, double d_dot_b) {
  const double s = d_dot_a - d_dot_b;
  return s > 0.0 ? s : 0.0;
}

/// Overshoot distance d_os (IV.G.2): constant + per_speed * closing speed.
double overshootDistance(double d_dot_a, double d_dot_b, const OvershootModel& model);

/// "Approaching" in the sense of (33)/(34) and DESIGN.md: d_dot_i > 0 or d_dot_j < 0.
/// Speeds within kApproachSpeedDeadband [m/s] of zero count as not moving: the sign of a
/// contact-point speed that is zero up to rounding (J q_dot ~ 1e-18 m/s) must not decide
/// between the field and the brakes. 1e-9 m/s is a nanometre per second.
inline constexpr double kApproachSpeedDeadband = 1e-9;
inline bool isApproaching(double d_dot_a, double d_dot_b) {
  return d_dot_a > kApproachSpeedDeadband || d_dot_b < -kApproachSpeedDeadband;
}

/// Per-pair emergency decision. RECONSTRUCTION of the paper's eq. (37), which is missing from the
/// published text; built from Section IV.G as written in DESIGN.md, evaluated every cycle:
///   (37.1) d <= d_geom                     -> engage the brakes (latched until reset);
///   (37.2) approaching and d <= d_os       -> engage the brakes;
///   (37.3) approaching and d <= d_ke       -> apply F_max for this pair;
///   (37.4) otherwise the normal field (15) (kOutside when d > d_start, where the field is 0).
PairAction emergencyAction(double d, bool approaching, double d_ke, double d_os, double d_geom,
                           double d_start);

}  // namespace sca::reference
