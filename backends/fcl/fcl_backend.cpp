// FCL 0.7 distance backends "fcl-libccd" and "fcl-indep" (solver GST_LIBCCD / GST_INDEP).
// How each swept-sphere volume (1) maps to an FCL shape, and what is approximate: see
// backends/README.md. <fcl/...> is included only in this file.
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/sphere.h>

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "backends/fcl/core_geometry.hpp"
#include "src/registry.hpp"

namespace sca {
namespace {

using Eigen::Vector3d;
using backend_detail::CoreGeometry;
using backend_detail::CoreKind;

/// GJK termination tolerance handed to FCL (DistanceRequest::distance_tolerance) [m].
constexpr double kGjkTolerance = 1e-9;
/// Below this length a witness-point difference defines no direction [m].
constexpr double kMinDirectionLength = 1e-12;
/// Certified gap (GJK upper bound - exact separation along GJK's direction) above which the
/// other FCL solver is asked too [m]. The reference stops within 1e-12 + 1e-10 d'.
constexpr double kGapTolerance = 1e-10;
/// Cores certified apart only when the certified lower bound L satisfies L + r_a + r_b above
/// this [m]; otherwise the penetration step (3) runs too, and the larger safe bound wins.
constexpr double kCoresApartTolerance = 1e-9;

/// One volume as FCL sees it.
struct FclVolume {
  std::shared_ptr<fcl::CollisionGeometryd> shape;       ///< Sphere(r) / Capsule(r, l) / Convex core
  std::shared_ptr<fcl::CollisionGeometryd> core_shape;  ///< the core alone: Sphere(0) / Capsule(0, l) / Convex
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  ///< FCL shape frame S in link frame L
  double radius = 0.0;        ///< r of (1)
  double post_radius = 0.0;   ///< radius subtracted after the query: r for Convex cores, else 0
  LinkIndex link = kNoIndex;
  CoreKind kind = CoreKind::kPoint;
  std::vector<Vector3d> hull_L;  ///< core hull vertices in L (support functions)
  Vector3d centroid_L = Vector3d::Zero();
  Vector3d axis_L = Vector3d::Zero();  ///< segment direction (kSegment) or plane normal (kPolygon)
  std::vector<Vector3d> face_normals_L;  ///< outward face normals (kPolyhedron): candidate directions
  /// Sphere / capsule volumes: the same shape with radius r/4 and r/32 (else = shape).
  std::array<std::shared_ptr<fcl::CollisionGeometryd>, 2> shrunk;
  std::array<double, 2> shrunk_radius{};
};

FclVolume makeFclVolume(const CollisionVolume& v) {
  if (!(v.radius >= 0.0) || !std::isfinite(v.radius))
    throw std::invalid_argument("FCL backend: volume '" + v.name + "' has radius " + std::to_string(v.radius) +
                                ", expected a finite r >= 0");
  FclVolume out;
  const CoreGeometry core = backend_detail::computeConvexHull(v.p_L);  // throws on empty / NaN
  out.radius = v.radius;
  out.link = v.link;
  out.kind = core.kind;
  out.hull_L = core.vertices;
  out.centroid_L = core.centroid;
  switch (core.kind) {
    case CoreKind::kPoint:  // exact: sphere of radius r about the point
      out.shape = std::make_shared<fcl::Sphered>(v.radius);
      out.core_shape = std::make_shared<fcl::Sphered>(0.0);
      for (int k = 0; k < 2; ++k) {
        out.shrunk_radius[k] = v.radius / (k == 0 ? 4.0 : 32.0);
        out.shrunk[k] = std::make_shared<fcl::Sphered>(out.shrunk_radius[k]);
      }
      out.X_LS.translation() = core.vertices[0];
      break;
    case CoreKind::kSegment: {  // exact: FCL's capsule is centred, along its local z
      const Vector3d a = core.vertices[0], b = core.vertices[1];
      const double length = (b - a).norm();
      out.shape = std::make_shared<fcl::Capsuled>(v.radius, length);
      out.core_shape = std::make_shared<fcl::Capsuled>(0.0, length);
      for (int k = 0; k < 2; ++k) {
        out.shrunk_radius[k] = v.radius / (k == 0 ? 4.0 : 32.0);
        out.shrunk[k] = std::make_shared<fcl::Capsuled>(out.shrunk_radius[k], length);
      }
      out.axis_L = (b - a) / length;
      out.X_LS.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), (b - a) / length).toRotationMatrix();
      out.X_LS.translation() = 0.5 * (a + b);
      break;
    }
    case CoreKind::kPolygon:
    case CoreKind::kPolyhedron: {  // core as fcl::Convex; radius subtracted after (3)
      auto vertices = std::make_shared<const std::vector<fcl::Vector3d>>(core.vertices.begin(), core.vertices.end());
      auto faces = std::make_shared<const std::vector<int>>(core.faces);
      // throw_if_invalid = false: a near-degenerate hull only disables FCL's edge walking.
      out.shape = std::make_shared<fcl::Convexd>(vertices, core.num_faces, faces, false);
      out.core_shape = out.shape;
      out.shrunk = {out.shape, out.shape};
      out.post_radius = v.radius;
      for (std::size_t f = 0, i = 0; f < static_cast<std::size_t>(core.num_faces); ++f) {
        const int n = core.faces[i];
        const Vector3d& p0 = core.vertices[core.faces[i + 1]];
        const Vector3d normal = (core.vertices[core.faces[i + 2]] - p0).cross(core.vertices[core.faces[i + 3]] - p0);
        if (core.kind == CoreKind::kPolyhedron && normal.norm() > 0) out.face_normals_L.push_back(normal.normalized());
        i += n + 1;
      }
      if (core.kind == CoreKind::kPolygon) {  // the flat core's normal: a candidate direction
        const Vector3d& p0 = core.vertices[core.faces[1]];
        out.axis_L = (core.vertices[core.faces[2]] - p0).cross(core.vertices[core.faces[3]] - p0).normalized();
      }
      break;
    }
  }
  out.shape->computeLocalAABB();
  out.core_shape->computeLocalAABB();
  for (auto& g : out.shrunk) g->computeLocalAABB();
  return out;
}

class FclDistanceBackend final : public DistanceBackend {
 public:
  FclDistanceBackend(const Model& model, fcl::GJKSolverType solver, std::string name)
      : name_(std::move(name)), solver_(solver), links_(model.kinematics.links.size()) {
    volumes_.reserve(model.volumes.size());
    for (const auto& v : model.volumes) volumes_.push_back(makeFclVolume(v));
    pairs_ = model.checked_pairs;
    std::size_t max_points = 1;
    for (const auto& v : volumes_) max_points = std::max(max_points, v.hull_L.size());
    p_W_a_.resize(max_points);
    p_W_b_.resize(max_points);
  }

  std::string_view name() const override { return name_; }
  /// fcl::distance constructs a solver and GJK objects per call, and fcl::Convex's support
  /// function allocates a visited-vertex vector on every call: never allocation-free.
  bool allocationFree() const override { return false; }

  void computeDistances(std::span<const Eigen::Isometry3d> X_WL, std::span<PairDistance> out) override {
    const std::size_t n = std::min(out.size(), pairs_.size());
    if (X_WL.size() < links_) {  // precondition violated: report every pair as touching (safe)
      for (std::size_t k = 0; k < n; ++k) out[k] = PairDistance{0.0, Vector3d::Zero(), Vector3d::Zero(), Vector3d::UnitX(), DistanceStatus::kNotConverged};
      return;
    }
    for (std::size_t k = 0; k < n; ++k)
      out[k] = pairDistance(volumes_[pairs_[k].a], X_WL[volumes_[pairs_[k].a].link],
                            volumes_[pairs_[k].b], X_WL[volumes_[pairs_[k].b].link]);
  }

 private:
  /// Unsigned FCL distance and nearest points; false when penetrating, failed or non-finite.
  bool fclDistance(const fcl::CollisionGeometryd* a, const fcl::Transform3d& X_Wa, const fcl::CollisionGeometryd* b,
                   const fcl::Transform3d& X_Wb, bool is_signed, double* d, Vector3d* p1, Vector3d* p2) const {
    return fclDistance(solver_, a, X_Wa, b, X_Wb, is_signed, d, p1, p2);
  }
  static bool fclDistance(fcl::GJKSolverType solver, const fcl::CollisionGeometryd* a, const fcl::Transform3d& X_Wa,
                          const fcl::CollisionGeometryd* b, const fcl::Transform3d& X_Wb, bool is_signed, double* d,
                          Vector3d* p1, Vector3d* p2) {
    try {
      fcl::DistanceRequestd request(true, is_signed, 0.0, 0.0, kGjkTolerance, solver);
      fcl::DistanceResultd result;
      fcl::distance(a, X_Wa, b, X_Wb, request, result);
      *d = result.min_distance;
      *p1 = result.nearest_points[0];
      *p2 = result.nearest_points[1];
      return std::isfinite(*d) && p1->allFinite() && p2->allFinite();
    } catch (...) {  // FCL throws on some degenerate configurations (FailedAtThisConfiguration)
      return false;
    }
  }

  PairDistance pairDistance(const FclVolume& a, const Eigen::Isometry3d& X_WLa, const FclVolume& b,
                            const Eigen::Isometry3d& X_WLb) {
    const fcl::Transform3d X_WSa = X_WLa * a.X_LS;
    const fcl::Transform3d X_WSb = X_WLb * b.X_LS;
    double d = -1.0;
    Vector3d p1 = Vector3d::Zero(), p2 = Vector3d::Zero();
    // 1. The FCL shapes (sphere / capsule with their radius, Convex cores), unsigned distance:
    //    FCL's analytic routines for sphere and capsule pairs, GJK otherwise.
    // 2. If they overlap: the cores alone (Sphere(0), Capsule(0, l), Convex), unsigned:
    //    d = d' - r_a - r_b (3), points shifted by the radii along e (4)-(5).
    // Signed distance is not used for curved shapes: FCL 0.7's libccd EPA on spheres/capsules
    // with a tight tolerance can run unbounded (seen: coincident sphere centres), and GST_INDEP
    // has none (see README.md).
    //    (A Convex against a Sphere(0) / Capsule(0) core would be exact in theory, but FCL 0.7's
    //    libccd GJK distance then stops early: _ccdDist ends when a new support point is as far
    //    from the origin as the current estimate, which happens on box faces; seen 4.5 mm low.)
    //    Between 1 and 2, for sphere / capsule volumes: the same shapes with the radius shrunk to
    //    r/4 and r/32 (post-query radius r - rho). FCL's libccd GJK on a zero-radius core against
    //    a Convex often fails or stops early (README.md); a small positive radius does not.
    // Each level: the backend's solver; for pairs with a Convex core, where it fails ("Inside")
    // or leaves the certified gap (below) open, also the other FCL solver; the larger lower
    // bound wins. The first level with separated shapes gives the answer.
    const bool convex_involved = a.kind >= CoreKind::kPolygon || b.kind >= CoreKind::kPolygon;
    const fcl::GJKSolverType other = solver_ == fcl::GST_LIBCCD ? fcl::GST_INDEP : fcl::GST_LIBCCD;
    const bool same_shapes = a.core_shape == a.shape && b.core_shape == b.shape;
    auto levelShape = [](const FclVolume& v, int level, double* post) -> const fcl::CollisionGeometryd* {
      if (level == 0 || v.core_shape == v.shape) { *post = v.post_radius; return v.shape.get(); }
      if (level == 3) { *post = v.radius; return v.core_shape.get(); }
      *post = v.radius - v.shrunk_radius[level - 1];
      return v.shrunk[level - 1].get();
    };
    PairDistance best;
    bool ok = false, touching = false, closed = false;
    Vector3d touch_pos = Vector3d::Zero();
    const int levels = same_shapes ? 1 : 4;
    // A level whose certified gap stays open (near-touching shapes: GJK's direction is then
    // ill-conditioned) does not end the search: the next, shrunk level is better conditioned.
    for (int level = 0; level < levels && !closed; ++level) {
      double post_a = 0, post_b = 0;
      const fcl::CollisionGeometryd* sa = levelShape(a, level, &post_a);
      const fcl::CollisionGeometryd* sb = levelShape(b, level, &post_b);
      for (const fcl::GJKSolverType solver : {solver_, other}) {
        if (solver == other && !convex_involved) break;
        if (fclDistance(solver, sa, X_WSa, sb, X_WSb, false, &d, &p1, &p2) && d > 0.0 &&
            (p2 - p1).norm() > kMinDirectionLength) {
          // GJK approaches the distance from above: d - post_a - post_b (the length of a point
          // of the Minkowski difference) is an upper bound U. The exact separation along its
          // direction s(e) is a certified lower bound L; we report L = min(U, s(e)), so GJK's
          // early stop never shows as an over-estimate (STYLE.md "Errors"). U - L bounds the
          // under-estimate: where it exceeds kGapTolerance, the other solver is tried too.
          const Vector3d e = (p2 - p1).normalized();
          const double upper = d - post_a - post_b;
          const double lower = std::min(upper, separationAlong(a, X_WLa, b, X_WLb, e));
          if (!ok || lower > best.distance) {
            best.distance = lower;
            best.e_W = e;
            best.p_W_a = p1 + post_a * e;
            best.p_W_b = p2 - post_b * e;
            best.status = DistanceStatus::kSeparated;
          }
          ok = true;
          if (upper - lower <= kGapTolerance) { closed = true; break; }
        } else if (level == levels - 1 && solver == solver_) {
          // Touching cores (d' = 0, e.g. crossing segments): FCL's nearest point locates the contact.
          touching = std::isfinite(d) && d >= 0.0 && p1.allFinite() && p2.allFinite();
          touch_pos = 0.5 * (p1 + p2);
        }
      }
    }
    // Certified apart: the status follows the bound. Where L + r_a + r_b <= kCoresApartTolerance
    // the cores may intersect although GJK reported them apart (FCL's GJK misses shallow
    // intersections of zero-radius / shrunk cores with a Convex): go on to step 3, keeping L.
    if (ok && best.distance + a.radius + b.radius > kCoresApartTolerance) return best;
    // 3. The cores intersect (d' = 0): a direction from FCL's penetration query on the cores,
    //    then the exact separation along it from the support functions (a safe-side bound, see
    //    core_geometry.hpp). GST_LIBCCD: signed distance (EPA; b moves along p1 - p2).
    //    GST_INDEP: fcl::collide with contacts (EPA; normal documented "from o1 to o2").
    std::array<Vector3d, 7> candidates;
    std::size_t count = 0;
    Vector3d pos = touching ? touch_pos : Vector3d::Zero();
    bool have_pos = touching;
    if (ok) {  // GJK's direction (its exact separation s(e) >= L) is a candidate too
      candidates[count++] = best.e_W;
      pos = 0.5 * (best.p_W_a + best.p_W_b);
      have_pos = true;
    }
    // EPA only where the Minkowski difference of the cores is a solid polytope (a polyhedron is
    // involved): point and segment cores have no interior, so their EPA is degenerate.
    const bool solid = a.kind == CoreKind::kPolyhedron || b.kind == CoreKind::kPolyhedron;
    if (!solid) {
    } else if (solver_ == fcl::GST_LIBCCD) {
      if (fclDistance(a.core_shape.get(), X_WSa, b.core_shape.get(), X_WSb, true, &d, &p1, &p2) && d <= 0.0 &&
          (p1 - p2).norm() > kMinDirectionLength) {
        candidates[count++] = (p1 - p2).normalized();
        pos = 0.5 * (p1 + p2);
        have_pos = true;
      }
    } else {
      try {
        fcl::CollisionRequestd request(1, true, 1, false, true, fcl::GST_INDEP, kGjkTolerance);
        fcl::CollisionResultd result;
        fcl::collide(a.core_shape.get(), X_WSa, b.core_shape.get(), X_WSb, request, result);
        if (result.numContacts() > 0) {
          const auto& c = result.getContact(0);
          if (c.normal.allFinite() && c.normal.norm() > 0.5 && c.pos.allFinite()) {
            // FCL 0.7 quirk: GJKSolver_indep::shapeIntersect returns EPA's normal in shape 1's
            // local frame (its contact point is transformed by tf1, the normal is not), so we
            // rotate it to the world. Its sign is re-checked below.
            candidates[count++] = (X_WSa.linear() * c.normal).normalized();
            pos = c.pos;
            have_pos = true;
          }
        }
      } catch (...) {
      }
    }
    // Degenerate cores (segments, flat polygons): the normal of the two directions / the plane.
    const Vector3d u_a = X_WLa.linear() * a.axis_L, u_b = X_WLb.linear() * b.axis_L;
    if (a.kind == CoreKind::kSegment && b.kind == CoreKind::kSegment && u_a.cross(u_b).norm() > 1e-9)
      candidates[count++] = u_a.cross(u_b).normalized();
    if (a.kind == CoreKind::kPolygon) candidates[count++] = u_a;
    if (b.kind == CoreKind::kPolygon) candidates[count++] = u_b;
    PairDistance r = fromDirections(a, X_WLa, b, X_WLb, candidates, count, have_pos ? &pos : nullptr);
    if (ok && !(r.distance >= best.distance)) {  // never below the certified bound of steps 1-2
      best.status = best.distance + a.radius + b.radius > 0.0 ? DistanceStatus::kSeparated : DistanceStatus::kPenetrating;
      return best;
    }
    return r;
  }

  /// separationAlong of core_geometry.hpp for the two volumes at their poses.
  double separationAlong(const FclVolume& a, const Eigen::Isometry3d& X_WLa, const FclVolume& b,
                         const Eigen::Isometry3d& X_WLb, const Vector3d& e) {
    const std::size_t na = a.hull_L.size(), nb = b.hull_L.size();
    for (std::size_t i = 0; i < na; ++i) p_W_a_[i] = X_WLa * a.hull_L[i];
    for (std::size_t i = 0; i < nb; ++i) p_W_b_[i] = X_WLb * b.hull_L[i];
    return backend_detail::separationAlong(std::span<const Vector3d>(p_W_a_.data(), na), a.radius,
                                           std::span<const Vector3d>(p_W_b_.data(), nb), b.radius, e);
  }

  /// Best safe-side result over the candidate directions plus deterministic fallbacks (the
  /// centroid direction, the world axes), each tried with both signs.
  PairDistance fromDirections(const FclVolume& a, const Eigen::Isometry3d& X_WLa, const FclVolume& b,
                              const Eigen::Isometry3d& X_WLb, std::array<Vector3d, 7>& candidates,
                              std::size_t count, const Vector3d* pos) {
    const std::size_t na = a.hull_L.size(), nb = b.hull_L.size();
    for (std::size_t i = 0; i < na; ++i) p_W_a_[i] = X_WLa * a.hull_L[i];
    for (std::size_t i = 0; i < nb; ++i) p_W_b_[i] = X_WLb * b.hull_L[i];
    const std::span<const Vector3d> A(p_W_a_.data(), na), B(p_W_b_.data(), nb);
    const Vector3d c_a = X_WLa * a.centroid_L, c_b = X_WLb * b.centroid_L;
    if ((c_b - c_a).norm() > kMinDirectionLength && count < candidates.size())
      candidates[count++] = (c_b - c_a).normalized();
    PairDistance r;
    double best = -std::numeric_limits<double>::infinity();
    auto consider = [&](const Vector3d& e) {
      const double s = backend_detail::separationAlong(A, a.radius, B, b.radius, e);
      if (s > best) { best = s; r.e_W = e; }
    };
    for (std::size_t i = 0; i < count; ++i) { consider(candidates[i]); consider(-candidates[i]); }
    for (int axis = 0; axis < 3; ++axis) { consider(Vector3d::Unit(axis)); consider(-Vector3d::Unit(axis)); }
    // Face normals of polyhedral cores: the minimum translation of two polytopes in face contact.
    for (const auto& n : a.face_normals_L) consider(X_WLa.linear() * n);
    for (const auto& n : b.face_normals_L) consider(-(X_WLb.linear() * n));
    const Vector3d& e = r.e_W;
    r.distance = best;
    const Vector3d o = pos ? *pos : 0.5 * (c_a + c_b);
    // Witness points on each volume's supporting plane normal to e, on the line through o.
    r.p_W_a = o + (backend_detail::supportValue(A, e) + a.radius - e.dot(o)) * e;
    r.p_W_b = o + (-backend_detail::supportValue(B, -e) - b.radius - e.dot(o)) * e;
    r.status = r.distance + a.radius + b.radius > 0.0 ? DistanceStatus::kSeparated : DistanceStatus::kPenetrating;
    return r;
  }

  std::string name_;
  fcl::GJKSolverType solver_;
  std::size_t links_;
  std::vector<FclVolume> volumes_;
  std::vector<VolumePair> pairs_;
  std::vector<Vector3d> p_W_a_, p_W_b_;  // scratch, sized at construction
};

const detail::DistanceRegistry::Registrar kRegisterLibccd(
    "fcl-libccd",
    "FCL 0.7, solver GST_LIBCCD, signed distance: sphere (1 point) / capsule (2) / Convex core (>= 3, radius "
    "subtracted after); penetration by FCL's EPA. Allocates.",
    [](const Model& m) { return std::make_unique<FclDistanceBackend>(m, fcl::GST_LIBCCD, "fcl-libccd"); });

const detail::DistanceRegistry::Registrar kRegisterIndep(
    "fcl-indep",
    "FCL 0.7, solver GST_INDEP: same shapes; analytic sphere/capsule pairs, GJK otherwise; penetration "
    "direction from fcl::collide (EPA), depth from support functions. Allocates.",
    [](const Model& m) { return std::make_unique<FclDistanceBackend>(m, fcl::GST_INDEP, "fcl-indep"); });

}  // namespace
}  // namespace sca
