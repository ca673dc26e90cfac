#pragma once
/// @file
/// The scalar math of the torque half, (14), (15), (27), (28), (33)-(37), for the optimized
/// pipeline: the same formulas, in the same operation order, as the reference controller's
/// avoidance.hpp (optimized/ does not include reference/), so that both pipelines make the same
/// per-pair decisions from the same inputs. Inline, allocation-free, never non-finite.
/// Sign conventions (DESIGN.md, Fig. 5): e from x_i to x_j; d_dot = d_dot_j - d_dot_i.

#include <algorithm>
#include <cmath>
#include <limits>

#include "sca/pipeline.hpp"

namespace sca::optimized {

struct Field {
  double d_start;  ///< [m]
  double F_max;    ///< [N]
};

/// (15) = -dE/dd, clamped at F_max for d < 0 (the linear extension of the potential).
inline double repulsiveForce(double d, const Field& f) {
  if (d > f.d_start) return 0.0;
  const double gap = f.d_start - std::max(d, 0.0);
  return f.F_max / (f.d_start * f.d_start) * gap * gap;
}

/// (27) k(d) = 2 F_max (d_start - d) / d_start^2, 0 beyond d_start, held at k(0) for d < 0.
inline double localStiffness(double d, const Field& f) {
  if (d > f.d_start) return 0.0;
  const double gap = f.d_start - std::max(d, 0.0);
  return 2.0 * f.F_max * gap / (f.d_start * f.d_start);
}

/// m_rel = 1 / (w^T M_d^-1 w), w = [1, -1]^T; +infinity when the relative mode cannot move.
inline double relativeModeMass(double inv_a, double inv_b, double inv_ab) {
  const double w_Minv_w = inv_a + inv_b - 2.0 * inv_ab;
  if (!(w_Minv_w > 0.0)) return std::numeric_limits<double>::infinity();
  return 1.0 / w_Minv_w;
}

/// (28), rank-one closed form (DESIGN.md): c = 2 zeta_2 sqrt(k m_rel).
inline double relativeModeDamping(double k, double m_rel, double zeta_2) {
  if (!(k > 0.0) || !std::isfinite(m_rel) || !(m_rel > 0.0)) return 0.0;
  return 2.0 * zeta_2 * std::sqrt(k * m_rel);
}

/// (33), (34) with inverse masses: an immovable point contributes 0.
inline double pairKineticEnergy(double d_dot_a, double d_dot_b, double inv_a, double inv_b) {
  const auto term = [](double z, double inv_mass) {
    if (!(z >= 0.0) || z == 0.0 || !(inv_mass > 0.0)) return 0.0;
    return 0.5 * z * z / inv_mass;
  };
  const double e = term(d_dot_a, inv_a) + term(-d_dot_b, inv_b);
  return std::isfinite(e) ? e : std::numeric_limits<double>::max();
}

/// (36): d_ke = d_start - cbrt(d_start^3 - 3 d_start^2 E_pair / F_max), d_start beyond E_rep(0).
inline double kineticEnergyDistance(double e_pair, const Field& f) {
  const double e_max = f.F_max * f.d_start / 3.0;
  if (!(e_pair <= e_max)) return f.d_start;
  if (e_pair <= 0.0) return 0.0;
  const double ds = f.d_start;
  const double cube = ds * ds * ds - 3.0 * ds * ds * std::max(e_pair, 0.0) / f.F_max;
  return std::clamp(ds - std::cbrt(std::max(cube, 0.0)), 0.0, ds);
}

/// IV.G.2: d_os = constant + per_speed * max(0, d_dot_i - d_dot_j).
inline double overshootDistance(double d_dot_a, double d_dot_b, const OvershootModel& m) {
  const double s = d_dot_a - d_dot_b;
  return m.constant + m.per_speed * (s > 0.0 ? s : 0.0);
}

/// Speeds within kApproachSpeedDeadband [m/s] of zero count as not moving: the sign of a
/// contact-point speed that is zero up to rounding (J q_dot ~ 1e-18 m/s) must not decide
/// between the field and the brakes. 1e-9 m/s is a nanometre per second.
inline constexpr double kApproachSpeedDeadband = 1e-9;
inline bool isApproaching(double d_dot_a, double d_dot_b) {
  return d_dot_a > kApproachSpeedDeadband || d_dot_b < -kApproachSpeedDeadband;
}

/// RECONSTRUCTED (37) (DESIGN.md; the paper's equation is missing), as the reference.
inline PairAction emergencyAction(double d, bool approaching, double d_ke, double d_os, double d_geom,
                                  double d_start) {
  if (!(d > d_geom)) return PairAction::kBrakeGeometric;            // (37.1), also NaN d
  if (approaching && d <= d_os) return PairAction::kBrakeOvershoot;  // (37.2)
  if (approaching && d <= d_ke) return PairAction::kMaxForce;        // (37.3)
  return d > d_start ? PairAction::kOutside : PairAction::kField;    // (37.4)
}

}  // namespace sca::optimized
