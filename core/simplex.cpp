// Johnson's distance sub-algorithm (Gilbert, Johnson, Keerthi 1988, Sec. V). See simplex.hpp.
#include "core/simplex.hpp"

#include <cmath>
#include <limits>

namespace sca::core {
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

}  // namespace sca::core
