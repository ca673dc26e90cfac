// Reference dynamics (CRBA, composite gravity, point Jacobians, RNEA) against independent
// checks: closed forms, finite differences of forward kinematics and of the potential energy,
// a mass matrix rebuilt column by column from the RNEA, the power identity of C(q, qd), and an
// allocation counter around the hot calls. Comparison with Simbody: dynamics_simbody_test.cpp.
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "dynamics_test_models.hpp"
#include "reference/dynamics/reference_dynamics.hpp"
#include "sca/dynamics.hpp"
#include "sca/kinematics.hpp"
#include "sca/model_io.hpp"
#include "support/test_support.hpp"

// --- malloc interposition: Eigen allocates with std::malloc, not operator new, so the
// AllocationCounter alone would miss a dynamic Eigen temporary. glibc lets the executable
// interpose malloc/calloc/realloc; these forward to glibc's own entry points and count.
// Under AddressSanitizer (which owns malloc) the interposition is off and only operator new
// is counted.
#if defined(__SANITIZE_ADDRESS__)
#define SCA_COUNT_MALLOC 0
#else
#define SCA_COUNT_MALLOC 1
#endif
namespace {
std::atomic<bool> g_count_mallocs{false};
std::atomic<long> g_malloc_calls{0};
}  // namespace
#if SCA_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
}
extern "C" void* malloc(std::size_t n) {
  if (g_count_mallocs.load(std::memory_order_relaxed)) g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  if (g_count_mallocs.load(std::memory_order_relaxed)) g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (g_count_mallocs.load(std::memory_order_relaxed)) g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
#endif

namespace sca {
namespace {

using reference::ReferenceDynamics;

// Tolerances, each with where it comes from.
constexpr double kFdStep = 1e-6;         // central differences: truncation O(h^2) ~ 1e-12
constexpr double kJacobianFdTol = 1e-7;  // [m/rad]; round-off ~ eps |p| / h ~ 1e-10 for |p| ~ 1 m
constexpr double kGravityFdRelTol = 1e-7;  // relative to max|g|; round-off ~ eps |V| / h
constexpr double kSameMathRelTol = 1e-12;  // two exact algorithms, reordered floating point

using test::translation;

TEST(ReferenceDynamics, IsRegisteredAndAllocationFree) {
  const Model model = test::randomChain(1, 3);
  auto backend = makeDynamicsBackend("reference", model);
  EXPECT_EQ(backend->name(), "reference");
  EXPECT_TRUE(backend->allocationFree());
}

// A pendulum about the world y axis whose mass hangs on a link welded to the moving one: the
// fixed joint's inertia must composite through. COM at distance l along the moving link's x.
TEST(ReferenceDynamics, PendulumThroughFixedJointMatchesClosedForm) {
  const double m = 2.5, l = 0.4, r = 0.05;
  test::ModelBuilder b("pendulum");
  const LinkIndex arm = b.addLink("arm", 0, JointType::kRevolute, translation(0, 0, 1), Eigen::Vector3d::UnitY());
  b.addLink("bob", arm, JointType::kFixed, translation(l, 0, 0), Eigen::Vector3d::UnitZ(),
            test::sphereInertia(m, Eigen::Vector3d::Zero(), r));
  const Model model = b.finish();
  ReferenceDynamics dyn(model);
  for (const double q : {0.0, 0.3, -1.2, 2.9}) {
    test::setConfiguration(dyn, model, Eigen::VectorXd::Constant(1, q));
    Eigen::MatrixXd M(1, 1);
    Eigen::VectorXd g(1);
    dyn.massMatrix(M);
    dyn.gravityTorques(g);
    // COM at (l cos q, 0, 1 - l sin q): V = m 9.81 z, g = dV/dq = -m 9.81 l cos q.
    EXPECT_NEAR(M(0, 0), m * l * l + 0.4 * m * r * r, 1e-14) << "q=" << q;
    EXPECT_NEAR(g[0], -m * 9.81 * l * std::cos(q), 1e-13) << "q=" << q;
    Eigen::Matrix3Xd J(3, 1);
    dyn.pointJacobian(2, Eigen::Vector3d::Zero(), J);  // the bob's origin: d/dq (l cos q, 0, -l sin q)
    EXPECT_LT((J.col(0) - Eigen::Vector3d(-l * std::sin(q), 0, -l * std::cos(q))).norm(), 1e-14);
  }
}

// Parameter: a hand-built tree (dynamics_test_models.hpp) or a directory under models/.
class ReferenceOnModels : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    for (const test::NamedModel& m : test::handBuiltModels())
      if (m.name == GetParam()) return;
    // The robot models are committed: a missing or unloadable one is a failure, never a skip.
    ASSERT_TRUE(std::filesystem::exists(test::modelsDir() / GetParam())) << "models/" << GetParam() << " missing";
    ASSERT_NO_THROW(named()) << "models/" << GetParam() << " does not load";
  }
  const test::NamedModel& named() const {
    static std::map<std::string, test::NamedModel> cache;
    auto it = cache.find(GetParam());
    if (it == cache.end()) {
      test::NamedModel m{GetParam(), {}};
      bool found = false;
      for (test::NamedModel& h : test::handBuiltModels())
        if (h.name == GetParam()) m = std::move(h), found = true;
      if (!found) m.model = loadModel(test::modelsDir() / GetParam());
      it = cache.emplace(GetParam(), std::move(m)).first;
    }
    return it->second;
  }
};

TEST_P(ReferenceOnModels, PointJacobianMatchesCentralDifferencesOfForwardKinematics) {
  const Model& model = named().model;
  const auto n = model.dof();
  const auto links = model.kinematics.links.size();
  ReferenceDynamics dyn(model);
  std::mt19937 rng(11);
  std::vector<Eigen::Isometry3d> X_plus(links), X_minus(links);
  Eigen::Matrix3Xd J(3, n);
  for (int sample = 0; sample < 20; ++sample) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    test::setConfiguration(dyn, model, q);
    for (std::size_t link = 0; link < links; ++link) {
      const Eigen::Vector3d p_L = test::randomPose(rng).translation();
      dyn.pointJacobian(static_cast<LinkIndex>(link), p_L, J);
      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd q_plus = q, q_minus = q;
        q_plus[i] += kFdStep;
        q_minus[i] -= kFdStep;
        computeLinkPoses(model, q_plus, X_plus);
        computeLinkPoses(model, q_minus, X_minus);
        const Eigen::Vector3d fd = (X_plus[link] * p_L - X_minus[link] * p_L) / (2 * kFdStep);
        EXPECT_LT((J.col(i) - fd).cwiseAbs().maxCoeff(), kJacobianFdTol)
            << named().name << " sample " << sample << " link " << model.kinematics.links[link].name << " dof " << i;
      }
    }
  }
}

TEST_P(ReferenceOnModels, GravityTorquesAreTheGradientOfThePotentialEnergy) {
  const Model& model = named().model;
  ReferenceDynamics dyn(model);
  std::mt19937 rng(12);
  Eigen::VectorXd g(model.dof());
  for (int sample = 0; sample < 50; ++sample) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    test::setConfiguration(dyn, model, q);
    dyn.gravityTorques(g);
    Eigen::VectorXd fd(model.dof());
    for (int i = 0; i < model.dof(); ++i) {
      Eigen::VectorXd q_plus = q, q_minus = q;
      q_plus[i] += kFdStep;
      q_minus[i] -= kFdStep;
      fd[i] = (test::potentialEnergy(model, q_plus) - test::potentialEnergy(model, q_minus)) / (2 * kFdStep);
    }
    EXPECT_LT(test::relativeError(g, fd, 1.0), kGravityFdRelTol) << named().name << " sample " << sample;
  }
}

TEST_P(ReferenceOnModels, MassMatrixEqualsColumnsOfRneaAndIsSymmetricPositiveDefinite) {
  const Model& model = named().model;
  const auto n = model.dof();
  ReferenceDynamics dyn(model);
  std::mt19937 rng(13);
  Eigen::MatrixXd M(n, n), M_rnea(n, n);
  Eigen::VectorXd tau(n), tau0(n), g(n);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  for (int sample = 0; sample < 50; ++sample) {
    test::setConfiguration(dyn, model, test::randomConfiguration(model, rng));
    dyn.massMatrix(M);
    dyn.gravityTorques(g);
    dyn.inverseDynamics(zero, zero, tau0);  // = g(q)
    EXPECT_LT(test::relativeError(tau0, g, 1.0), kSameMathRelTol) << named().name << " sample " << sample;
    for (int k = 0; k < n; ++k) {  // M e_k = tau(q, 0, e_k) - tau(q, 0, 0)
      dyn.inverseDynamics(zero, Eigen::VectorXd::Unit(n, k), tau);
      M_rnea.col(k) = tau - tau0;
    }
    EXPECT_LT(test::relativeError(M, M_rnea), kSameMathRelTol) << named().name << " sample " << sample;
    EXPECT_EQ((M - M.transpose()).cwiseAbs().maxCoeff(), 0.0) << "CRBA writes both triangles";
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(M).info(), Eigen::Success) << named().name << " sample " << sample;
  }
}

// Velocity terms of the RNEA: C(q, qd) qd = tau(q, qd, 0) - g(q) must satisfy the power
// identity qd^T C qd = 1/2 qd^T Mdot qd (Mdot - 2C skew-symmetric), with Mdot from central
// differences of the CRBA along qd.
TEST_P(ReferenceOnModels, RneaVelocityTermsSatisfyThePowerIdentity) {
  const Model& model = named().model;
  const auto n = model.dof();
  ReferenceDynamics dyn(model);
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd M_plus(n, n), M_minus(n, n);
  Eigen::VectorXd tau(n), g(n);
  for (int sample = 0; sample < 30; ++sample) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    Eigen::VectorXd qd(n);
    for (int i = 0; i < n; ++i) qd[i] = u(rng);
    test::setConfiguration(dyn, model, q + kFdStep * qd);
    dyn.massMatrix(M_plus);
    test::setConfiguration(dyn, model, q - kFdStep * qd);
    dyn.massMatrix(M_minus);
    const double half_qd_Mdot_qd = 0.5 * qd.dot((M_plus - M_minus) * qd) / (2 * kFdStep);
    test::setConfiguration(dyn, model, q);
    dyn.gravityTorques(g);
    dyn.inverseDynamics(qd, Eigen::VectorXd::Zero(n), tau);
    const double qd_C_qd = qd.dot(tau - g);
    EXPECT_NEAR(qd_C_qd, half_qd_Mdot_qd, 1e-6 * (1.0 + std::abs(half_qd_Mdot_qd)))
        << named().name << " sample " << sample;
  }
}

TEST_P(ReferenceOnModels, HotCallsDoNotAllocate) {
  const Model& model = named().model;
  const auto n = model.dof();
  ReferenceDynamics dyn(model);
  std::mt19937 rng(15);
  const Eigen::VectorXd q = test::randomConfiguration(model, rng);
  const Eigen::VectorXd qd = test::randomConfiguration(model, rng);
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd g(n), tau(n);
  Eigen::Matrix3Xd J(3, n);
  const Eigen::Vector3d p_L(0.1, -0.2, 0.3);
  std::vector<Eigen::Isometry3d> X_WL(model.kinematics.links.size());
  computeLinkPoses(model, q, X_WL);  // the cycle's forward kinematics, outside the backend
  g_malloc_calls = 0;
  std::int64_t news = 0;
  {
    test::AllocationCounter counter;
    g_count_mallocs = true;
    for (int rep = 0; rep < 3; ++rep) {
      dyn.setConfiguration(q, X_WL);
      dyn.massMatrix(M);
      dyn.gravityTorques(g);
      for (LinkIndex link = 0; link < static_cast<LinkIndex>(model.kinematics.links.size()); ++link)
        dyn.pointJacobian(link, p_L, J);
      dyn.inverseDynamics(qd, qd, tau);
    }
    g_count_mallocs = false;
    news = counter.count();
  }
  EXPECT_EQ(news, 0) << "operator new calls";
  EXPECT_EQ(g_malloc_calls.load(), 0) << "malloc/calloc/realloc calls";
}

std::vector<std::string> handBuiltNames() {
  std::vector<std::string> names;
  for (const test::NamedModel& m : test::handBuiltModels()) names.push_back(m.name);
  return names;
}
INSTANTIATE_TEST_SUITE_P(HandBuilt, ReferenceOnModels, ::testing::ValuesIn(handBuiltNames()),
                         [](const auto& info) { return info.param; });
INSTANTIATE_TEST_SUITE_P(Robots, ReferenceOnModels, ::testing::Values("justin", "baxter", "panda"),
                         [](const auto& info) { return info.param; });

// The allocation counter itself must see an Eigen heap temporary, or the test above proves nothing.
TEST(ReferenceDynamics, MallocCounterSeesEigenAllocations) {
  if (!SCA_COUNT_MALLOC) GTEST_SKIP() << "malloc interposition is off under AddressSanitizer";
  g_malloc_calls = 0;
  g_count_mallocs = true;
  Eigen::VectorXd v(100);
  v.setOnes();
  g_count_mallocs = false;
  EXPECT_GE(g_malloc_calls.load(), 1);
  EXPECT_EQ(v.sum(), 100.0);
}

}  // namespace
}  // namespace sca
