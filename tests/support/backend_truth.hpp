#pragma once
// Analytic ground truth for the backend tests (backend_*_test.cpp, characterization_test.cpp):
// closest points of point / segment / triangle / box cores and signed distance functions of
// swept-sphere volumes (1). Written for the FCL / libccd backends while
// tests/support/geometry_truth.hpp (wt/distance) was not yet available; formulas from
// Ericson, Real-Time Collision Detection, 5.1.2 (point-segment), 5.1.5 (point-triangle),
// 5.1.9 (segment-segment).

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sca::test::truth {

using Eigen::Vector3d;

inline Vector3d closestOnSegment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  if (l2 == 0.0) return a;
  return a + std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) * ab;
}

/// Closest points of segments [p1,q1], [p2,q2] (Ericson 5.1.9); c1 on the first, c2 on the second.
inline void closestSegmentSegment(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2, const Vector3d& q2,
                                  Vector3d* c1, Vector3d* c2) {
  const Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-300 && e <= 1e-300) {
  } else if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) { t = 0; s = std::clamp(-c / a, 0.0, 1.0); }
      else if (t > 1) { t = 1; s = std::clamp((b - c) / a, 0.0, 1.0); }
    }
  }
  *c1 = p1 + s * d1;
  *c2 = p2 + t * d2;
}

/// Closest point of triangle abc to p (Ericson 5.1.5).
inline Vector3d closestOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

/// A swept-sphere volume in the world for ground truth: a point, segment, triangle or box core.
struct Volume {
  enum Kind { kPoint, kSegment, kTriangle, kBox } kind = kPoint;
  std::vector<Vector3d> p_W;  ///< generating points (box: the 8 corners)
  double radius = 0.0;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< box frame (centre, axes)
  Vector3d half = Vector3d::Zero();                         ///< box half extents

  /// Signed distance of x to the core (negative inside a box core).
  double coreSdf(const Vector3d& x) const {
    switch (kind) {
      case kPoint: return (x - p_W[0]).norm();
      case kSegment: return (x - closestOnSegment(x, p_W[0], p_W[1])).norm();
      case kTriangle: return (x - closestOnTriangle(x, p_W[0], p_W[1], p_W[2])).norm();
      case kBox: {
        const Vector3d q = (X_WB.inverse() * x).cwiseAbs() - half;
        return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
      }
    }
    return 0.0;
  }
  /// Signed distance of x to the volume (1).
  double sdf(const Vector3d& x) const { return coreSdf(x) - radius; }
};

inline std::vector<Vector3d> boxCorners(const Eigen::Isometry3d& X_WB, const Vector3d& half) {
  std::vector<Vector3d> c;
  for (int i = 0; i < 8; ++i)
    c.push_back(X_WB * Vector3d((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(), (i & 4 ? 1 : -1) * half.z()));
  return c;
}

/// The truth of one pair.
struct PairTruth {
  double distance = 0.0;   ///< signed distance of the volumes
  bool unique = false;     ///< closest points unique (then p_W_a, p_W_b are them)
  Vector3d p_W_a = Vector3d::Zero(), p_W_b = Vector3d::Zero();
};

/// Truth from the closest points of two cores that do not intersect (c_a != c_b): the
/// volumes' distance is |c_b - c_a| - r_a - r_b, points shifted by the radii (3)-(5).
inline PairTruth fromCorePoints(const Vector3d& c_a, const Vector3d& c_b, double r_a, double r_b, bool unique) {
  PairTruth t;
  const Vector3d e = (c_b - c_a).normalized();
  t.distance = (c_b - c_a).norm() - r_a - r_b;
  t.unique = unique;
  t.p_W_a = c_a + r_a * e;
  t.p_W_b = c_b - r_b * e;
  return t;
}

}  // namespace sca::test::truth
