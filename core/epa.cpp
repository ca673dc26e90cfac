// Penetration depth of intersecting point hulls: EPA (van den Bergen 2001) with exact flat cases.
#include "core/epa.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sca::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The unit vector d or -d whose largest-magnitude component is positive (a canonical sign).
Eigen::Vector3d canonicalSign(const Eigen::Vector3d& d) {
  Eigen::Index k = 0;
  d.cwiseAbs().maxCoeff(&k);
  return d[k] < 0.0 ? Eigen::Vector3d(-d) : d;
}

bool lexLess(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  for (int k = 0; k < 3; ++k) {
    if (x[k] < y[k]) return true;
    if (x[k] > y[k]) return false;
  }
  return false;
}

struct FarthestVertex {
  std::int32_t ia = 0, ib = 0;
  double value = -1.0;
};

// Over the vertices z = b_j - a_i of D, the one maximising measure(z). O(n_a n_b).
template <class Measure>
FarthestVertex farthest(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b, Measure measure) {
  FarthestVertex best;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double m = measure(Eigen::Vector3d(b[j] - a[i]));
      if (m > best.value) best = {static_cast<std::int32_t>(i), static_cast<std::int32_t>(j), m};
    }
  return best;
}

class Epa {
 public:
  Epa(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b, EpaWorkspace& ws)
      : a_(a), b_(b), ws_(ws) {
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

  // A face (i, j, k), counter-clockwise seen from outside. A sliver whose normal is undefined
  // gets offset +inf: it is never chosen for expansion (its neighbours cover its directions).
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
    EpaWorkspace::Face& face = ws_.faces[slot];
    face.v = {i, j, k};
    const Eigen::Vector3d& zi = ws_.vertices[i].z;
    const Eigen::Vector3d n = (ws_.vertices[j].z - zi).cross(ws_.vertices[k].z - zi);
    const double length = n.norm();
    if (length > std::numeric_limits<double>::min() && std::isfinite(length)) {
      face.n = n / length;
      face.offset = face.n.dot(zi);
    } else {
      face.n.setZero();
      face.offset = kInf;
    }
    face.alive = true;
    return true;
  }

  bool addHorizonEdge(std::int32_t from, std::int32_t to) {
    for (int k = 0; k < ws_.horizon_count; ++k) {
      if (ws_.horizon[k].from == to && ws_.horizon[k].to == from) {  // shared by two visible faces
        ws_.horizon[k] = ws_.horizon[--ws_.horizon_count];
        return true;
      }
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

  // Replaces the faces visible from vertex w by the cone from w to their horizon. A face counts
  // as visible only when w lies beyond its plane by more than kEpaAbsTol: a face coplanar with
  // w must stay, or the cone over its edges would fold over it (an inverted face, whose negative
  // offset then hides the true nearest face). The face being expanded is always visible, since
  // expansion requires a gap above kEpaAbsTol.
  bool expand(int w) {
    const Eigen::Vector3d& z = ws_.vertices[w].z;
    ws_.horizon_count = 0;
    for (int f = 0; f < ws_.face_count; ++f) {
      EpaWorkspace::Face& face = ws_.faces[f];
      if (!face.alive || !(face.n.dot(z - ws_.vertices[face.v[0]].z) > kEpaAbsTol)) continue;
      face.alive = false;
      for (int e = 0; e < 3; ++e)
        if (!addHorizonEdge(face.v[e], face.v[(e + 1) % 3])) return false;
    }
    for (int k = 0; k < ws_.horizon_count; ++k)
      if (!addFace(ws_.horizon[k].from, ws_.horizon[k].to, w)) return false;
    return true;
  }

  // Witness points: the point of the polytope's boundary nearest the origin, as a convex
  // combination on the face that holds it. Searched over all faces, not only the nearest plane's
  // face: coplanar faces (a box's face is two triangles) share that plane, and the origin's
  // projection may lie in the other one.
  void witness(PenetrationResult& r) const {
    Simplex best;
    double best_norm2 = kInf;
    for (int f = 0; f < ws_.face_count; ++f) {
      const EpaWorkspace::Face& face = ws_.faces[f];
      if (!face.alive) continue;
      Simplex s;
      for (const std::int32_t k : face.v) s.push(ws_.vertices[k].z, ws_.vertices[k].ia, ws_.vertices[k].ib);
      const double n2 = reduceToNearest(s).squaredNorm();
      if (n2 < best_norm2) {
        best_norm2 = n2;
        best = s;
      }
    }
    r.p_a.setZero();
    r.p_b.setZero();
    for (int k = 0; k < best.size; ++k) {
      r.p_a += best.lambda[k] * a_[best.ia[k]];
      r.p_b += best.lambda[k] * b_[best.ib[k]];
    }
  }

 private:
  std::span<const Eigen::Vector3d> a_, b_;
  EpaWorkspace& ws_;
};

}  // namespace

int orientationSign(std::span<const Eigen::Vector3d> a, double r_a, std::span<const Eigen::Vector3d> b, double r_b) {
  Eigen::Vector3d c_a = Eigen::Vector3d::Zero(), c_b = Eigen::Vector3d::Zero();
  for (const auto& p : a) c_a += p;
  for (const auto& p : b) c_b += p;
  c_a /= static_cast<double>(a.size());
  c_b /= static_cast<double>(b.size());
  if (lexLess(c_a, c_b)) return 1;
  if (lexLess(c_b, c_a)) return -1;
  if (r_a != r_b) return r_a < r_b ? 1 : -1;
  if (a.size() != b.size()) return a.size() < b.size() ? 1 : -1;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (lexLess(a[k], b[k])) return 1;
    if (lexLess(b[k], a[k])) return -1;
  }
  return 1;
}

PenetrationResult penetrationDepth(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b,
                                   const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b, EpaWorkspace& ws,
                                   double r_a, double r_b) {
  PenetrationResult r;
  // Flat cases: the cores share a point (GJK's witnesses) and, by the dimension of D, lie in one
  // plane / line / point, so p = 0 and e is any normal of that subspace.
  r.p_a = p_a;
  r.p_b = p_b;
  r.converged = true;
  r.depth = 0.0;
  const double sign = orientationSign(a, r_a, b, r_b);

  // Dimension of D by farthest points: z1 farthest from z0, z2 from the line, z3 from the plane.
  const Eigen::Vector3d z0 = b[0] - a[0];
  const FarthestVertex f1 = farthest(a, b, [&](const Eigen::Vector3d& z) { return (z - z0).squaredNorm(); });
  const double extent = std::sqrt(f1.value);
  const double flat_tol = kFlatAbsTol + kFlatRelTol * extent;
  if (!(extent > flat_tol)) {  // dimension 0: coincident points
    r.dimension = 0;
    r.e = sign * Eigen::Vector3d::UnitX();
    return r;
  }
  const Eigen::Vector3d u = (b[f1.ib] - a[f1.ia] - z0) / extent;
  const FarthestVertex f2 = farthest(a, b, [&](const Eigen::Vector3d& z) {
    const Eigen::Vector3d d = z - z0;
    return (d - d.dot(u) * u).squaredNorm();
  });
  if (!(std::sqrt(f2.value) > flat_tol)) {  // dimension 1: both cores on one line
    r.dimension = 1;
    const Eigen::Vector3d u_c = canonicalSign(u);
    Eigen::Index k = 0;
    u_c.cwiseAbs().minCoeff(&k);
    r.e = sign * u_c.cross(Eigen::Vector3d::Unit(k)).normalized();
    return r;
  }
  const Eigen::Vector3d n = (b[f1.ib] - a[f1.ia] - z0).cross(b[f2.ib] - a[f2.ia] - z0).normalized();
  const FarthestVertex f3 = farthest(a, b, [&](const Eigen::Vector3d& z) { return std::abs((z - z0).dot(n)); });
  if (!(f3.value > flat_tol)) {  // dimension 2: both cores in one plane
    r.dimension = 2;
    r.e = sign * canonicalSign(n);
    return r;
  }

  // Dimension 3: EPA from the tetrahedron (z0, z1, z2, z3), oriented positively.
  r.dimension = 3;
  Epa epa(a, b, ws);
  epa.addVertex(0, 0);
  epa.addVertex(f1.ia, f1.ib);
  epa.addVertex(f2.ia, f2.ib);
  epa.addVertex(f3.ia, f3.ib);
  const auto& V = ws.vertices;
  if ((V[1].z - V[0].z).cross(V[2].z - V[0].z).dot(V[3].z - V[0].z) < 0.0) std::swap(ws.vertices[1], ws.vertices[2]);
  epa.addFace(0, 2, 1);
  epa.addFace(0, 1, 3);
  epa.addFace(0, 3, 2);
  epa.addFace(1, 2, 3);

  // Every unit n gives an upper bound h_D(n) of the depth; keep the least one seen, with its
  // face. At convergence it is the depth to tolerance; otherwise it is the safe-side answer.
  double best_upper = kInf;
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitX();
  r.converged = false;
  for (r.iterations = 1; r.iterations <= kEpaMaxIterations; ++r.iterations) {
    const int f = epa.nearestFace();
    if (f < 0) break;
    const EpaWorkspace::Face face = ws.faces[f];
    const std::int32_t ib = supportIndex(b, face.n);
    const std::int32_t ia = supportIndex(a, -face.n);
    const double h = (b[ib] - a[ia]).dot(face.n);  // h_D(n)
    if (h < best_upper) {
      best_upper = h;
      best_n = face.n;
    }
    if (h - face.offset <= kEpaAbsTol + kEpaRelTol * std::abs(h) || epa.findVertex(ia, ib) >= 0) {
      r.converged = true;  // the face's plane supports D: no vertex of D lies beyond it
      break;
    }
    const int w = epa.addVertex(ia, ib);
    if (w < 0 || !epa.expand(w)) break;  // storage bound: not converged
  }
  r.iterations = std::min(r.iterations, kEpaMaxIterations);
  r.depth = best_upper;
  r.e = -best_n;
  epa.witness(r);
  return r;
}

PairDistance penetratingSweptSpheres(std::span<const Eigen::Vector3d> a, double r_a,
                                     std::span<const Eigen::Vector3d> b, double r_b, const Eigen::Vector3d& p_a,
                                     const Eigen::Vector3d& p_b, EpaWorkspace& workspace) {
  // Cores intersect (d' = 0): signed distance -p - r_a - r_b; points moved along e as in (4), (5).
  const PenetrationResult p = penetrationDepth(a, b, p_a, p_b, workspace, r_a, r_b);
  PairDistance out;
  out.distance = -p.depth - r_a - r_b;
  out.e_W = p.e;
  out.p_W_a = p.p_a + r_a * p.e;
  out.p_W_b = p.p_b - r_b * p.e;
  out.status = p.converged ? DistanceStatus::kPenetrating : DistanceStatus::kNotConverged;
  return out;
}

}  // namespace sca::core
