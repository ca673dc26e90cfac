// Every FCL / libccd backend against "reference" on seeded random configurations of a
// hand-built multi-link model (and the Justin-like model when models/justin exists): the same
// n_p closest pairs (selectClosestPairs) and distances within the tolerances below.
// Over-estimates beyond tolerance (the unsafe direction) are counted and must be zero.
// SCA_LONG_TESTS=1 runs 100,000 configurations per backend instead of 300.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sca/distance.hpp"
#include "sca/kinematics.hpp"
#include "sca/model_io.hpp"
#include "support/test_support.hpp"

namespace sca {
namespace {

using Eigen::Vector3d;

// Tolerances against "reference" [m]. Source: this test's measured maxima (printed per run;
// 300 configurations, seed 42) rounded up. Over-estimates (d > d_ref, the unsafe direction) are
// held to kOverestimate for every backend: the FCL backends report min(GJK, exact separation
// along GJK's direction), a certified lower bound. The under-estimate tolerances are safe-side:
//  - separated, fcl-libccd family: libccd GJK stops early on capsule vs box face (~7e-8);
//  - separated, fcl-indep: FCL's own GJK on close Convex-Convex pairs sometimes reports
//    "inside" or ends with a poor direction; our fallback bound is then up to ~1e-2 m low;
//  - penetrating, fcl-indep / fcl-libccd: FCL's EPA direction (fcl::collide resp. signed
//    distance) is sometimes poor; the separation along it is up to ~2e-2 m low.
constexpr double kOverestimate = 1e-9;
struct Tolerance {
  double separated_m;    // |d - d_ref| when the reference reports separated cores
  double penetrating_m;  // |d - d_ref| when the reference reports intersecting cores
};
Tolerance toleranceOf(const std::string& backend) {
  if (backend == "fcl-indep") return {5e-2, 5e-2};
  if (backend == "fcl-libccd") return {1e-6, 5e-2};
  return {1e-6, 1e-6};  // ccd-mpr, ccd-gjk: libccd on the point hulls, penetration exact here
}

Eigen::Isometry3d pose(double x, double y, double z, double angle = 0.0, Vector3d axis = Vector3d::UnitZ()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  X.translation() = Vector3d(x, y, z);
  return X;
}

std::vector<Vector3d> box(const Vector3d& c, const Vector3d& h) {
  std::vector<Vector3d> p;
  for (int k = 0; k < 8; ++k)
    p.push_back(c + Vector3d((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z()));
  return p;
}

/// Two arms over a torso, reaching into each other's space: spheres, capsules, boxes, a flat
/// triangle and random point clouds (hull with interior points).
Model twoArmModel() {
  test::ModelBuilder b("two_arms");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.06, 0.06);
  auto cloud = [&](const Vector3d& c, int n) {
    std::vector<Vector3d> p;
    for (int i = 0; i < n; ++i) p.push_back(c + Vector3d(u(rng), u(rng), u(rng)));
    return p;
  };
  const LinkIndex torso = b.addLink("torso", 0, JointType::kRevolute, pose(0, 0, 0.5), Vector3d::UnitZ());
  b.addVolume("torso_box", torso, 0.03, box(Vector3d(0, 0, 0.2), Vector3d(0.1, 0.15, 0.2)));
  for (int side = -1; side <= 1; side += 2) {
    const std::string s = side < 0 ? "r" : "l";
    const LinkIndex sh = b.addLink(s + "_shoulder", torso, JointType::kRevolute, pose(0, 0.25 * side, 0.35), Vector3d::UnitY());
    const LinkIndex up = b.addLink(s + "_upper", sh, JointType::kRevolute, pose(0, 0, 0), Vector3d::UnitX());
    const LinkIndex el = b.addLink(s + "_elbow", up, JointType::kRevolute, pose(0.3, 0, 0), Vector3d::UnitZ());
    const LinkIndex wr = b.addLink(s + "_wrist", el, JointType::kRevolute, pose(0.25, 0, 0), Vector3d::UnitY());
    b.addVolume(s + "_shoulder_sphere", sh, 0.07, {Vector3d(0, 0, 0)});
    b.addVolume(s + "_upper_capsule", up, 0.05, {Vector3d(0.05, 0, 0), Vector3d(0.28, 0, 0)});
    b.addVolume(s + "_forearm_box", el, 0.02, box(Vector3d(0.12, 0, 0), Vector3d(0.1, 0.03, 0.03)));
    b.addVolume(s + "_hand_cloud", wr, 0.01, cloud(Vector3d(0.08, 0, 0), 12));
    b.addVolume(s + "_palm_triangle", wr, 0.015, {Vector3d(0.05, -0.05, 0.03), Vector3d(0.15, 0.0, 0.03), Vector3d(0.05, 0.05, 0.03)});
  }
  Model m = b.finish();
  // Exclude pairs on adjacent links (joint-connected), as an SRDF would.
  const auto adjacent = [&](LinkIndex a, LinkIndex c) {
    const auto& k = m.kinematics;
    return (k.links[a].parent_joint >= 0 && k.joints[k.links[a].parent_joint].parent_link == c) ||
           (k.links[c].parent_joint >= 0 && k.joints[k.links[c].parent_joint].parent_link == a);
  };
  test::ModelBuilder b2 = b;
  for (VolumeIndex i = 0; i < static_cast<VolumeIndex>(m.volumes.size()); ++i)
    for (VolumeIndex j = i + 1; j < static_cast<VolumeIndex>(m.volumes.size()); ++j)
      if (adjacent(m.volumes[i].link, m.volumes[j].link)) b2.exclude(i, j, "adjacent");
  return b2.finish();
}

struct Summary {
  std::size_t pairs = 0, over = 0, selection_mismatch = 0;
  double max_sep = 0, max_pen = 0, max_over = 0;
};

Summary compare(const Model& model, const std::string& name, std::size_t configurations, std::uint32_t seed) {
  auto reference = makeDistanceBackend("reference", model);
  auto candidate = makeDistanceBackend(name, model);
  const Tolerance tol = toleranceOf(name);
  const std::size_t n = model.checked_pairs.size();
  const std::size_t n_p = static_cast<std::size_t>(std::max(1, model.params.n_p));
  std::vector<PairDistance> ref(n), got(n);
  std::vector<ContactPair> ref_sel(n_p), got_sel(n_p);
  std::vector<Eigen::Isometry3d> X_WL(model.kinematics.links.size());
  std::mt19937 rng(seed);
  Summary s;
  for (std::size_t c = 0; c < configurations; ++c) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    computeLinkPoses(model, q, X_WL);
    reference->computeDistances(X_WL, ref);
    candidate->computeDistances(X_WL, got);
    for (std::size_t k = 0; k < n; ++k) {
      ++s.pairs;
      const bool penetrating = ref[k].status == DistanceStatus::kPenetrating;
      const double dd = got[k].distance - ref[k].distance;
      const double t = penetrating ? tol.penetrating_m : tol.separated_m;
      (penetrating ? s.max_pen : s.max_sep) = std::max(penetrating ? s.max_pen : s.max_sep, std::abs(dd));
      s.max_over = std::max(s.max_over, dd);
      if (dd > kOverestimate) ++s.over;
      const auto& pr = model.checked_pairs[k];
      if (std::abs(dd) > t || dd > kOverestimate || !std::isfinite(got[k].distance))
        ADD_FAILURE() << name << " config " << c << " pair " << model.volumes[pr.a].name << "/"
                      << model.volumes[pr.b].name << " d=" << got[k].distance << " ref=" << ref[k].distance
                      << " status " << toString(got[k].status) << "/" << toString(ref[k].status);
    }
    // Same n_p closest pairs, up to ties within tolerance at the cut.
    const std::size_t m = selectClosestPairs(model, ref, X_WL, n_p, ref_sel);
    EXPECT_EQ(selectClosestPairs(model, got, X_WL, n_p, got_sel), m);
    const double cut = ref[ref_sel[m - 1].pair].distance;
    for (std::size_t i = 0; i < m; ++i)
      if (got_sel[i].pair != ref_sel[i].pair && ref[got_sel[i].pair].distance > cut + 2 * tol.penetrating_m) {
        ++s.selection_mismatch;
        ADD_FAILURE() << name << " config " << c << ": selected pair " << got_sel[i].pair << " (ref d="
                      << ref[got_sel[i].pair].distance << ") beyond the reference cut " << cut;
      }
    if (::testing::Test::HasFailure() && s.pairs > 50 * n) break;  // keep the log short
  }
  return s;
}

class BackendEquivalence : public ::testing::TestWithParam<std::string> {};

TEST_P(BackendEquivalence, MatchesReferenceOnTwoArmModel) {
  const Model model = twoArmModel();
  const std::size_t configs = std::getenv("SCA_LONG_TESTS") ? 100000 : 300;
  const Summary s = compare(model, GetParam(), configs, 42);
  EXPECT_EQ(s.over, 0u);
  EXPECT_EQ(s.selection_mismatch, 0u);
  std::printf("[ %s ] two_arms: %zu pairs (%zu checked per configuration), max |dd| separated %.2e, penetrating %.2e, "
              "max over-estimate %.2e, over-estimates > 1e-9 m: %zu\n",
              GetParam().c_str(), s.pairs, model.checked_pairs.size(), s.max_sep, s.max_pen, s.max_over, s.over);
}

TEST_P(BackendEquivalence, MatchesReferenceOnJustin) {
  const auto dir = test::modelsDir() / "justin";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "models/justin not in this tree yet";
  const Model model = loadModel(dir);
  const std::size_t configs = std::getenv("SCA_LONG_TESTS") ? 100000 : 100;
  const Summary s = compare(model, GetParam(), configs, 43);
  EXPECT_EQ(s.over, 0u);
  EXPECT_EQ(s.selection_mismatch, 0u);
  std::printf("[ %s ] justin: %zu pairs, max |dd| separated %.2e, penetrating %.2e, max over-estimate %.2e, "
              "over-estimates > 1e-9 m: %zu\n",
              GetParam().c_str(), s.pairs, s.max_sep, s.max_pen, s.max_over, s.over);
}

INSTANTIATE_TEST_SUITE_P(FclAndCcd, BackendEquivalence,
                         ::testing::Values("fcl-libccd", "fcl-indep", "ccd-mpr", "ccd-gjk"),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace sca
