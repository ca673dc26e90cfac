// Reference dynamics against the Simbody 3.7 backend: M(q), g(q) and point Jacobians at seeded
// random configurations of hand-built trees and of the repository's robot models.
//
// Norm: element-wise max, relative to the largest entry of the Simbody result,
//   err(A, B) = max_ij |A_ij - B_ij| / max_ij |B_ij|   (floor 1 for g, which may vanish).
#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics_test_models.hpp"
#include "sca/dynamics.hpp"
#include "sca/model_io.hpp"
#include "support/test_support.hpp"

namespace sca {
namespace {

// Two exact O(n) / O(n^2) algorithms in double precision; Simbody works in body-frame spatial
// algebra, the reference in world coordinates. Measured worst case is ~1e-14 (see the report).
constexpr double kRelTol = 1e-9;

struct Agreement {
  double M = 0.0, g = 0.0, J = 0.0;
};

Agreement compareBackends(const Model& model, std::uint32_t seed, int samples, const std::string& what) {
  const auto n = model.dof();
  auto ref = makeDynamicsBackend("reference", model);
  auto sim = makeDynamicsBackend("simbody", model);
  std::mt19937 rng(seed);
  Eigen::MatrixXd M_ref(n, n), M_sim(n, n);
  Eigen::VectorXd g_ref(n), g_sim(n);
  Eigen::Matrix3Xd J_ref(3, n), J_sim(3, n);
  Agreement worst;
  for (int sample = 0; sample < samples; ++sample) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    test::setConfiguration(*ref, model, q);
    test::setConfiguration(*sim, model, q);
    ref->massMatrix(M_ref);
    sim->massMatrix(M_sim);
    ref->gravityTorques(g_ref);
    sim->gravityTorques(g_sim);
    const double e_M = test::relativeError(M_ref, M_sim);
    const double e_g = test::relativeError(g_ref, g_sim, 1.0);
    EXPECT_LT(e_M, kRelTol) << what << " sample " << sample;
    EXPECT_LT(e_g, kRelTol) << what << " sample " << sample << "\nref " << g_ref.transpose() << "\nsim " << g_sim.transpose();
    worst.M = std::max(worst.M, e_M);
    worst.g = std::max(worst.g, e_g);
    for (std::size_t link = 0; link < model.kinematics.links.size(); ++link) {
      const Eigen::Vector3d p_L = test::randomPose(rng).translation();
      ref->pointJacobian(static_cast<LinkIndex>(link), p_L, J_ref);
      sim->pointJacobian(static_cast<LinkIndex>(link), p_L, J_sim);
      const double e_J = (J_ref - J_sim).cwiseAbs().maxCoeff() / std::max(J_sim.cwiseAbs().maxCoeff(), 1.0);
      EXPECT_LT(e_J, kRelTol) << what << " sample " << sample << " link " << model.kinematics.links[link].name;
      worst.J = std::max(worst.J, e_J);
    }
  }
  return worst;
}

void report(const std::string& what, const Agreement& a) {
  std::printf("[agreement] %-22s max rel err  M %.2e  g %.2e  J %.2e\n", what.c_str(), a.M, a.g, a.J);
}

TEST(SimbodyDynamics, IsRegisteredAndSaysItAllocates) {
  const Model model = test::randomChain(1, 3);
  auto backend = makeDynamicsBackend("simbody", model);
  EXPECT_EQ(backend->name(), "simbody");
  EXPECT_FALSE(backend->allocationFree());
}

TEST(SimbodyDynamics, AgreesWithReferenceOnHandBuiltTrees) {
  for (const test::NamedModel& m : test::handBuiltModels()) report(m.name, compareBackends(m.model, 21, 100, m.name));
}

// Off-axis gravity (the model's gravity_W is used, not a hard-coded -z).
TEST(SimbodyDynamics, AgreesWithReferenceUnderTiltedGravity) {
  Model model = test::randomHumanoidTree(7);
  model.params.gravity_W = Eigen::Vector3d(1.5, -2.0, -9.0);
  report("tilted_gravity", compareBackends(model, 22, 50, "tilted gravity"));
}

class SimbodyOnRobotModels : public ::testing::TestWithParam<std::string> {};

TEST_P(SimbodyOnRobotModels, AgreesWithReference) {
  const auto dir = test::modelsDir() / GetParam();
  // The models are committed: a missing or unloadable one is a failure, never a skip.
  ASSERT_TRUE(std::filesystem::exists(dir)) << "model directory missing: " << dir;
  Model model;
  ASSERT_NO_THROW(model = loadModel(dir)) << "model " << dir << " does not load";
  report(GetParam(), compareBackends(model, 23, 50, GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Models, SimbodyOnRobotModels, ::testing::Values("justin", "baxter", "panda", "mujoco_humanoid", "mjcf_torso"));

}  // namespace
}  // namespace sca
