// The penetration stage on raw doubles, and the choice of GJK kernel (gjk_kernel.inc).
#include "optimized/distance/ssv_query.hpp"

#include <algorithm>
#include <limits>

namespace sca::optimized {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Simplex {
  std::array<V3, 4> w;
  std::array<std::int32_t, 4> ia, ib;
  std::array<double, 4> lambda;
  int size = 0;
  void set(int k, V3 w_k, std::int32_t i_a, std::int32_t i_b) {
    w[k] = w_k;
    ia[k] = i_a;
    ib[k] = i_b;
  }
  bool contains(std::int32_t i_a, std::int32_t i_b) const {
    for (int k = 0; k < size; ++k)
      if (ia[k] == i_a && ib[k] == i_b) return true;
    return false;
  }
};

// Keeps the vertices listed in `keep` (in that order) with the given weights.
inline void compact(Simplex& s, std::initializer_list<int> keep, std::initializer_list<double> weights) {
  Simplex r;
  auto wt = weights.begin();
  for (const int k : keep) {
    r.set(r.size, s.w[k], s.ia[k], s.ib[k]);
    r.lambda[r.size++] = *wt++;
  }
  s = r;
}

// Nearest point of segment (w[i], w[j]) to the origin: weights (1 - t, t). Returns |v|^2.
inline double segmentNearest(const V3& wi, const V3& wj, double& t) {
  const V3 e = wj - wi;
  const double ee = norm2(e);
  t = ee > std::numeric_limits<double>::min() ? clamp01(-dot(wi, e) / ee) : 0.0;
  return norm2(wi + t * e);
}

// Triangle (Ericson 5.1.5 with p = origin); a degenerate (collinear) triangle takes the best of
// its edges, as the reference's sub-algorithm skips affinely dependent subsets.
V3 reduceTriangle(Simplex& s) {
  const V3 a = s.w[0], b = s.w[1], c = s.w[2];
  const V3 ab = b - a, ac = c - a;
  const double g11 = norm2(ab), g22 = norm2(ac), g12 = dot(ab, ac);
  const double det = g11 * g22 - g12 * g12;
  if (!(det > 1e-20 * g11 * g22) || !(det > 0.0)) {
    double best = kInf, best_t = 0.0;
    int bi = 0, bj = 1;
    const int edges[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    for (const auto& ed : edges) {
      double t = 0.0;
      const double n2 = segmentNearest(s.w[ed[0]], s.w[ed[1]], t);
      if (n2 < best) {
        best = n2;
        best_t = t;
        bi = ed[0];
        bj = ed[1];
      }
    }
    if (best_t <= 0.0) {
      compact(s, {bi}, {1.0});
    } else if (best_t >= 1.0) {
      compact(s, {bj}, {1.0});
    } else {
      compact(s, {bi, bj}, {1.0 - best_t, best_t});
      return s.lambda[0] * s.w[0] + s.lambda[1] * s.w[1];
    }
    return s.w[0];
  }
  const V3 ap = -a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    compact(s, {0}, {1.0});
    return s.w[0];
  }
  const V3 bp = -b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) {
    compact(s, {1}, {1.0});
    return s.w[0];
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double t = d1 / (d1 - d3);
    compact(s, {0, 1}, {1.0 - t, t});
    return (1.0 - t) * a + t * b;
  }
  const V3 cp = -c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) {
    compact(s, {2}, {1.0});
    return s.w[0];
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double t = d2 / (d2 - d6);
    compact(s, {0, 2}, {1.0 - t, t});
    return (1.0 - t) * a + t * c;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    compact(s, {1, 2}, {1.0 - t, t});
    return (1.0 - t) * b + t * c;
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  s.lambda[0] = 1.0 - v - w;
  s.lambda[1] = v;
  s.lambda[2] = w;
  return a + v * ab + w * ac;
}

inline std::int32_t supportMax(const Hull& h, V3 d) {
  std::int32_t best = 0;
  double best_dot = h.x[0] * d.x + h.y[0] * d.y + h.z[0] * d.z;
  for (std::int32_t k = 1; k < h.n; ++k) {
    const double v = h.x[k] * d.x + h.y[k] * d.y + h.z[k] * d.z;
    if (v > best_dot) {
      best_dot = v;
      best = k;
    }
  }
  return best;
}

// ---- penetration stage (same algorithm and conventions as reference/distance/epa.cpp) ----

V3 canonicalSign(V3 d) {
  const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  const double c = (ax >= ay && ax >= az) ? d.x : (ay >= az ? d.y : d.z);
  return c < 0.0 ? -d : d;
}

bool lexLess(V3 p, V3 q) {
  if (p.x != q.x) return p.x < q.x;
  if (p.y != q.y) return p.y < q.y;
  return p.z < q.z;
}

int orientationSign(const Hull& a, double r_a, const Hull& b, double r_b) {
  V3 c_a{0, 0, 0}, c_b{0, 0, 0};
  for (std::int32_t k = 0; k < a.n; ++k) c_a = c_a + a[k];
  for (std::int32_t k = 0; k < b.n; ++k) c_b = c_b + b[k];
  c_a = (1.0 / a.n) * c_a;
  c_b = (1.0 / b.n) * c_b;
  if (lexLess(c_a, c_b)) return 1;
  if (lexLess(c_b, c_a)) return -1;
  if (r_a != r_b) return r_a < r_b ? 1 : -1;
  if (a.n != b.n) return a.n < b.n ? 1 : -1;
  for (std::int32_t k = 0; k < a.n; ++k) {
    if (lexLess(a[k], b[k])) return 1;
    if (lexLess(b[k], a[k])) return -1;
  }
  return 1;
}

struct Farthest {
  std::int32_t ia = 0, ib = 0;
  double value = -1.0;
};
template <class Measure>
Farthest farthest(const Hull& a, const Hull& b, Measure m) {
  Farthest best;
  for (std::int32_t i = 0; i < a.n; ++i)
    for (std::int32_t j = 0; j < b.n; ++j) {
      const double v = m(b[j] - a[i]);
      if (v > best.value) best = {i, j, v};
    }
  return best;
}

class Epa {
 public:
  Epa(const Hull& a, const Hull& b, EpaStorage& ws) : a_(a), b_(b), ws_(ws) {
    ws_.vertex_count = ws_.face_count = ws_.horizon_count = 0;
  }
  int addVertex(std::int32_t ia, std::int32_t ib) {
    if (ws_.vertex_count >= kEpaMaxVertices) return -1;
    ws_.vertices[ws_.vertex_count] = {b_[ib] - a_[ia], ia, ib};
    return ws_.vertex_count++;
  }
  int findVertex(std::int32_t ia, std::int32_t ib) const {
    for (int k = 0; k < ws_.vertex_count; ++k)
      if (ws_.vertices[k].ia == ia && ws_.vertices[k].ib == ib) return k;
    return -1;
  }
  bool addFace(int i, int j, int k) {
    int slot = -1;
    for (int f = 0; f < ws_.face_count; ++f)
      if (!ws_.faces[f].alive) {
        slot = f;
        break;
      }
    if (slot < 0) {
      if (ws_.face_count >= kEpaMaxFaces) return false;
      slot = ws_.face_count++;
    }
    EpaStorage::Face& face = ws_.faces[slot];
    face.v = {i, j, k};
    const V3 zi = ws_.vertices[i].z;
    const V3 n = cross(ws_.vertices[j].z - zi, ws_.vertices[k].z - zi);
    const double length = std::sqrt(norm2(n));
    if (length > std::numeric_limits<double>::min() && std::isfinite(length)) {
      face.n = (1.0 / length) * n;
      face.offset = dot(face.n, zi);
    } else {
      face.n = {0, 0, 0};
      face.offset = kInf;
    }
    face.alive = true;
    return true;
  }
  bool addHorizonEdge(std::int32_t from, std::int32_t to) {
    for (int k = 0; k < ws_.horizon_count; ++k)
      if (ws_.horizon[k].from == to && ws_.horizon[k].to == from) {
        ws_.horizon[k] = ws_.horizon[--ws_.horizon_count];
        return true;
      }
    if (ws_.horizon_count >= kEpaMaxHorizon) return false;
    ws_.horizon[ws_.horizon_count++] = {from, to};
    return true;
  }
  int nearestFace() const {
    int best = -1;
    double best_offset = kInf;
    for (int f = 0; f < ws_.face_count; ++f)
      if (ws_.faces[f].alive && ws_.faces[f].offset < best_offset) {
        best_offset = ws_.faces[f].offset;
        best = f;
      }
    return best;
  }
  bool expand(int w) {
    const V3 z = ws_.vertices[w].z;
    ws_.horizon_count = 0;
    for (int f = 0; f < ws_.face_count; ++f) {
      EpaStorage::Face& face = ws_.faces[f];
      // Visible only beyond the plane by more than kEpaAbsTol (as the reference): a face coplanar
      // with w must stay, or the cone over its edges folds over it.
      if (!face.alive || !(dot(face.n, z - ws_.vertices[face.v[0]].z) > kEpaAbsTol)) continue;
      face.alive = false;
      for (int e = 0; e < 3; ++e)
        if (!addHorizonEdge(face.v[e], face.v[(e + 1) % 3])) return false;
    }
    for (int k = 0; k < ws_.horizon_count; ++k)
      if (!addFace(ws_.horizon[k].from, ws_.horizon[k].to, w)) return false;
    return true;
  }
  // Boundary point nearest the origin over all live faces, as a convex combination.
  void witness(V3& p_a, V3& p_b) const {
    Simplex best;
    double best_n2 = kInf;
    for (int f = 0; f < ws_.face_count; ++f) {
      const EpaStorage::Face& face = ws_.faces[f];
      if (!face.alive) continue;
      Simplex s;
      for (const std::int32_t k : face.v) s.set(s.size++, ws_.vertices[k].z, ws_.vertices[k].ia, ws_.vertices[k].ib);
      const double n2 = norm2(reduceTriangle(s));
      if (n2 < best_n2) {
        best_n2 = n2;
        best = s;
      }
    }
    p_a = p_b = {0, 0, 0};
    for (int k = 0; k < best.size; ++k) {
      p_a = p_a + best.lambda[k] * a_[best.ia[k]];
      p_b = p_b + best.lambda[k] * b_[best.ib[k]];
    }
  }

 private:
  const Hull& a_;
  const Hull& b_;
  EpaStorage& ws_;
};

struct Penetration {
  bool converged = true;
  double depth = 0.0;
  V3 e{1, 0, 0}, p_a{0, 0, 0}, p_b{0, 0, 0};
};

Penetration penetration(const Hull& a, const Hull& b, const CoreResult& core, EpaStorage& ws, double r_a,
                        double r_b) {
  Penetration r;
  r.p_a = core.p_a;
  r.p_b = core.p_b;
  const double sign = orientationSign(a, r_a, b, r_b);
  const V3 z0 = b[0] - a[0];
  const Farthest f1 = farthest(a, b, [&](V3 z) { return norm2(z - z0); });
  const double extent = std::sqrt(f1.value);
  const double flat_tol = kFlatAbsTol + kFlatRelTol * extent;
  if (!(extent > flat_tol)) {  // dimension 0
    r.e = {sign, 0.0, 0.0};
    return r;
  }
  const V3 u = (1.0 / extent) * (b[f1.ib] - a[f1.ia] - z0);
  const Farthest f2 = farthest(a, b, [&](V3 z) {
    const V3 d = z - z0;
    return norm2(d - dot(d, u) * u);
  });
  if (!(std::sqrt(f2.value) > flat_tol)) {  // dimension 1: e normal to the common line
    const V3 u_c = canonicalSign(u);
    const double ax = std::abs(u_c.x), ay = std::abs(u_c.y), az = std::abs(u_c.z);
    const V3 unit = (ax <= ay && ax <= az) ? V3{1, 0, 0} : (ay <= az ? V3{0, 1, 0} : V3{0, 0, 1});
    const V3 n = cross(u_c, unit);
    r.e = (sign / std::sqrt(norm2(n))) * n;
    return r;
  }
  V3 n = cross(b[f1.ib] - a[f1.ia] - z0, b[f2.ib] - a[f2.ia] - z0);
  n = (1.0 / std::sqrt(norm2(n))) * n;
  const Farthest f3 = farthest(a, b, [&](V3 z) { return std::abs(dot(z - z0, n)); });
  if (!(f3.value > flat_tol)) {  // dimension 2
    r.e = sign * canonicalSign(n);
    return r;
  }
  Epa epa(a, b, ws);
  epa.addVertex(0, 0);
  epa.addVertex(f1.ia, f1.ib);
  epa.addVertex(f2.ia, f2.ib);
  epa.addVertex(f3.ia, f3.ib);
  const auto& V = ws.vertices;
  if (dot(cross(V[1].z - V[0].z, V[2].z - V[0].z), V[3].z - V[0].z) < 0.0) std::swap(ws.vertices[1], ws.vertices[2]);
  epa.addFace(0, 2, 1);
  epa.addFace(0, 1, 3);
  epa.addFace(0, 3, 2);
  epa.addFace(1, 2, 3);
  double best_upper = kInf;
  V3 best_n{1, 0, 0};
  r.converged = false;
  for (int it = 1; it <= kEpaMaxIterations; ++it) {
    const int f = epa.nearestFace();
    if (f < 0) break;
    const EpaStorage::Face face = ws.faces[f];
    const std::int32_t ib = supportMax(b, face.n);
    const std::int32_t ia = supportMax(a, -face.n);
    const double h = dot(b[ib] - a[ia], face.n);
    if (h < best_upper) {
      best_upper = h;
      best_n = face.n;
    }
    if (h - face.offset <= kEpaAbsTol + kEpaRelTol * std::abs(h) || epa.findVertex(ia, ib) >= 0) {
      r.converged = true;
      break;
    }
    const int w = epa.addVertex(ia, ib);
    if (w < 0 || !epa.expand(w)) break;
  }
  r.depth = best_upper;
  r.e = -best_n;
  epa.witness(r.p_a, r.p_b);
  return r;
}

}  // namespace

GjkKernel selectGjkKernel() {
#if defined(__x86_64__) || defined(__i386__)
  if (__builtin_cpu_supports("avx2")) return &gjk_avx2::gjk;
#endif
  return &gjk_scalar::gjk;
}

const char* gjkKernelName() { return selectGjkKernel() == &gjk_scalar::gjk ? "scalar" : "avx2"; }

CoreResult gjkCores(const Hull& a, const Hull& b) {
  static const GjkKernel kernel = selectGjkKernel();
  return kernel(a, b);
}

SsvResult penetratingSsv(const Hull& a, double r_a, const Hull& b, double r_b, const CoreResult& core,
                         EpaStorage& epa) {
  SsvResult out;
  const Penetration p = penetration(a, b, core, epa, r_a, r_b);
  out.distance = -p.depth - r_a - r_b;
  out.e = p.e;
  out.p_a = p.p_a + r_a * p.e;
  out.p_b = p.p_b - r_b * p.e;
  out.status = p.converged ? QueryStatus::kPenetrating : QueryStatus::kNotConverged;
  return out;
}

}  // namespace sca::optimized
