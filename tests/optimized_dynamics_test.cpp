// The optimized dynamics (optimized/dynamics/TreeDynamics, backend "optimized") against the
// reference dynamics on hand-built trees (fixed joints carrying mass, prismatic joints, branches)
// and the bundled robots: M(q), g(q), point Jacobians; the one-pass factorization reproduces M
// (L^T L) and J M^-1 J^T of a dense solve; the dense-input factorization agrees with the fused
// one; update() allocates nothing. Tolerance 1e-12 relative: the same algorithm with merged
// bodies and a different summation order (measured worst printed).
#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dynamics_test_models.hpp"
#include "optimized/dynamics/tree_dynamics.hpp"
#include "sca/dynamics.hpp"
#include "sca/kinematics.hpp"
#include "sca/model_io.hpp"
#include "support/test_support.hpp"

namespace sca {
namespace {

constexpr double kRelTol = 1e-12;

struct Worst {
  double M = 0, g = 0, J = 0, LtL = 0, inv_mass = 0;
};

void compareWithReference(const Model& model, const std::string& what, int samples, Worst& worst) {
  const auto n = model.dof();
  auto ref = makeDynamicsBackend("reference", model);
  auto opt = makeDynamicsBackend("optimized", model);
  optimized::TreeDynamics tree(model), dense(model);
  std::mt19937 rng(42);
  Eigen::MatrixXd M_ref(n, n), M_opt(n, n);
  Eigen::VectorXd g_ref(n), g_opt(n);
  Eigen::Matrix3Xd J_ref(3, n), J_opt(3, n);
  std::vector<Eigen::Isometry3d> X_WL(model.kinematics.links.size());
  for (int sample = 0; sample < samples; ++sample) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    computeLinkPoses(model, q, X_WL);
    ref->setConfiguration(q, X_WL);
    opt->setConfiguration(q, X_WL);
    ref->massMatrix(M_ref);
    opt->massMatrix(M_opt);
    ref->gravityTorques(g_ref);
    opt->gravityTorques(g_opt);
    const double e_M = test::relativeError(M_opt, M_ref);
    const double e_g = test::relativeError(g_opt, g_ref, 1.0);
    EXPECT_LT(e_M, kRelTol) << what << " sample " << sample;
    EXPECT_LT(e_g, kRelTol) << what << " sample " << sample;
    worst.M = std::max(worst.M, e_M);
    worst.g = std::max(worst.g, e_g);
    for (std::size_t link = 0; link < model.kinematics.links.size(); ++link) {
      const Eigen::Vector3d p_L = test::randomPose(rng).translation();
      ref->pointJacobian(static_cast<LinkIndex>(link), p_L, J_ref);
      opt->pointJacobian(static_cast<LinkIndex>(link), p_L, J_opt);
      const double e_J = test::relativeError(J_opt, J_ref, 1.0);
      EXPECT_LT(e_J, kRelTol) << what << " link " << link;
      worst.J = std::max(worst.J, e_J);
    }
    // The factor: L^T L = M, and J M^-1 J^T along a path equals a dense solve.
    ASSERT_TRUE(tree.update(X_WL)) << what;
    ASSERT_TRUE(dense.factorize(M_ref)) << what;
    const Eigen::LLT<Eigen::MatrixXd> llt(M_ref);
    for (std::size_t link = 1; link < model.kinematics.links.size(); ++link) {
      const auto l = static_cast<LinkIndex>(link);
      if (tree.path(l).empty()) continue;
      const Eigen::Vector3d p_W = X_WL[l] * test::randomPose(rng).translation();
      const Eigen::Vector3d e = test::randomUnit(rng);
      Eigen::VectorXd J = Eigen::VectorXd::Zero(n), x = Eigen::VectorXd::Zero(n), x2 = Eigen::VectorXd::Zero(n);
      const Eigen::VectorXd qd = Eigen::VectorXd::Ones(n);
      const double d_dot = tree.projectedJacobian(l, p_W, e, qd, J);
      ref->pointJacobian(l, X_WL[l].inverse() * p_W, J_ref);
      const Eigen::VectorXd J_dense = J_ref.transpose() * e;
      EXPECT_LT(test::relativeError(J, J_dense, 1.0), kRelTol) << what << " link " << link;
      EXPECT_NEAR(d_dot, J_dense.sum(), 1e-12 * std::max(1.0, std::abs(d_dot)));
      const double inv_ref = J_dense.dot(llt.solve(J_dense));
      const double inv_fused = tree.inverseMass(l, J, x);
      const double inv_dense = dense.inverseMass(l, J, x2);
      const double e_inv = std::max(std::abs(inv_fused - inv_ref), std::abs(inv_dense - inv_ref)) / std::max(inv_ref, 1e-12);
      EXPECT_LT(e_inv, 1e-10) << what << " link " << link;
      worst.inv_mass = std::max(worst.inv_mass, e_inv);
      // pointMotion, the cycle's one-pass form, is bitwise projectedJacobian + inverseMass, and
      // writes nothing off the path.
      Eigen::VectorXd J_one = Eigen::VectorXd::Constant(n, 7.0), x_one = Eigen::VectorXd::Constant(n, 7.0);
      const optimized::TreeDynamics::PointMotion one = tree.pointMotion(l, p_W, e, qd, J_one, x_one);
      EXPECT_EQ(one.d_dot, d_dot) << what << " link " << link;
      EXPECT_EQ(one.inv_mass, inv_fused) << what << " link " << link;
      for (Eigen::Index j = 0; j < n; ++j) {
        const bool on_path = std::find(tree.path(l).begin(), tree.path(l).end(), j) != tree.path(l).end();
        EXPECT_EQ(J_one[j], on_path ? J[j] : 7.0) << what << " link " << link << " dof " << j;
        EXPECT_EQ(x_one[j], on_path ? x[j] : 7.0) << what << " link " << link << " dof " << j;
      }
    }
  }
}

TEST(OptimizedDynamics, AgreesWithTheReferenceOnHandBuiltTrees) {
  Worst worst;
  for (const auto& [name, model] : test::handBuiltModels()) compareWithReference(model, name, 20, worst);
  std::printf("hand-built: worst rel M %.2g g %.2g J %.2g J M^-1 J^T %.2g\n", worst.M, worst.g, worst.J, worst.inv_mass);
}

// Every depth: a 24-joint chain has rows of depth 1 ... 24, the fixed-width row kernels (up to
// 16) and the plain loops beyond.
TEST(OptimizedDynamics, AgreesWithTheReferenceOnADeepChain) {
  Worst worst;
  compareWithReference(test::randomChain(11, 24, 4), "chain24_mixed", 10, worst);
  std::printf("chain24: worst rel M %.2g g %.2g J %.2g J M^-1 J^T %.2g\n", worst.M, worst.g, worst.J, worst.inv_mass);
}

// The plain x86-64 build of update() (what a CPU without AVX2 runs) against the dispatched one
// (AVX2 + FMA here): M and g agree to 1e-12 relative, J M^-1 J^T through the factor to 1e-10 (the
// tolerance against a dense solve above: FMA rounding, amplified by the conditioning of M).
TEST(OptimizedDynamics, PortableKernelAgreesWithTheDispatchedOne) {
  std::vector<test::NamedModel> models = test::handBuiltModels();
  models.push_back({"chain24_mixed", test::randomChain(11, 24, 4)});
  models.push_back({"justin", loadModel(test::modelsDir() / "justin")});
  double worst_M = 0, worst_g = 0, worst_inv = 0;
  for (const auto& [name, model] : models) {
    optimized::TreeDynamics fast(model), portable(model, optimized::TreeDynamics::Kernel::kPortable);
    EXPECT_STREQ(portable.kernelName(), "x86-64");
    const auto n = model.dof();
    std::mt19937 rng(5);
    std::vector<Eigen::Isometry3d> X_WL(model.kinematics.links.size());
    Eigen::MatrixXd M_fast(n, n), M_portable(n, n);
    Eigen::VectorXd J = Eigen::VectorXd::Zero(n), x = Eigen::VectorXd::Zero(n);
    for (int sample = 0; sample < 10; ++sample) {
      computeLinkPoses(model, test::randomConfiguration(model, rng), X_WL);
      ASSERT_TRUE(fast.update(X_WL)) << name;
      ASSERT_TRUE(portable.update(X_WL)) << name;
      fast.massMatrix(M_fast);
      portable.massMatrix(M_portable);
      const double e_M = test::relativeError(M_portable, M_fast);
      const double e_g = test::relativeError(portable.gravity(), fast.gravity(), 1.0);
      EXPECT_LT(e_M, kRelTol) << name;
      EXPECT_LT(e_g, kRelTol) << name;
      worst_M = std::max(worst_M, e_M);
      worst_g = std::max(worst_g, e_g);
      for (std::size_t link = 1; link < model.kinematics.links.size(); ++link) {
        const auto l = static_cast<LinkIndex>(link);
        if (fast.path(l).empty()) continue;
        const Eigen::Vector3d p_W = X_WL[l] * test::randomPose(rng).translation();
        const Eigen::Vector3d e = test::randomUnit(rng);
        fast.projectedJacobian(l, p_W, e, Eigen::VectorXd::Zero(n), J);
        const double inv_fast = fast.inverseMass(l, J, x);
        const double inv_portable = portable.inverseMass(l, J, x);
        const double e_inv = std::abs(inv_portable - inv_fast) / std::max(inv_fast, 1e-12);
        EXPECT_LT(e_inv, 1e-10) << name << " link " << link;
        worst_inv = std::max(worst_inv, e_inv);
      }
    }
  }
  std::printf("portable vs dispatched: worst rel M %.2g g %.2g J M^-1 J^T %.2g\n", worst_M, worst_g, worst_inv);
}

class OptimizedDynamicsRobots : public ::testing::TestWithParam<std::string> {};

TEST_P(OptimizedDynamicsRobots, AgreesWithTheReference) {
  Worst worst;
  compareWithReference(loadModel(test::modelsDir() / GetParam()), GetParam(), 20, worst);
  std::printf("%s: worst rel M %.2g g %.2g J %.2g J M^-1 J^T %.2g\n", GetParam().c_str(), worst.M, worst.g, worst.J,
              worst.inv_mass);
}

TEST_P(OptimizedDynamicsRobots, UpdateAllocatesNothing) {
  const Model model = loadModel(test::modelsDir() / GetParam());
  optimized::TreeDynamics tree(model);
  std::mt19937 rng(7);
  std::vector<std::vector<Eigen::Isometry3d>> poses;
  for (int k = 0; k < 20; ++k) {
    std::vector<Eigen::Isometry3d> X(model.kinematics.links.size());
    computeLinkPoses(model, test::randomConfiguration(model, rng), X);
    poses.push_back(X);
  }
  const test::AllocationCounter counter;
  for (const auto& X : poses) EXPECT_TRUE(tree.update(X));
  EXPECT_EQ(counter.count(), 0);
}

INSTANTIATE_TEST_SUITE_P(Models, OptimizedDynamicsRobots, ::testing::Values("justin", "baxter", "panda"));

// A non-positive-definite mass matrix (a massless chain) is reported, never a NaN factor.
TEST(OptimizedDynamics, RejectsASingularMassMatrix) {
  test::ModelBuilder b("massless");
  const LinkIndex l1 = b.addLink("l1", 0, JointType::kRevolute, Eigen::Isometry3d::Identity(), Eigen::Vector3d::UnitZ());
  b.addLink("l2", l1, JointType::kRevolute, Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0)), Eigen::Vector3d::UnitZ());
  const Model model = b.finish();
  optimized::TreeDynamics tree(model);
  std::vector<Eigen::Isometry3d> X(model.kinematics.links.size());
  computeLinkPoses(model, Eigen::VectorXd::Zero(model.dof()), X);
  EXPECT_FALSE(tree.update(X));
}

}  // namespace
}  // namespace sca
