#pragma once
/// @file
/// Penetration depth of two intersecting point hulls (the d' = 0 case of (3)), by the Expanding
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

#include "reference/distance/gjk.hpp"

namespace sca::reference {

/// D counts as flat when all its vertices lie within kFlatAbsTol + kFlatRelTol * (extent of D)
/// of a plane (line, point). The depth error this introduces is at most that tolerance.
inline constexpr double kFlatAbsTol = 1e-12;  ///< [m]
inline constexpr double kFlatRelTol = 1e-9;
/// EPA stops when the support value in the nearest face's normal exceeds the face's offset by
/// less than kEpaAbsTol + kEpaRelTol * depth.
inline constexpr double kEpaAbsTol = 1e-12;  ///< [m]
inline constexpr double kEpaRelTol = 1e-10;
inline constexpr int kEpaMaxIterations = 64;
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

/// Penetration depth and direction of conv{a} and conv{b} when GJK found them intersecting.
/// `gjk` supplies the witness points of the flat cases; the radii only break sign ties of e
/// (orientationSign). Never throws, never returns NaN.
PenetrationResult penetrationDepth(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b,
                                   const GjkResult& gjk, EpaWorkspace& workspace, double r_a = 0.0,
                                   double r_b = 0.0);

/// Signed distance of two swept-sphere volumes V(r_a; a) and V(r_b; b) (1): GJK on the cores,
/// then d = d' - r_a - r_b (3) and witness points moved by the radii along v (4), (5); when the
/// cores intersect, d = -p - r_a - r_b with the EPA depth p, and e its direction. The radii are
/// applied after the core query, never inside its iterations.
PairDistance ssvDistance(std::span<const Eigen::Vector3d> a, double r_a,
                         std::span<const Eigen::Vector3d> b, double r_b, EpaWorkspace& workspace);

}  // namespace sca::reference
