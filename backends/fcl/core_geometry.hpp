#pragma once
/// @file
/// Internal to the FCL and libccd backends: the core of a swept-sphere volume (1) -- the convex
/// hull of its generating points -- classified by affine dimension, with hull faces for
/// fcl::Convex, and support-function helpers shared by both backends. No FCL or libccd types
/// appear here, so backends/ccd/ may include it.

#include <algorithm>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sca::backend_detail {

enum class CoreKind : unsigned char {
  kPoint,       ///< all points coincide (within the tolerance): the volume is a sphere
  kSegment,     ///< collinear: the volume is a capsule between the two extreme points
  kPolygon,     ///< coplanar: a flat convex polygon (both windings, so the mesh is closed)
  kPolyhedron,  ///< a solid convex polyhedron
};

/// The convex hull of a point set, in the points' frame.
struct CoreGeometry {
  CoreKind kind = CoreKind::kPoint;
  /// Hull vertices (a subset of the input points). kPoint: 1, kSegment: the 2 extreme points.
  std::vector<Eigen::Vector3d> vertices;
  /// Faces in fcl::Convex's format: [n, i_0 .. i_n-1, n, ...], counter-clockwise seen from
  /// outside. Empty for kPoint / kSegment.
  std::vector<int> faces;
  int num_faces = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< mean of the input points
};

/// Convex hull of `points` (at least one, all finite). Points closer than
/// tolerance = 1e-10 m + 1e-9 * extent to a line / plane of the others are treated as on it,
/// so the result differs from the exact hull by at most that tolerance.
/// Brute force over point triples, O(n^4): meant for the tens of points of an SSV volume;
/// runs once, at backend creation. @throws std::invalid_argument for empty or non-finite input.
CoreGeometry computeConvexHull(std::span<const Eigen::Vector3d> points);

/// max_i e . p_i over a point set (support value of its hull).
inline double supportValue(std::span<const Eigen::Vector3d> p, const Eigen::Vector3d& e) {
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& x : p) best = std::max(best, e.dot(x));
  return best;
}

/// The separation of two swept-sphere volumes along a unit direction e (b moving along +e):
/// s(e) = min_b e.x - max_a e.x - r_a - r_b. For every unit e, s(e) <= the true signed distance
/// (a separating-axis lower bound), with equality at the optimal direction. So any e gives a
/// safe-side distance, and the best of several candidates is still safe.
inline double separationAlong(std::span<const Eigen::Vector3d> p_W_a, double r_a,
                              std::span<const Eigen::Vector3d> p_W_b, double r_b,
                              const Eigen::Vector3d& e) {
  return -supportValue(p_W_b, -e) - supportValue(p_W_a, e) - r_a - r_b;
}

}  // namespace sca::backend_detail
