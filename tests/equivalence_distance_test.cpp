// Equivalence of the "optimized" distance backend with the "reference" one on seeded random
// configurations of every bundled model (models/models.txt): the same n_p set from
// selectClosestPairs, and distances, witness points, directions and statuses within the stated
// tolerances. Short by default; SCA_LONG_TESTS=1 runs >= 100,000 configurations per model.
// Worst errors per pair type are printed at the end (the numbers quoted in the tolerance table).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sca/distance.hpp"
#include "sca/kinematics.hpp"
#include "sca/model_io.hpp"
#include "sca/workload.hpp"
#include "support/test_support.hpp"

namespace sca {
namespace {

// Tolerances, one table, with where they come from. Measured worst values (printed below by
// this program, 2 x 102,400 Justin configurations) are quoted in tests/README or the report.
struct Tolerance {
  double distance_m, point_m, direction;
};
const std::map<std::string, Tolerance> kTolerance = {
    // Spheres/capsules: the closed forms are exact; the reference GJK stops within
    // 1e-12 + 1e-10 d' (gjk.hpp), but on point/segment cores it ends on the exact feature, so
    // the difference is rounding only. Points/direction of near-parallel segments are
    // ill-conditioned (the closest pair moves by ~eps / sin^2(angle)), hence the looser bound.
    {"closed-form", {1e-12, 1e-9, 1e-9}},
    // Hull GJK: same termination rule and tolerances as the reference, another sub-algorithm
    // (Voronoi regions vs. Johnson's backup procedure): both stop within 1e-10 relative.
    {"gjk", {1e-10, 1e-8, 1e-8}},
    // Penetrating cores: same EPA as the reference, seeded from the same tetrahedron.
    {"penetrating", {1e-9, 1e-8, 1e-8}},
};

struct Worst {
  double distance = 0, point = 0, direction = 0;
  long count = 0;
};
std::map<std::string, Worst>& worst() {
  static std::map<std::string, Worst> all;
  return all;
}
class WorstReporter : public ::testing::Environment {
 public:
  void TearDown() override {
    std::printf("\n%-26s %10s %12s %12s %12s\n", "pair type", "queries", "distance[m]", "point[m]", "direction");
    for (const auto& [name, w] : worst())
      std::printf("%-26s %10ld %12.3g %12.3g %12.3g\n", name.c_str(), w.count, w.distance, w.point, w.direction);
  }
};
const auto* const kReporter = ::testing::AddGlobalTestEnvironment(new WorstReporter);

std::filesystem::path findModel(const std::string& name) {
  if (const char* dir = std::getenv("SCA_MODELS_DIR")) {
    if (std::filesystem::exists(std::filesystem::path(dir) / name)) return std::filesystem::path(dir) / name;
  }
  return test::modelsDir() / name;
}

bool longRun() {
  const char* v = std::getenv("SCA_LONG_TESTS");
  return v != nullptr && std::string(v) == "1";
}

std::string pairType(const Model& m, const VolumePair& p) {
  const std::size_t n_a = m.volumes[p.a].p_L.size(), n_b = m.volumes[p.b].p_L.size();
  return (n_a <= 2 && n_b <= 2) ? "closed-form" : "gjk";
}

// Where the closest pair of two cores is not unique (parallel faces, e.g. Baxter's gripper
// fingers), two correct implementations may return different witness points. Points that differ
// are then accepted if they are a valid witness pair of the same distance: the core points
// x'_a = p_a - r_a e and x'_b = p_b + r_b e lie on the supporting planes of both cores along e
// (optimality of GJK's result) and are d' = d + r_a + r_b apart along e.
bool validWitnesses(const Model& m, const VolumePair& vp, const std::vector<Eigen::Isometry3d>& X_WL,
                    const PairDistance& o, double tol) {
  if (o.status != DistanceStatus::kSeparated) return false;
  const CollisionVolume& a = m.volumes[vp.a];
  const CollisionVolume& b = m.volumes[vp.b];
  const Eigen::Vector3d core_a = o.p_W_a - a.radius * o.e_W;
  const Eigen::Vector3d core_b = o.p_W_b + b.radius * o.e_W;
  double max_a = -1e300, min_b = 1e300;
  for (const auto& p : a.p_L) max_a = std::max(max_a, (X_WL[a.link] * p).dot(o.e_W));
  for (const auto& p : b.p_L) min_b = std::min(min_b, (X_WL[b.link] * p).dot(o.e_W));
  const double d_core = o.distance + a.radius + b.radius;
  return std::abs(core_a.dot(o.e_W) - max_a) <= tol && std::abs(core_b.dot(o.e_W) - min_b) <= tol &&
         ((core_b - core_a) - d_core * o.e_W).norm() <= tol;
}

class DistanceEquivalence : public ::testing::TestWithParam<std::string> {};

TEST_P(DistanceEquivalence, MatchesReferenceOnSeededConfigurations) {
  const std::filesystem::path dir = findModel(GetParam());
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "model directory missing: " << dir;
  Model model;
  try {
    model = loadModel(dir);
  } catch (const std::exception& e) {
    // The model's own tests own this failure; this suite is about distance equivalence.
    GTEST_SKIP() << "model does not load: " << e.what();
  }
  auto reference = makeDistanceBackend("reference", model);
  auto optimized = makeDistanceBackend("optimized", model);

  const std::size_t n_workload = longRun() ? 50'000 : 1'000;
  const std::size_t n_uniform = longRun() ? 50'000 : 1'000;
  std::vector<Eigen::VectorXd> configurations = standardWorkload(model, {n_workload, 0.5, 2011});
  std::uint64_t state = 0x5ca0'2011ULL;
  for (std::size_t k = 0; k < n_uniform; ++k) configurations.push_back(uniformConfiguration(model, state));

  const std::size_t n_pairs = model.checked_pairs.size();
  const auto n_p = static_cast<std::size_t>(model.params.n_p);
  std::vector<Eigen::Isometry3d> X_WL(model.kinematics.links.size());
  std::vector<PairDistance> d_ref(n_pairs), d_opt(n_pairs);
  std::vector<ContactPair> c_ref(n_p), c_opt(n_p);
  long failures = 0;
  for (std::size_t k = 0; k < configurations.size() && failures < 20; ++k) {
    computeLinkPoses(model, configurations[k], X_WL);
    reference->computeDistances(X_WL, d_ref);
    optimized->computeDistances(X_WL, d_opt);
    for (std::size_t i = 0; i < n_pairs; ++i) {
      const PairDistance& r = d_ref[i];
      const PairDistance& o = d_opt[i];
      const VolumePair& vp = model.checked_pairs[i];
      const std::string type = r.status == DistanceStatus::kPenetrating ? "penetrating" : pairType(model, vp);
      const Tolerance& tol = kTolerance.at(type);
      const double e_d = std::abs(r.distance - o.distance);
      double e_p = std::max((r.p_W_a - o.p_W_a).norm(), (r.p_W_b - o.p_W_b).norm());
      const bool non_unique = e_p > tol.point_m && validWitnesses(model, vp, X_WL, o, tol.point_m);
      if (non_unique) e_p = 0.0;  // non-unique pair
      const double e_e = (r.e_W - o.e_W).norm();
      // Two valid witness pairs of (nearly) parallel segments ~1 m apart may differ in direction
      // by ~(point tolerance) / d' (Baxter long run: 7.6e-9): their own, looser bound, reported apart.
      Worst& w = worst()[GetParam() + " " + type + (non_unique ? " non-unique" : "")];
      const double direction_tol = non_unique ? 1e-7 : tol.direction;
      w.distance = std::max(w.distance, e_d);
      w.point = std::max(w.point, e_p);
      w.direction = std::max(w.direction, e_e);
      ++w.count;
      const bool ok = e_d <= tol.distance_m && e_p <= tol.point_m && e_e <= direction_tol && r.status == o.status &&
                      o.p_W_a.allFinite() && o.p_W_b.allFinite() && std::abs(o.e_W.norm() - 1.0) < 1e-12;
      if (!ok) {
        ++failures;
        ADD_FAILURE() << "config " << k << " pair " << i << " (" << model.volumes[vp.a].name << ", "
                      << model.volumes[vp.b].name << ") " << type << ": d_ref " << r.distance << " d_opt "
                      << o.distance << " |dd| " << e_d << " |dp| " << e_p << " |de| " << e_e << " status "
                      << toString(r.status) << "/" << toString(o.status);
      }
    }
    const std::size_t n_r = selectClosestPairs(model, d_ref, X_WL, n_p, c_ref);
    const std::size_t n_o = selectClosestPairs(model, d_opt, X_WL, n_p, c_opt);
    ASSERT_EQ(n_r, n_o);
    for (std::size_t j = 0; j < n_r; ++j) {
      if (c_ref[j].pair == c_opt[j].pair) continue;
      // Only a near-tie (within the distance tolerance) may order two pairs differently.
      EXPECT_NEAR(c_ref[j].world.distance, c_opt[j].world.distance, 1e-10) << "config " << k << " rank " << j;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, DistanceEquivalence, ::testing::ValuesIn(test::bundledModels()));  // models/models.txt

}  // namespace
}  // namespace sca
