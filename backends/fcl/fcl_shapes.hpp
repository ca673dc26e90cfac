#pragma once
/// @file
/// Internal to backends/fcl: how a swept-sphere volume (1) becomes FCL 0.7 shapes (the mapping
/// table of backends/README.md), shared by the certified and the plain FCL backends. Includes
/// FCL, so it is included only by this folder's .cpp files, never by a public header.

#include <fcl/geometry/collision_geometry.h>

#include <algorithm>
#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "backends/fcl/core_geometry.hpp"
#include "sca/model.hpp"

namespace sca::backend_detail {

/// One volume as FCL sees it.
struct FclVolume {
  std::shared_ptr<fcl::CollisionGeometryd> shape;       ///< Sphere(r) / Capsule(r, l) / Convex core
  std::shared_ptr<fcl::CollisionGeometryd> core_shape;  ///< the core alone: Sphere(0) / Capsule(0, l) / Convex
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  ///< FCL shape frame S in link frame L
  double radius = 0.0;        ///< r of (1)
  double post_radius = 0.0;   ///< radius subtracted after the query: r for Convex cores, else 0
  double core_diameter = 0.0; ///< largest distance between two hull vertices [m]
  LinkIndex link = kNoIndex;
  CoreKind kind = CoreKind::kPoint;
  std::vector<Eigen::Vector3d> hull_L;  ///< core hull vertices in L (support functions)
  Eigen::Vector3d centroid_L = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_L = Eigen::Vector3d::Zero();  ///< segment direction (kSegment) or plane normal (kPolygon)
  std::vector<Eigen::Vector3d> face_normals_L;  ///< outward face normals (kPolyhedron): candidate directions
  /// Sphere / capsule volumes: the same shape with radius r/4 and r/32 (else = shape).
  std::array<std::shared_ptr<fcl::CollisionGeometryd>, 2> shrunk;
  std::array<double, 2> shrunk_radius{};
};

/// The FCL shapes of one volume (backends/README.md "How volumes map to FCL shapes").
/// @throws std::invalid_argument for a volume with no points, a non-finite point or a negative /
/// non-finite radius.
FclVolume makeFclVolume(const CollisionVolume& v);

/// A lower bound on the signed distance of two volumes that holds whatever their poses: two
/// convex cores overlap by at most the smaller one's diameter, so
/// d >= -min(diam_a, diam_b) - r_a - r_b. What a backend reports when FCL gives no answer.
inline double poseIndependentLowerBound(const FclVolume& a, const FclVolume& b) {
  return -std::min(a.core_diameter, b.core_diameter) - a.radius - b.radius;
}

}  // namespace sca::backend_detail
