// Exact convex hull of a few points by brute force over triples (small_hull.hpp).
#include "io/small_hull.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

namespace sca::detail {
namespace {

constexpr double kRelativeEps = 1e-9;  // length tolerance, relative to the points' extent

double pointSegmentDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - x).norm();
}

}  // namespace

std::vector<int> planarHull(std::span<const Eigen::Vector3d> points, std::span<const int> indices,
                            const Eigen::Vector3d& normal, double eps) {
  const Eigen::Vector3d u = normal.unitOrthogonal();
  const Eigen::Vector3d w = normal.cross(u);
  struct P2 {
    double x, y;
    int index;
  };
  std::vector<P2> q;
  q.reserve(indices.size());
  for (const int i : indices) q.push_back({u.dot(points[i]), w.dot(points[i]), i});
  std::sort(q.begin(), q.end(), [](const P2& a, const P2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  // cross(o, a, b) > eps |a - o|: b is left of o->a by more than eps.
  auto left = [eps](const P2& o, const P2& a, const P2& b) {
    const double cross = (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    return cross > eps * std::hypot(a.x - o.x, a.y - o.y);
  };
  std::vector<P2> chain;
  chain.reserve(2 * q.size() + 1);
  for (int pass = 0; pass < 2; ++pass) {  // lower hull, then upper hull
    const std::size_t start = chain.size();
    for (std::size_t n = 0; n < q.size(); ++n) {
      const P2& p = pass == 0 ? q[n] : q[q.size() - 1 - n];
      while (chain.size() >= start + 2 && !left(chain[chain.size() - 2], chain.back(), p)) chain.pop_back();
      chain.push_back(p);
    }
    chain.pop_back();  // the last point starts the other half
  }
  std::vector<int> loop;
  for (const auto& p : chain) loop.push_back(p.index);
  // All points (nearly) coincident or collinear: keep the two extremes.
  if (loop.size() < 2 && !q.empty()) loop = {q.front().index, q.back().index};
  return loop;
}

double SmallHull::grownVolume(double r) const {
  return volume_ + area_ * r + mean_curvature_ * r * r + 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

double SmallHull::radiusForVolume(double target, double /*guess*/) const {
  if (target <= volume_) return 0.0;
  // grownVolume is increasing and convex on r >= 0; Newton from an upper bound descends monotonically.
  double r = std::cbrt(target / (4.0 / 3.0 * std::numbers::pi));
  for (int it = 0; it < 50; ++it) {
    const double f = grownVolume(r) - target;
    const double df = area_ + 2.0 * mean_curvature_ * r + 4.0 * std::numbers::pi * r * r;
    if (df <= 0.0) break;
    const double step = f / df;
    r -= step;
    if (r < 0.0) return 0.0;
    if (std::abs(step) <= 1e-14 * r) break;
  }
  return r;
}

void SmallHull::addEdges(const Facet& f) {
  for (std::size_t e = 0; e < f.loop.size(); ++e) {
    const int u = f.loop[e], v = f.loop[(e + 1) % f.loop.size()];
    const auto twin = std::find_if(open_edges_.begin(), open_edges_.end(), [&](const Edge& g) { return g.u == v && g.v == u; });
    if (twin == open_edges_.end()) {
      open_edges_.push_back({u, v, f.normal});
      continue;
    }
    // (1/2) length x exterior dihedral angle: Steiner's r^2 coefficient of a polytope.
    const double angle = std::acos(std::clamp(f.normal.dot(twin->normal), -1.0, 1.0));
    mean_curvature_ += 0.5 * (p_[u] - p_[v]).norm() * angle;
    open_edges_.erase(twin);
  }
}

SmallHull::Facet& SmallHull::addFacet(const Eigen::Vector3d& normal, double offset) {
  if (facet_count_ == facets_.size()) facets_.emplace_back();
  Facet& f = facets_[facet_count_++];
  f.normal = normal;
  f.offset = offset;
  f.loop.clear();
  return f;
}

void SmallHull::findFacets(double eps, double extent) {
  const int n = static_cast<int>(p_.size());
  std::vector<int> on_plane;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int l = j + 1; l < n; ++l) {
        Eigen::Vector3d normal = (p_[j] - p_[i]).cross(p_[l] - p_[i]);
        const double len = normal.norm();
        if (len <= eps * extent) continue;  // (nearly) collinear triple
        normal /= len;
        const double offset = normal.dot(p_[i]);
        double above = -std::numeric_limits<double>::infinity(), below = std::numeric_limits<double>::infinity();
        std::uint64_t key = 0;
        for (int m = 0; m < n; ++m) {
          const double s = normal.dot(p_[m]) - offset;
          above = std::max(above, s);
          below = std::min(below, s);
          if (std::abs(s) <= eps) key |= std::uint64_t{1} << m;
        }
        if (above > eps && below < -eps) continue;  // points on both sides: not a facet
        if (std::find(facet_keys_.begin(), facet_keys_.end(), key) != facet_keys_.end()) continue;
        if (above > eps) normal = -normal;  // outward
        facet_keys_.push_back(key);
        Facet& f = addFacet(normal, normal.dot(p_[i]));
        if (std::popcount(key) == 3) {  // a triangle (general position): its loop is the triple
          f.loop.assign({i, j, l});
          if (normal.dot((p_[j] - p_[i]).cross(p_[l] - p_[i])) < 0.0) std::swap(f.loop[1], f.loop[2]);
          continue;
        }
        on_plane.clear();
        for (int m = 0; m < n; ++m)
          if (key & (std::uint64_t{1} << m)) on_plane.push_back(m);
        f.loop = planarHull(p_, on_plane, normal, eps);
      }
    }
  }
}

void SmallHull::build(std::span<const Eigen::Vector3d> points) {
  p_.assign(points.begin(), points.end());
  rank_ = 2;
  valid_ = true;
  facet_count_ = 0;
  facet_keys_.clear();
  open_edges_.clear();
  volume_ = area_ = mean_curvature_ = 0.0;
  const int n = static_cast<int>(p_.size());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : p_) centroid += p;
  centroid /= n;
  double extent = 0.0;
  for (const auto& p : p_) extent = std::max(extent, (p - centroid).norm());
  const double eps = kRelativeEps * extent;

  // Rank: farthest pair, farthest from its line, farthest from that plane.
  auto farthest = [&](auto&& dist) {
    int best = 0;
    double best_d = -1.0;
    for (int i = 0; i < n; ++i)
      if (const double d = dist(p_[i]); d > best_d) best_d = d, best = i;
    return std::pair{best, best_d};
  };
  const int ia = farthest([&](const Eigen::Vector3d& x) { return (x - p_[0]).norm(); }).first;
  const auto [ib, length] = farthest([&](const Eigen::Vector3d& x) { return (x - p_[ia]).norm(); });
  if (length <= eps) {
    rank_ = 0;
    a_ = b_ = p_[ia];
    return;
  }
  const Eigen::Vector3d dir = (p_[ib] - p_[ia]) / length;
  const auto [ic, height] = farthest([&](const Eigen::Vector3d& x) {
    const Eigen::Vector3d d = x - p_[ia];
    return (d - d.dot(dir) * dir).norm();
  });
  if (height <= eps) {
    rank_ = 1;
    a_ = p_[ia];
    b_ = p_[ib];
    mean_curvature_ = std::numbers::pi * length;  // edge with exterior angle 2 pi
    return;
  }
  const Eigen::Vector3d n0 = (p_[ib] - p_[ia]).cross(p_[ic] - p_[ia]).normalized();
  const double thickness = farthest([&](const Eigen::Vector3d& x) { return std::abs(n0.dot(x - p_[ia])); }).second;

  if (thickness > eps) {
    rank_ = 3;
    findFacets(eps, extent);
  }
  if (rank_ != 3 || facet_count_ < 4) {  // flat, or too thin for a solid facet set: flat
    rank_ = 2;
    facet_count_ = 0;
    std::vector<int> all(n);
    for (int i = 0; i < n; ++i) all[i] = i;
    Facet& top = addFacet(n0, n0.dot(p_[ia]));
    top.loop = planarHull(p_, all, n0, eps);
    Facet& bottom = addFacet(-n0, -n0.dot(p_[ia]));
    bottom.loop.assign(facets_[0].loop.rbegin(), facets_[0].loop.rend());
  }
  for (std::size_t k = 0; k < facet_count_; ++k) {
    const Facet& f = facets_[k];
    Eigen::Vector3d twice_area = Eigen::Vector3d::Zero();
    for (std::size_t e = 0; e < f.loop.size(); ++e) twice_area += p_[f.loop[e]].cross(p_[f.loop[(e + 1) % f.loop.size()]]);
    const double a = 0.5 * std::abs(twice_area.dot(f.normal));
    area_ += a;
    volume_ += a * (f.offset - f.normal.dot(centroid)) / 3.0;  // divergence theorem, cone from the centroid
    addEdges(f);
  }
  if (rank_ == 2 || volume_ < 0.0) volume_ = 0.0;
  valid_ = open_edges_.empty();
}

double SmallHull::distanceToFacet(const Facet& f, const Eigen::Vector3d& x, double height) const {
  const Eigen::Vector3d y = x - height * f.normal;  // projection onto the facet's plane
  double best = std::numeric_limits<double>::infinity();
  bool inside = true;
  for (std::size_t e = 0; e < f.loop.size(); ++e) {
    const Eigen::Vector3d& u = p_[f.loop[e]];
    const Eigen::Vector3d& v = p_[f.loop[(e + 1) % f.loop.size()]];
    if (f.normal.cross(v - u).dot(y - u) >= 0.0) continue;  // inner side of this edge
    inside = false;
    best = std::min(best, pointSegmentDistance(x, u, v));
  }
  return inside ? std::abs(height) : best;
}

double SmallHull::distance(const Eigen::Vector3d& x) const {
  switch (rank_) {
    case 0: return (x - a_).norm();
    case 1: return pointSegmentDistance(x, a_, b_);
    case 2: {
      const double s = facets_[0].normal.dot(x) - facets_[0].offset;
      return distanceToFacet(s >= 0.0 ? facets_[0] : facets_[1], x, std::abs(s));
    }
    default: break;
  }
  double best = std::numeric_limits<double>::infinity();
  bool outside = false;
  for (std::size_t k = 0; k < facet_count_; ++k) {
    const Facet& f = facets_[k];
    const double s = f.normal.dot(x) - f.offset;
    if (s <= 0.0) continue;
    outside = true;
    if (s < best) best = std::min(best, distanceToFacet(f, x, s));
  }
  return outside ? best : 0.0;
}

}  // namespace sca::detail
