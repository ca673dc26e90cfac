// The optimized distance backend: SoA points, vectorized (2), closed forms and lean GJK (3)-(5).
#include "optimized/distance/optimized_backend.hpp"

#include <algorithm>
#include <cassert>
#include <memory>

#include "src/registry.hpp"

namespace sca::optimized {

static_assert(sizeof(Eigen::Isometry3d) == 16 * sizeof(double), "Isometry3d stores a 4x4 column-major matrix");

OptimizedDistanceBackend::OptimizedDistanceBackend(const Model& model)
    : link_count_(model.kinematics.links.size()), transform_(selectTransformKernel()), gjk_(selectGjkKernel()) {
  std::vector<std::int32_t> first(model.volumes.size());
  for (std::size_t v = 0; v < model.volumes.size(); ++v) {
    const CollisionVolume& vol = model.volumes[v];
    // Hulls of 3+ points (the GJK's) start on a multiple of 4 and are padded to one with copies
    // of their point 0 (same link: bitwise the same world point), for the 4-wide support search.
    const bool padded = vol.p_L.size() >= 3;
    auto push = [&](const Eigen::Vector3d& p, std::int32_t link) {
      x_L_.push_back(p.x());
      y_L_.push_back(p.y());
      z_L_.push_back(p.z());
      pose_offset_.push_back(16 * link);
    };
    if (padded)
      while (x_L_.size() % 4 != 0) push(Eigen::Vector3d::Zero(), 0);
    first[v] = static_cast<std::int32_t>(x_L_.size());
    for (const Eigen::Vector3d& p : vol.p_L) push(p, vol.link);
    if (padded)
      while (x_L_.size() % 4 != 0) push(vol.p_L.front(), vol.link);
  }
  while (x_L_.size() % 4 != 0) {  // padding for the 4-wide kernel: the root's pose, point 0
    x_L_.push_back(0.0);
    y_L_.push_back(0.0);
    z_L_.push_back(0.0);
    pose_offset_.push_back(0);
  }
  std::size_t max_points = 1;
  for (const CollisionVolume& vol : model.volumes) max_points = std::max(max_points, vol.p_L.size());
  hull_a_.assign(max_points, Eigen::Vector3d::Zero());
  hull_b_.assign(max_points, Eigen::Vector3d::Zero());
  x_W_.resize(x_L_.size());
  y_W_.resize(x_L_.size());
  z_W_.resize(x_L_.size());
  pair_count_ = model.checked_pairs.size();
  for (std::size_t k = 0; k < model.checked_pairs.size(); ++k) {
    const VolumePair& vp = model.checked_pairs[k];
    const CollisionVolume& a = model.volumes[vp.a];
    const CollisionVolume& b = model.volumes[vp.b];
    const PairRecord rec{static_cast<std::int32_t>(k), first[vp.a], first[vp.b],
                         static_cast<std::int32_t>(a.p_L.size()), static_cast<std::int32_t>(b.p_L.size()),
                         a.radius, b.radius};
    if (rec.n_a == 1 && rec.n_b == 1) pp_.push_back(rec);
    else if ((rec.n_a == 1 && rec.n_b == 2) || (rec.n_a == 2 && rec.n_b == 1)) ps_.push_back(rec);
    else if (rec.n_a == 2 && rec.n_b == 2) ss_.push_back(rec);
    else hull_.push_back(rec);
  }
}

void OptimizedDistanceBackend::write(const PairRecord& p, const CoreResult& core, PairDistance& out) {
  const Eigen::Vector3d p_a(core.p_a.x, core.p_a.y, core.p_a.z), p_b(core.p_b.x, core.p_b.y, core.p_b.z);
  // (3)-(5) by the core's swept-sphere rule; intersecting cores go to the core's penetration stage.
  if (!core.intersecting && core::separatedSweptSpheres(p_a, p_b, p_b - p_a, core.distance, core.converged, p.r_a,
                                                        p.r_b, out))
    return;
  out = penetrating(p, p_a, p_b);
}

PairDistance OptimizedDistanceBackend::penetrating(const PairRecord& p, const Eigen::Vector3d& p_a,
                                                   const Eigen::Vector3d& p_b) {
  for (std::int32_t k = 0; k < p.n_a; ++k) hull_a_[k] = {x_W_[p.off_a + k], y_W_[p.off_a + k], z_W_[p.off_a + k]};
  for (std::int32_t k = 0; k < p.n_b; ++k) hull_b_[k] = {x_W_[p.off_b + k], y_W_[p.off_b + k], z_W_[p.off_b + k]};
  return core::penetratingSweptSpheres({hull_a_.data(), static_cast<std::size_t>(p.n_a)}, p.r_a,
                                       {hull_b_.data(), static_cast<std::size_t>(p.n_b)}, p.r_b, p_a, p_b, epa_);
}

void OptimizedDistanceBackend::computeDistances(std::span<const Eigen::Isometry3d> X_WL,
                                                std::span<PairDistance> out) {
  assert(X_WL.size() == link_count_ && out.size() == pair_count_ &&
         "computeDistances: X_WL.size() == links, out.size() == checked pairs");
  const PointsSoA p_L{x_L_.data(), y_L_.data(), z_L_.data(), pose_offset_.data(), x_L_.size()};
  transform_(p_L, X_WL.data()->data(), x_W_.data(), y_W_.data(), z_W_.data());  // (2)

  auto separatedOrPenetrating = [](V3 p_a, V3 p_b) {
    const double d = std::sqrt(norm2(p_b - p_a));
    return CoreResult{p_a, p_b, d, !(d > core::kGjkIntersectTol), true};
  };
  for (const PairRecord& p : pp_)
    write(p, separatedOrPenetrating(point(p.off_a), point(p.off_b)), out[p.out]);
  for (const PairRecord& p : ps_) {
    if (p.n_a == 1) {
      const V3 x = point(p.off_a);
      write(p, separatedOrPenetrating(x, closestPointSegment(point(p.off_b), point(p.off_b + 1), x)), out[p.out]);
    } else {
      const V3 x = point(p.off_b);
      write(p, separatedOrPenetrating(closestPointSegment(point(p.off_a), point(p.off_a + 1), x), x), out[p.out]);
    }
  }
  for (const PairRecord& p : ss_) {
    V3 c_a, c_b;
    closestSegmentSegment(point(p.off_a), point(p.off_a + 1), point(p.off_b), point(p.off_b + 1), c_a, c_b);
    write(p, separatedOrPenetrating(c_a, c_b), out[p.out]);
  }
  for (const PairRecord& p : hull_) write(p, gjk_(hull(p.off_a, p.n_a), hull(p.off_b, p.n_b)), out[p.out]);
}

namespace {
const detail::DistanceRegistry::Registrar kRegistrar{
    "optimized", "SoA points, AVX2 transform, closed-form sphere/capsule cores, lean GJK; core EPA when cores intersect",
    [](const Model& m) { return std::make_unique<OptimizedDistanceBackend>(m); }};
}  // namespace

}  // namespace sca::optimized
