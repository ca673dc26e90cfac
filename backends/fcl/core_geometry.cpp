// Convex hull of an SSV volume's generating points (see core_geometry.hpp).
#include "backends/fcl/core_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace sca::backend_detail {
namespace {

using Eigen::Vector3d;

/// Indices of the 2D convex hull (Andrew's monotone chain) of points projected on the plane
/// spanned by (u, v), counter-clockwise about u x v; collinear points are dropped.
std::vector<int> planarHull(const std::vector<Vector3d>& p, const std::vector<int>& idx,
                            const Vector3d& u, const Vector3d& v, double tol) {
  struct P2 { double x, y; int i; };
  std::vector<P2> q;
  q.reserve(idx.size());
  for (int i : idx) q.push_back({u.dot(p[i]), v.dot(p[i]), i});
  std::sort(q.begin(), q.end(), [](const P2& a, const P2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  // cross > tol * |ab| : strictly left turn (tolerance as a distance from the line)
  auto left = [tol](const P2& o, const P2& a, const P2& b) {
    const double cx = (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    const double len = std::hypot(b.x - o.x, b.y - o.y);
    return cx > tol * len;
  };
  std::vector<P2> h(2 * q.size() + 1);
  std::size_t k = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    while (k >= 2 && !left(h[k - 2], h[k - 1], q[i])) --k;
    h[k++] = q[i];
  }
  for (std::size_t i = q.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && !left(h[k - 2], h[k - 1], q[i])) --k;
    h[k++] = q[i];
  }
  std::vector<int> out;
  for (std::size_t i = 0; i + 1 < k; ++i) out.push_back(h[i].i);
  return out;
}

void basisOf(const Vector3d& n, Vector3d* u, Vector3d* v) {
  const Vector3d a = std::abs(n.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  *u = n.cross(a).normalized();
  *v = n.cross(*u);
}

}  // namespace

CoreGeometry computeConvexHull(std::span<const Vector3d> points) {
  if (points.empty()) throw std::invalid_argument("computeConvexHull: no generating points");
  CoreGeometry g;
  for (const auto& x : points) {
    if (!x.allFinite()) throw std::invalid_argument("computeConvexHull: non-finite generating point");
    g.centroid += x;
  }
  g.centroid /= static_cast<double>(points.size());
  double extent = 0.0;
  for (const auto& x : points) extent = std::max(extent, (x - g.centroid).norm());
  const double tol = 1e-10 + 1e-9 * extent;

  // Affine dimension by farthest points: p0, p1 farthest from p0, p2 farthest from the line,
  // p3 farthest from the plane.
  const Vector3d p0 = points[0];
  std::size_t i1 = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if ((points[i] - p0).norm() > (points[i1] - p0).norm()) i1 = i;
  if ((points[i1] - p0).norm() <= tol) {
    g.kind = CoreKind::kPoint;
    g.vertices = {g.centroid};
    return g;
  }
  const Vector3d u = (points[i1] - p0).normalized();
  std::size_t i2 = 0;
  double line_dist = -1.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vector3d r = points[i] - p0;
    const double dist = (r - u.dot(r) * u).norm();
    if (dist > line_dist) { line_dist = dist; i2 = i; }
  }
  if (line_dist <= tol) {
    g.kind = CoreKind::kSegment;
    std::size_t lo = 0, hi = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (u.dot(points[i]) < u.dot(points[lo])) lo = i;
      if (u.dot(points[i]) > u.dot(points[hi])) hi = i;
    }
    g.vertices = {points[lo], points[hi]};
    return g;
  }
  const Vector3d n = u.cross(points[i2] - p0).normalized();
  double plane_dist = 0.0;
  for (const auto& x : points) plane_dist = std::max(plane_dist, std::abs(n.dot(x - p0)));

  std::vector<Vector3d> p(points.begin(), points.end());
  std::vector<int> all(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) all[i] = static_cast<int>(i);

  std::vector<std::vector<int>> faces;  // in indices of p
  if (plane_dist <= tol) {
    g.kind = CoreKind::kPolygon;
    Vector3d a, b;
    basisOf(n, &a, &b);
    std::vector<int> ring = planarHull(p, all, a, b, tol);  // CCW about n
    faces.push_back(ring);
    std::reverse(ring.begin(), ring.end());
    faces.push_back(ring);                                  // CCW about -n
  } else {
    g.kind = CoreKind::kPolyhedron;
    std::set<std::vector<int>> seen;
    const int m = static_cast<int>(p.size());
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j)
        for (int k = j + 1; k < m; ++k) {
          Vector3d nn = (p[j] - p[i]).cross(p[k] - p[i]);
          const double len = nn.norm();
          if (len <= tol * std::max((p[j] - p[i]).norm(), (p[k] - p[i]).norm())) continue;
          nn /= len;
          bool above = false, below = false;
          std::vector<int> on;
          for (int t = 0; t < m; ++t) {
            const double s = nn.dot(p[t] - p[i]);
            if (s > tol) above = true;
            else if (s < -tol) below = true;
            else on.push_back(t);
            if (above && below) break;
          }
          if (above && below) continue;
          if (above) nn = -nn;  // outward normal: every point on or below the plane
          if (!seen.insert(on).second) continue;
          Vector3d a, b;
          basisOf(nn, &a, &b);
          std::vector<int> ring = planarHull(p, on, a, b, tol);
          if (ring.size() >= 3) faces.push_back(ring);
        }
  }
  // Keep only vertices used by faces; remap.
  std::vector<int> remap(p.size(), -1);
  for (auto& f : faces) {
    g.faces.push_back(static_cast<int>(f.size()));
    for (int& i : f) {
      if (remap[i] < 0) {
        remap[i] = static_cast<int>(g.vertices.size());
        g.vertices.push_back(p[i]);
      }
      g.faces.push_back(remap[i]);
    }
  }
  g.num_faces = static_cast<int>(faces.size());
  return g;
}

}  // namespace sca::backend_detail
