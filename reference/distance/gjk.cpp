// GJK on point hulls (Gilbert, Johnson, Keerthi 1988; van den Bergen 1999; Ericson ch. 9.5).
#include "reference/distance/gjk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sca::reference {
namespace {

// Affine independence thresholds of the sub-algorithm, relative to the subset's edge lengths:
// a triangle counts as degenerate when sin^2(angle between its edges) <= kFlatRel2, a
// tetrahedron when its normalised volume |det E| / prod |e_k| <= kFlatRel1. A skipped subset
// that is only nearly degenerate lies within sqrt(kFlatRel2) * edge length of its faces, so
// the error this introduces is <= 1e-10 * (simplex size).
constexpr double kFlatRel2 = 1e-20;
constexpr double kFlatRel1 = 1e-10;

// One candidate of the sub-algorithm: the nearest point of the affine hull of the subset
// `mask` of `s`, when it lies in the subset's convex hull.
struct Candidate {
  bool feasible = false;
  std::array<double, 4> lambda{};
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
};

Candidate projectSubset(const Simplex& s, unsigned mask) {
  std::array<int, 4> idx{};
  int k = 0;
  for (int i = 0; i < s.size; ++i)
    if (mask & (1u << i)) idx[k++] = i;
  Candidate c;
  const Eigen::Vector3d& y0 = s.w[idx[0]];
  std::array<double, 4> mu{};  // weights of y_1..y_{k-1} in x = y0 + sum mu_i (y_i - y0)
  if (k == 1) {
    c.feasible = true;
    c.lambda[idx[0]] = 1.0;
    c.v = y0;
    return c;
  }
  if (k == 2) {
    const Eigen::Vector3d e1 = s.w[idx[1]] - y0;
    const double e1e1 = e1.squaredNorm();
    if (!(e1e1 > std::numeric_limits<double>::min())) return c;  // repeated point
    mu[1] = -y0.dot(e1) / e1e1;
  } else if (k == 3) {
    const Eigen::Vector3d e1 = s.w[idx[1]] - y0, e2 = s.w[idx[2]] - y0;
    const double g11 = e1.squaredNorm(), g22 = e2.squaredNorm(), g12 = e1.dot(e2);
    const double det = g11 * g22 - g12 * g12;  // = |e1 x e2|^2
    if (!(det > kFlatRel2 * g11 * g22) || !(det > 0.0)) return c;  // collinear
    const double r1 = -y0.dot(e1), r2 = -y0.dot(e2);
    mu[1] = (r1 * g22 - r2 * g12) / det;
    mu[2] = (g11 * r2 - g12 * r1) / det;
  } else {
    // Tetrahedron: the origin's projection onto a 3-D affine hull is the origin itself, so solve
    // E mu = -y0 by Cramer's rule.
    const Eigen::Vector3d e1 = s.w[idx[1]] - y0, e2 = s.w[idx[2]] - y0, e3 = s.w[idx[3]] - y0;
    const double det = e1.cross(e2).dot(e3);
    const double scale = std::sqrt(e1.squaredNorm() * e2.squaredNorm() * e3.squaredNorm());
    if (!(std::abs(det) > kFlatRel1 * scale)) return c;  // coplanar
    mu[1] = -y0.cross(e2).dot(e3) / det;
    mu[2] = -e1.cross(y0).dot(e3) / det;
    mu[3] = -e1.cross(e2).dot(y0) / det;
  }
  double mu_sum = 0.0;
  for (int i = 1; i < k; ++i) {
    if (!(mu[i] >= 0.0)) return c;
    mu_sum += mu[i];
  }
  const double lambda0 = 1.0 - mu_sum;
  if (!(lambda0 >= 0.0)) return c;
  c.feasible = true;
  c.lambda[idx[0]] = lambda0;
  c.v = lambda0 * y0;
  for (int i = 1; i < k; ++i) {
    c.lambda[idx[i]] = mu[i];
    c.v += mu[i] * s.w[idx[i]];
  }
  return c;
}

// Subsets of a 4-simplex ordered by size, so that on equal norms the smaller subset wins.
constexpr std::array<unsigned, 15> kSubsetsBySize = {1, 2, 4, 8, 3, 5, 6, 9, 10, 12, 7, 11, 13, 14, 15};

}  // namespace

Eigen::Vector3d reduceToNearest(Simplex& s) {
  const unsigned all = (1u << s.size) - 1u;
  Candidate best;
  double best_norm2 = std::numeric_limits<double>::infinity();
  unsigned best_mask = 1;
  for (const unsigned mask : kSubsetsBySize) {
    if ((mask & ~all) != 0u) continue;
    const Candidate c = projectSubset(s, mask);
    if (!c.feasible) continue;
    const double n2 = c.v.squaredNorm();
    if (n2 < best_norm2) {
      best_norm2 = n2;
      best = c;
      best_mask = mask;
    }
  }
  // Singletons are always feasible, so `best` is set. Compact the simplex to the chosen subset.
  Simplex reduced;
  for (int i = 0; i < s.size; ++i) {
    if (best_mask & (1u << i)) {
      reduced.push(s.w[i], s.ia[i], s.ib[i]);
      reduced.lambda[reduced.size - 1] = best.lambda[i];
    }
  }
  s = reduced;
  return best.v;
}

GjkResult gjkDistance(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b) {
  GjkResult r;
  Simplex& s = r.simplex;
  s.push(b[0] - a[0], 0, 0);
  s.lambda[0] = 1.0;
  Eigen::Vector3d v = s.w[0];
  double lower = 0.0;  // lower bound of d': max over iterations of v.w / |v|
  GjkStatus status = GjkStatus::kNotConverged;

  for (r.iterations = 1; r.iterations <= kGjkMaxIterations; ++r.iterations) {
    const double vv = v.squaredNorm();
    if (vv <= kGjkIntersectTol * kGjkIntersectTol) {
      status = GjkStatus::kIntersecting;
      break;
    }
    // Support point of D = B - A in direction -v: w = b_j - a_i with a_i maximising a.v and b_j
    // minimising b.v. Every z in D has z.v >= w.v, so |z| >= w.v / |v| (van den Bergen 1999).
    const std::int32_t ia = supportIndex(a, v);
    const std::int32_t ib = supportIndex(b, -v);
    const Eigen::Vector3d w = b[ib] - a[ia];
    const double v_norm = std::sqrt(vv);
    lower = std::max(lower, w.dot(v) / v_norm);
    if (v_norm - lower <= kGjkAbsTol + kGjkRelTol * v_norm) {
      status = GjkStatus::kSeparated;
      break;
    }
    // A support point already in the simplex, or no decrease of |v|, means no progress is left
    // but rounding: in exact arithmetic both imply v.w = |v|^2, i.e. v is optimal.
    if (s.contains(ia, ib)) {
      status = GjkStatus::kSeparated;
      break;
    }
    Simplex next = s;
    next.push(w, ia, ib);
    const Eigen::Vector3d v_next = reduceToNearest(next);
    if (!(v_next.squaredNorm() < vv)) {
      status = GjkStatus::kSeparated;
      break;
    }
    s = next;
    v = v_next;
    if (s.size == 4) {  // the nearest point is inside a tetrahedron of D: the origin
      status = GjkStatus::kIntersecting;
      break;
    }
  }
  r.iterations = std::min(r.iterations, kGjkMaxIterations);

  r.p_a.setZero();
  r.p_b.setZero();
  for (int k = 0; k < s.size; ++k) {
    r.p_a += s.lambda[k] * a[s.ia[k]];
    r.p_b += s.lambda[k] * b[s.ib[k]];
  }
  r.v = v;
  r.status = status;
  switch (status) {
    case GjkStatus::kSeparated: r.distance = v.norm(); break;
    case GjkStatus::kIntersecting: r.distance = 0.0; break;
    case GjkStatus::kNotConverged: r.distance = std::max(lower, 0.0); break;  // safe side
  }
  return r;
}

}  // namespace sca::reference
