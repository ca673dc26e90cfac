#pragma once
/// @file
/// Distance between two convex hulls of points (the cores of swept-sphere volumes (1)) by the
/// Gilbert-Johnson-Keerthi algorithm, and the signed distance of two swept-sphere volumes (3)-(5).
///
/// References:
///  - E. G. Gilbert, D. W. Johnson, S. S. Keerthi, "A fast procedure for computing the distance
///    between complex objects in three-dimensional space", IEEE J. Robotics and Automation 4(2),
///    1988 (GJK; Johnson's distance sub-algorithm and its backup procedure, Sec. V).
///  - G. van den Bergen, "A fast and robust GJK implementation for collision detection of convex
///    objects", J. Graphics Tools 4(2), 1999 (termination test with the lower bound v.w/|v|).
///  - C. Ericson, "Real-Time Collision Detection", Morgan Kaufmann 2005, ch. 9.5 (GJK).
///
/// Conventions: the hulls are A = conv{a_i} and B = conv{b_j}, in one frame (the world frame W
/// after (2)). GJK runs on the Minkowski difference D = B - A = {b - a}, whose point nearest the
/// origin is v = x'_b - x'_a: the vector from the closest point of A to the closest point of B.
/// Nothing here allocates or throws; results are always finite.

#include <array>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "sca/distance.hpp"

namespace sca::reference {

/// Tolerances of the reference GJK. A separated result's distance is within
/// kGjkAbsTol + kGjkRelTol * d' of the exact d' (above it: |v| is an upper bound and the loop
/// stops when |v| - lower_bound is below that). Hulls closer than kGjkIntersectTol count as
/// intersecting and go to the penetration stage (which then returns a depth ~ 0, so the signed
/// distance stays continuous).
inline constexpr double kGjkRelTol = 1e-10;        ///< relative, of d'
inline constexpr double kGjkAbsTol = 1e-12;        ///< [m], absolute floor of the gap test
inline constexpr double kGjkIntersectTol = 1e-12;  ///< [m], |v| below this: cores touch/intersect
/// GJK on polytopes terminates in finitely many steps; real models need 1-8. The bound is only
/// reached on numerical trouble, and the result is then a lower bound (safe side).
inline constexpr int kGjkMaxIterations = 64;

enum class GjkStatus : std::uint8_t {
  kSeparated,     ///< d' > kGjkIntersectTol, converged
  kIntersecting,  ///< d' <= kGjkIntersectTol: the cores touch or overlap (distance reported 0)
  kNotConverged,  ///< iteration bound hit; distance is a lower bound of d'
};

/// A simplex of the Minkowski difference: up to 4 points w_k = b[ib_k] - a[ia_k], with the
/// barycentric weights of the point of conv{w_k} nearest the origin. Fixed storage.
struct Simplex {
  std::array<Eigen::Vector3d, 4> w;
  std::array<std::int32_t, 4> ia{}, ib{};
  std::array<double, 4> lambda{};
  int size = 0;

  void push(const Eigen::Vector3d& w_new, std::int32_t i_a, std::int32_t i_b) {
    w[size] = w_new;
    ia[size] = i_a;
    ib[size] = i_b;
    lambda[size] = 0.0;
    ++size;
  }
  bool contains(std::int32_t i_a, std::int32_t i_b) const {
    for (int k = 0; k < size; ++k)
      if (ia[k] == i_a && ib[k] == i_b) return true;
    return false;
  }
};

/// Johnson's distance sub-algorithm in the robust form of GJK's backup procedure: over every
/// non-empty subset of the simplex whose points are affinely independent, project the origin
/// onto the subset's affine hull; keep the projections whose barycentric weights are all >= 0
/// (they are points of conv(simplex), computed as explicit convex combinations) and choose the
/// one of least norm, preferring fewer points on ties. Exact for repeated, collinear and coplanar
/// points: degenerate subsets are skipped, and their faces are covered by smaller subsets.
/// Reduces `simplex` to the chosen subset (with its weights) and returns the nearest point.
Eigen::Vector3d reduceToNearest(Simplex& simplex);

struct GjkResult {
  GjkStatus status = GjkStatus::kNotConverged;
  double distance = 0.0;  ///< d' (a lower bound when kNotConverged, 0 when kIntersecting) [m]
  Eigen::Vector3d p_a = Eigen::Vector3d::Zero();  ///< x'_a in conv{a}
  Eigen::Vector3d p_b = Eigen::Vector3d::Zero();  ///< x'_b in conv{b}
  Eigen::Vector3d v = Eigen::Vector3d::Zero();    ///< x'_b - x'_a (nearest point of B - A)
  Simplex simplex;                                ///< final simplex with weights
  int iterations = 0;
};

/// Index of the point of `points` that maximises p.d (the support point); first on ties.
/// @pre points is not empty.
inline std::int32_t supportIndex(std::span<const Eigen::Vector3d> points, const Eigen::Vector3d& d) {
  std::int32_t best = 0;
  double best_dot = points[0].dot(d);
  for (std::size_t k = 1; k < points.size(); ++k) {
    const double dot = points[k].dot(d);
    if (dot > best_dot) {
      best_dot = dot;
      best = static_cast<std::int32_t>(k);
    }
  }
  return best;
}

/// Distance d' between conv{a} and conv{b} with witness points (the GJK step of (3)).
/// @pre a and b are not empty and hold finite points.
GjkResult gjkDistance(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b);

}  // namespace sca::reference
