#pragma once
/// @file
/// The penetration rules, defined once for every distance backend that handles swept-sphere
/// cores itself (reference, optimized): the swept-sphere rule (3)-(5) that turns the cores'
/// closest points into the volumes' signed distance and witness points, and the penetration
/// depth of two intersecting point hulls (the d' = 0 case of (3)), by the Expanding
/// Polytope Algorithm on the Minkowski difference D = B - A, with exact handling of the flat
/// differences that swept-sphere cores produce.
///
/// References:
///  - G. van den Bergen, "Proximity queries and penetration depth computation on 3D game
///    objects", GDC 2001 (EPA); also van den Bergen, "Collision Detection in Interactive 3D
///    Environments", Morgan Kaufmann 2003, ch. 4.
///  - C. Ericson, "Real-Time Collision Detection", 2005, ch. 9.
///
/// Penetration depth of the cores: p = min over unit n of h_D(n), h_D the support function of D
/// (the shortest translation of B that separates it from A). The separating direction is
/// e = -n*: B moves along +e by p to touch A. Because h_{D + ball(R)} = h_D + R, the swept
/// volumes' signed distance is exactly -p - r_a - r_b.
///
/// Dimension of D (found exactly, with the flatness tolerance below):
///  - 3: EPA from a tetrahedron of D's vertices (farthest-point construction).
///  - 2 (both cores in one plane: coplanar points, crossing segments, point in a triangle):
///    p = 0 and e = +/- the plane normal.
///  - 1 (both cores on one line) or 0 (coincident points): p = 0, e any direction normal to the
///    line / the world x axis.
/// Where geometry leaves the sign of e open (dimension <= 2), it is fixed by comparing the
/// hulls lexicographically, so that swapping A and B negates e (see `orientationSign`).

#include <array>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "core/simplex.hpp"
#include "core/tolerances.hpp"
#include "sca/distance.hpp"

namespace sca::core {

// Tolerances: kFlatAbsTol, kFlatRelTol, kEpaAbsTol, kEpaRelTol, kEpaMaxIterations (tolerances.hpp).
inline constexpr int kEpaMaxVertices = 4 + kEpaMaxIterations;
inline constexpr int kEpaMaxFaces = 2 * kEpaMaxVertices;  // Euler: F = 2V - 4 for a triangulated hull
inline constexpr int kEpaMaxHorizon = 3 * kEpaMaxFaces;

/// Fixed storage of EPA (~20 kB): owned by the caller so that nothing lands on the heap.
struct EpaWorkspace {
  struct Vertex {
    Eigen::Vector3d z;  ///< b[ib] - a[ia]
    std::int32_t ia, ib;
  };
  struct Face {
    std::array<std::int32_t, 3> v;  ///< counter-clockwise seen from outside
    Eigen::Vector3d n;              ///< outward unit normal
    double offset;                  ///< n . z on the face: distance of its plane from the origin
    bool alive;
  };
  struct Edge {
    std::int32_t from, to;
  };
  std::array<Vertex, kEpaMaxVertices> vertices;
  std::array<Face, kEpaMaxFaces> faces;
  std::array<Edge, kEpaMaxHorizon> horizon;
  int vertex_count = 0, face_count = 0, horizon_count = 0;
};

struct PenetrationResult {
  bool converged = false;  ///< false: iteration/storage bound hit; depth is then an upper bound
  double depth = 0.0;      ///< p >= 0 (up to tolerance) [m]
  Eigen::Vector3d e = Eigen::Vector3d::UnitX();    ///< B moves along +e to separate; unit
  Eigen::Vector3d p_a = Eigen::Vector3d::Zero();   ///< x'_a in conv{a}, a support point of A along e
  Eigen::Vector3d p_b = Eigen::Vector3d::Zero();   ///< x'_b in conv{b}, with x'_b - x'_a = -depth e
  int dimension = 3;       ///< affine dimension of D
  int iterations = 0;
};

/// +1 or -1, antisymmetric under swapping (a, r_a) and (b, r_b): lexicographic order of the
/// centroids, then of the radii, the point counts and the points; +1 when the volumes are
/// identical (no antisymmetric choice exists then).
int orientationSign(std::span<const Eigen::Vector3d> a, double r_a, std::span<const Eigen::Vector3d> b, double r_b);

/// Penetration depth and direction of conv{a} and conv{b} when the core query (GJK or a closed
/// form) found them intersecting. p_a, p_b are that query's witness points (a common point of
/// both cores up to kGjkIntersectTol), the answer of the flat cases; the radii only break sign
/// ties of e (orientationSign). Never throws, never returns NaN.
PenetrationResult penetrationDepth(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b,
                                   const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b, EpaWorkspace& workspace,
                                   double r_a = 0.0, double r_b = 0.0);

/// The swept-sphere rule (3)-(5) for separated cores: from the cores' closest points x'_a, x'_b,
/// v = x'_b - x'_a as the core query computed it (GJK's nearest point of B - A, or
/// x'_b - x'_a of a closed form) and their distance d', the volumes' signed distance
/// d = d' - r_a - r_b (3), the witness points moved by the radii along e = v/|v| (4), (5).
/// Returns false, writing nothing, when the cores touch or intersect (|v| <= kGjkIntersectTol):
/// the penetration stage answers then.
inline bool separatedSweptSpheres(const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b, const Eigen::Vector3d& v,
                                  double core_distance, bool converged, double r_a, double r_b,
                                  PairDistance& out) {
  const double v_norm = v.norm();
  if (!(v_norm > kGjkIntersectTol)) return false;
  const Eigen::Vector3d e = v / v_norm;  // (4): unit direction from x'_a to x'_b
  out.distance = core_distance - r_a - r_b;  // (3)
  out.p_W_a = p_a + r_a * e;                 // (4)
  out.p_W_b = p_b - r_b * e;                 // (5)
  out.e_W = e;
  out.status = converged ? DistanceStatus::kSeparated : DistanceStatus::kNotConverged;
  return true;
}

/// The swept-sphere rule for intersecting cores (d' = 0): signed distance -p - r_a - r_b with the
/// penetration depth p, witness points moved along e as in (4), (5).
PairDistance penetratingSweptSpheres(std::span<const Eigen::Vector3d> a, double r_a,
                                     std::span<const Eigen::Vector3d> b, double r_b, const Eigen::Vector3d& p_a,
                                     const Eigen::Vector3d& p_b, EpaWorkspace& workspace);

}  // namespace sca::core
