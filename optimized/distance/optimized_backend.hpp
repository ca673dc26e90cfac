#pragma once
/// @file
/// The optimized distance backend ("optimized"): steps 2-3 of DESIGN.md with the results of the
/// reference backend (see tests/equivalence_distance_test.cpp for the measured agreement).
///  - Construction preprocesses the model: all generating points of all volumes contiguous in
///    structure-of-arrays form (padded to a multiple of 4), and the checked pairs grouped by
///    pair type with the volumes' offsets, counts and radii stored in the pair record.
///  - (2) one vectorized pass over all points (AVX2 by runtime dispatch, scalar fallback;
///    bitwise the reference's world points). Hulls of 3+ points are padded to blocks of 4.
///  - (3)-(5) exact closed forms for point-point, point-segment and segment-segment cores (the
///    spheres and capsules of the model), a lean GJK for hulls of 3+ points (AVX2 support search
///    by runtime dispatch); then the core's swept-sphere rule, and, when cores intersect (rare),
///    the core's penetration stage on copies of the two hulls (core/epa.hpp, a decision stated
///    in optimized/README.md).
/// Exact (to the tolerances of core/tolerances.hpp) for every swept-sphere pair. Allocation-free after
/// construction; one instance per thread.

#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/epa.hpp"
#include "optimized/distance/ssv_query.hpp"
#include "optimized/distance/transform_kernel.hpp"
#include "sca/distance.hpp"

namespace sca::optimized {

class OptimizedDistanceBackend final : public DistanceBackend {
 public:
  explicit OptimizedDistanceBackend(const Model& model);

  std::string_view name() const override { return "optimized"; }
  bool allocationFree() const override { return true; }
  void computeDistances(std::span<const Eigen::Isometry3d> X_WL, std::span<PairDistance> out) override;

  /// Pairs per type, for reports: point-point, point-segment, segment-segment, GJK.
  std::array<std::size_t, 4> pairTypeCounts() const {
    return {pp_.size(), ps_.size(), ss_.size(), hull_.size()};
  }

 private:
  struct PairRecord {
    std::int32_t out;         ///< index into Model::checked_pairs / out
    std::int32_t off_a, off_b;  ///< first point of each volume in the SoA arrays
    std::int32_t n_a, n_b;
    double r_a, r_b;
  };
  Hull hull(std::int32_t off, std::int32_t n) const {
    return {x_W_.data() + off, y_W_.data() + off, z_W_.data() + off, n};
  }
  V3 point(std::int32_t k) const { return {x_W_[k], y_W_[k], z_W_[k]}; }
  void write(const PairRecord& p, const CoreResult& core, PairDistance& out);
  /// The rare path: the core's penetration stage on the pair's hulls, copied to Eigen points.
  PairDistance penetrating(const PairRecord& p, const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b);

  std::size_t link_count_ = 0, pair_count_ = 0;
  std::vector<double> x_L_, y_L_, z_L_;      ///< generating points in their link frames (SoA)
  std::vector<std::int32_t> pose_offset_;    ///< per point: 16 * link
  std::vector<double> x_W_, y_W_, z_W_;      ///< the same in the world frame, per call (2)
  std::vector<PairRecord> pp_, ps_, ss_, hull_;  ///< ps_: a is the point (swapped flagged by n_a)
  TransformKernel transform_ = nullptr;
  GjkKernel gjk_ = nullptr;
  std::vector<Eigen::Vector3d> hull_a_, hull_b_;  ///< capacity: the largest volume's point count
  core::EpaWorkspace epa_;
};

}  // namespace sca::optimized
