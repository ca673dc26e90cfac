// Steps 4-5, shared by every implementation: the n_p closest pairs (III.A) and their contact
// points in both link frames (6)-(9).
#include <algorithm>

#include "sca/distance.hpp"

namespace sca {
namespace {

// Strict order of candidates: by distance, ties by pair index.
bool closer(double d_x, PairIndex x, double d_y, PairIndex y) { return d_x < d_y || (d_x == d_y && x < y); }

}  // namespace

std::size_t selectClosestPairs(const Model& model, std::span<const PairDistance> all,
                               std::span<const Eigen::Isometry3d> X_WL, std::size_t n_p,
                               std::span<ContactPair> out) {
  const std::size_t n = std::min({n_p, all.size(), out.size()});
  if (n == 0) return 0;
  // Bounded insertion into the sorted prefix out[0, count): O(N n_p), no storage beyond `out`.
  std::size_t count = 0;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const auto pair = static_cast<PairIndex>(k);
    const double d = all[k].distance;
    if (count == n && !closer(d, pair, out[n - 1].world.distance, out[n - 1].pair)) continue;
    std::size_t slot = count < n ? count++ : n - 1;  // the last entry drops out when full
    while (slot > 0 && closer(d, pair, out[slot - 1].world.distance, out[slot - 1].pair)) {
      out[slot].pair = out[slot - 1].pair;
      out[slot].world = out[slot - 1].world;
      --slot;
    }
    out[slot].pair = pair;
    out[slot].world = all[k];
  }
  for (std::size_t i = 0; i < n; ++i) {
    ContactPair& c = out[i];
    const VolumePair& vp = model.checked_pairs[c.pair];
    c.volume_a = vp.a;
    c.volume_b = vp.b;
    c.link_a = model.volumes[vp.a].link;
    c.link_b = model.volumes[vp.b].link;
    const Eigen::Isometry3d X_LaW = X_WL[c.link_a].inverse(Eigen::Isometry);
    const Eigen::Isometry3d X_LbW = X_WL[c.link_b].inverse(Eigen::Isometry);
    // Both points in both link frames; d_ij (13) is the same in either.
    c.p_La_a = X_LaW * c.world.p_W_a;  // (6)
    c.p_La_b = X_LaW * c.world.p_W_b;  // (7)
    c.p_Lb_a = X_LbW * c.world.p_W_a;  // (8)
    c.p_Lb_b = X_LbW * c.world.p_W_b;  // (9)
  }
  return n;
}

}  // namespace sca
