#pragma once
// Internal: the exact convex hull of a few points (the generating points of one swept-sphere
// volume, at most 64), its Steiner coefficients and exact point distances. Built by brute force
// over point triples, which is exact for coplanar facets, collinear and coincident points.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace sca::detail {

/// Indices (into `points`) of the convex polygon of coplanar points, counter-clockwise seen
/// from +normal, collinear points dropped (monotone chain). `eps` is a length tolerance.
std::vector<int> planarHull(std::span<const Eigen::Vector3d> points, std::span<const int> indices,
                            const Eigen::Vector3d& normal, double eps);

class SmallHull {
 public:
  static constexpr int kMaxPoints = 64;

  /// Rebuilds the hull of `points` (1..kMaxPoints); reuses its buffers.
  void build(std::span<const Eigen::Vector3d> points);

  int rank() const { return rank_; }  ///< 0 point, 1 segment, 2 flat polygon, 3 solid
  /// Every facet edge met its twin facet: the facets close. An invalid hull (rounding trouble on
  /// nearly degenerate input) must not be trusted for inside tests.
  bool valid() const { return valid_; }
  /// Steiner coefficients: V(P + rB) = volume + area r + mean_curvature r^2 + 4/3 pi r^3.
  double volume() const { return volume_; }
  double area() const { return area_; }
  double meanCurvatureIntegral() const { return mean_curvature_; }
  double grownVolume(double radius) const;
  /// Smallest r >= 0 with grownVolume(r) >= target (target > volume()).
  double radiusForVolume(double target, double guess) const;

  /// Exact distance from x to the hull (0 inside).
  double distance(const Eigen::Vector3d& x) const;

 private:
  struct Facet {
    Eigen::Vector3d normal;  // outward unit normal; inside: normal . x <= offset
    double offset = 0.0;
    std::vector<int> loop;   // polygon, counter-clockwise seen from outside
  };
  double distanceToFacet(const Facet& f, const Eigen::Vector3d& x, double height) const;
  void addEdges(const Facet& f);
  void findFacets(double eps, double extent);
  Facet& addFacet(const Eigen::Vector3d& normal, double offset);

  std::vector<Eigen::Vector3d> p_;
  int rank_ = 0;
  bool valid_ = true;
  Eigen::Vector3d a_ = Eigen::Vector3d::Zero(), b_ = Eigen::Vector3d::Zero();  // rank 0, 1
  std::vector<Facet> facets_;  // the first facet_count_ are this hull's (buffers reused)
  std::size_t facet_count_ = 0;
  std::vector<std::uint64_t> facet_keys_;
  struct Edge {
    int u, v;
    Eigen::Vector3d normal;
  };
  std::vector<Edge> open_edges_;
  double volume_ = 0.0, area_ = 0.0, mean_curvature_ = 0.0;
};

}  // namespace sca::detail
