#pragma once
/// @file
/// Collision meshes and their swept-sphere fit (1). A mesh link of a URDF becomes one volume:
/// the convex hull of k generating points grown by a radius r that contains every vertex of the
/// mesh's convex hull, with the smallest volume found for k = 1..max_points (README.md,
/// "Bringing your own robot"). Used by loadModel, `sca fit`, the MJCF reader and the viewer.

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace sca {

/// A triangle mesh in its file's frame, scaled. Vertices [m]; triangles index vertices.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::int32_t, 3>> triangles;
};

/// Read STL (ASCII or binary), COLLADA (.dae) or Wavefront OBJ with assimp: every mesh of the
/// file's node tree in the root's frame (COLLADA's up_axis is ignored, as ROS tools do; its
/// <unit> is applied), each vertex multiplied component-wise by `scale` (URDF <mesh scale>).
/// @throws ModelError naming the file: unreadable, no triangles, a non-finite vertex.
TriangleMesh loadCollisionMesh(const std::filesystem::path& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

/// The vertices of the convex hull of `points` (qhull; a flat or collinear set handled exactly:
/// its 2-D hull or its two end points) and the hull's volume [m^3] (0 when flat).
struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;
  double volume = 0.0;
};
/// @throws std::invalid_argument for no points or a non-finite point.
ConvexHull convexHull(std::span<const Eigen::Vector3d> points);

/// Volume of a swept-sphere volume (1): the convex hull P of `points` grown by `radius`, exact by
/// Steiner's formula V(P) + S(P) r + M(P) r^2 + 4/3 pi r^3 (S the surface area, M the sum over
/// P's edges of length times exterior dihedral angle / 2; flat, collinear and single points too).
double ssvVolume(std::span<const Eigen::Vector3d> points, double radius);

/// Distance from `x` to the convex hull of `points` (0 inside), exact.
double distanceToHull(const Eigen::Vector3d& x, std::span<const Eigen::Vector3d> points);

/// One fitted volume.
struct SsvFit {
  std::vector<Eigen::Vector3d> points;  ///< k generating points, in the frame of the input
  double radius = 0.0;                  ///< [m]
  double volume = 0.0;                  ///< ssvVolume(points, radius) [m^3]
  /// Best volume found for each k = 1..max_points (volume_by_k[k - 1]).
  std::vector<double> volume_by_k;
  /// Largest distance of an input point outside the volume (<= 0: every point contained) [m].
  double max_violation = 0.0;
};

/// Fit a swept-sphere volume that contains every point of `points` (usually the vertices of a
/// mesh's convex hull) with the smallest volume found, for k = 1..max_points generating points,
/// and keep the smallest k whose volume is within kFitVolumeTolerance of the best k.
/// Deterministic: seeded pattern search from principal-axis seeds. Flat and collinear inputs are
/// fitted too. @throws std::invalid_argument for no points, a non-finite point or max_points < 1.
SsvFit fitSsv(std::span<const Eigen::Vector3d> points, std::int32_t max_points = 8, std::uint32_t seed = 1);

/// The k rule of fitSsv: the smallest k with volume <= (1 + kFitVolumeTolerance) * best volume.
inline constexpr double kFitVolumeTolerance = 0.05;

}  // namespace sca
