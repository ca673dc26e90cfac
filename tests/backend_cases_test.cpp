// The FCL / libccd distance backends on hand-built cases: registration, what creation rejects,
// A/B mirroring, allocation honesty, and the convex hull used for fcl::Convex.
#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "backends/fcl/core_geometry.hpp"
#include "sca/distance.hpp"
#include "support/backend_cases.hpp"

namespace sca {
namespace {

using Eigen::Vector3d;

class FclCcdBackend : public ::testing::TestWithParam<std::string> {};

TEST_P(FclCcdBackend, IsRegisteredAndSaysItAllocates) {
  const auto all = distanceBackends();
  EXPECT_TRUE(std::any_of(all.begin(), all.end(), [&](const BackendInfo& i) { return i.name == GetParam(); }));
  test::ModelBuilder b;
  const LinkIndex l1 = b.addLink("l1", 0, JointType::kFixed, Eigen::Isometry3d::Identity());
  const LinkIndex l2 = b.addLink("l2", 0, JointType::kFixed, Eigen::Isometry3d::Identity());
  b.addVolume("s", l1, 0.1, {Vector3d::Zero()});
  b.addVolume("c", l2, 0.1, {Vector3d(1, 0, 0), Vector3d(1, 1, 0)});
  const Model model = b.finish();
  auto backend = makeDistanceBackend(GetParam(), model);
  EXPECT_EQ(backend->name(), GetParam());
  EXPECT_FALSE(backend->allocationFree());  // fcl::Convex support and fcl::distance allocate
}

TEST_P(FclCcdBackend, CreationRejectsVolumesItCannotRepresent) {
  test::ModelBuilder b;
  const LinkIndex l1 = b.addLink("l1", 0, JointType::kFixed, Eigen::Isometry3d::Identity());
  const LinkIndex l2 = b.addLink("l2", 0, JointType::kFixed, Eigen::Isometry3d::Identity());
  b.addVolume("s", l1, 0.1, {Vector3d::Zero()});
  b.addVolume("c", l2, 0.1, {Vector3d(1, 0, 0)});
  Model good = b.finish();
  Model empty = good, nan = good, negative = good;
  empty.volumes[1].p_L.clear();
  nan.volumes[1].p_L[0].x() = std::numeric_limits<double>::quiet_NaN();
  negative.volumes[1].radius = -0.1;
  EXPECT_THROW(makeDistanceBackend(GetParam(), empty), std::invalid_argument);
  EXPECT_THROW(makeDistanceBackend(GetParam(), nan), std::invalid_argument);
  EXPECT_THROW(makeDistanceBackend(GetParam(), negative), std::invalid_argument);
}

// Every (A, B) case in both orders: distance equal, e_W flipped, points swapped.
TEST_P(FclCcdBackend, SwappingAAndBMirrorsTheResult) {
  std::mt19937 rng(3);
  for (const auto& c : test::generateShapeCases(17, 5)) {
    const auto ab = test::makeCaseModel(c.a, c.b, rng);
    const auto ba = test::makeCaseModel(c.b, c.a, rng);
    PairDistance r_ab, r_ba;
    makeDistanceBackend(GetParam(), ab.model)->computeDistances(ab.X_WL, std::span<PairDistance>(&r_ab, 1));
    makeDistanceBackend(GetParam(), ba.model)->computeDistances(ba.X_WL, std::span<PairDistance>(&r_ba, 1));
    const std::string what = GetParam() + " " + c.shape_pair + "/" + c.name;
    // Tolerance: the characterization table's distance tolerance (GJK from either side).
    EXPECT_NEAR(r_ab.distance, r_ba.distance, 1e-7) << what;
    EXPECT_NEAR(r_ab.e_W.norm(), 1.0, 1e-12) << what;
    if (c.truth.unique) {
      EXPECT_LT((r_ab.e_W + r_ba.e_W).norm(), 1e-3) << what;
      EXPECT_LT((r_ab.p_W_a - r_ba.p_W_b).norm(), 1e-3) << what;
    }
  }
}

// A pair whose FCL query cannot run still returns finite numbers: coincident sphere centres
// (no direction at all) and identical boxes (cores coincide).
TEST_P(FclCcdBackend, DegenerateInputsGiveFiniteSafeResults) {
  test::ModelBuilder b;
  const LinkIndex l1 = b.addLink("l1", 0, JointType::kFixed, Eigen::Isometry3d::Identity());
  const LinkIndex l2 = b.addLink("l2", 0, JointType::kFixed, Eigen::Isometry3d::Identity());
  b.addVolume("box1", l1, 0.01, test::truth::boxCorners(Eigen::Isometry3d::Identity(), Vector3d(0.1, 0.1, 0.1)));
  b.addVolume("box2", l2, 0.02, test::truth::boxCorners(Eigen::Isometry3d::Identity(), Vector3d(0.1, 0.1, 0.1)));
  const Model model = b.finish();
  const std::vector<Eigen::Isometry3d> X(3, Eigen::Isometry3d::Identity());
  PairDistance r;
  makeDistanceBackend(GetParam(), model)->computeDistances(X, std::span<PairDistance>(&r, 1));
  EXPECT_TRUE(std::isfinite(r.distance) && r.e_W.allFinite() && r.p_W_a.allFinite());
  EXPECT_EQ(r.status, DistanceStatus::kPenetrating);
  EXPECT_NEAR(r.distance, -0.2 - 0.03, 1e-12);  // true depth 0.2 (face normal), radii 0.03
}

INSTANTIATE_TEST_SUITE_P(All, FclCcdBackend, ::testing::Values("fcl-libccd", "fcl-indep", "ccd-mpr", "ccd-gjk"),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(ConvexHull, BoxHasEightVerticesAndSixQuads) {
  const auto corners = test::truth::boxCorners(Eigen::Isometry3d::Identity(), Vector3d(0.1, 0.2, 0.3));
  const auto g = backend_detail::computeConvexHull(corners);
  EXPECT_EQ(g.kind, backend_detail::CoreKind::kPolyhedron);
  EXPECT_EQ(g.vertices.size(), 8u);
  EXPECT_EQ(g.num_faces, 6);
  for (std::size_t i = 0; i < g.faces.size(); i += g.faces[i] + 1) EXPECT_EQ(g.faces[i], 4);
}

TEST(ConvexHull, RandomCloudsAreClosedAndContainEveryPoint) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Vector3d> p;
    for (int i = 0; i < 4 + trial % 20; ++i) p.emplace_back(u(rng), u(rng), u(rng));
    const auto g = backend_detail::computeConvexHull(p);
    ASSERT_EQ(g.kind, backend_detail::CoreKind::kPolyhedron);
    std::map<std::pair<int, int>, int> edges;
    for (std::size_t i = 0; i < g.faces.size(); i += g.faces[i] + 1) {
      const int n = g.faces[i];
      const Vector3d& a = g.vertices[g.faces[i + 1]];
      const Vector3d normal = (g.vertices[g.faces[i + 2]] - a).cross(g.vertices[g.faces[i + 3]] - a);
      for (const auto& x : p) EXPECT_LE(normal.normalized().dot(x - a), 1e-9) << "trial " << trial;
      for (int k = 0; k < n; ++k) {
        const int v0 = g.faces[i + 1 + k], v1 = g.faces[i + 1 + (k + 1) % n];
        ++edges[{std::min(v0, v1), std::max(v0, v1)}];
      }
    }
    for (const auto& [e, count] : edges) EXPECT_EQ(count, 2) << "trial " << trial;  // watertight
    // Euler: V - E + F = 2
    EXPECT_EQ(static_cast<int>(g.vertices.size()) - static_cast<int>(edges.size()) + g.num_faces, 2);
  }
}

TEST(ConvexHull, DegenerateSetsReduceToSphereCapsuleOrPolygon) {
  using backend_detail::CoreKind;
  EXPECT_EQ(backend_detail::computeConvexHull(std::vector<Vector3d>{Vector3d(1, 2, 3), Vector3d(1, 2, 3)}).kind, CoreKind::kPoint);
  const auto seg = backend_detail::computeConvexHull(std::vector<Vector3d>{Vector3d(0, 0, 0), Vector3d(2, 0, 0), Vector3d(1, 0, 0)});
  EXPECT_EQ(seg.kind, CoreKind::kSegment);
  EXPECT_NEAR((seg.vertices[1] - seg.vertices[0]).norm(), 2.0, 1e-15);
  const auto quad = backend_detail::computeConvexHull(
      std::vector<Vector3d>{Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(1, 1, 0), Vector3d(0, 1, 0), Vector3d(0.5, 0.5, 0)});
  EXPECT_EQ(quad.kind, CoreKind::kPolygon);
  EXPECT_EQ(quad.vertices.size(), 4u);  // the interior point is dropped
  EXPECT_EQ(quad.num_faces, 2);         // both windings: a closed mesh for fcl::Convex
}

}  // namespace
}  // namespace sca
