// Forward kinematics (2) against hand-computed poses of small chains; setDynamicsConfiguration
// hands the dynamics exactly those poses.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sca/dynamics.hpp"
#include "sca/kinematics.hpp"
#include "sca/model_io.hpp"
#include "support/test_support.hpp"

namespace sca {
namespace {

constexpr double kTol = 1e-12;  // a few rounding steps of products of unit quaternions

using test::translation;

TEST(Kinematics, PlanarTwoLinkArmMatchesClosedForm) {
  test::ModelBuilder b("planar");
  const LinkIndex l1 = b.addLink("l1", 0, JointType::kRevolute, translation(0, 0, 0.5), Eigen::Vector3d::UnitZ());
  const LinkIndex l2 = b.addLink("l2", l1, JointType::kRevolute, translation(0.4, 0, 0), Eigen::Vector3d::UnitZ());
  const LinkIndex tip = b.addLink("tip", l2, JointType::kFixed, translation(0.3, 0, 0));
  const Model model = b.finish();
  std::vector<Eigen::Isometry3d> X(model.kinematics.links.size());
  const double q1 = 0.3, q2 = -1.1;
  computeLinkPoses(model, Eigen::Vector2d(q1, q2), X);
  const Eigen::Vector3d expected(0.4 * std::cos(q1) + 0.3 * std::cos(q1 + q2),
                                 0.4 * std::sin(q1) + 0.3 * std::sin(q1 + q2), 0.5);
  EXPECT_LT((X[tip].translation() - expected).norm(), kTol);
  EXPECT_NEAR(std::atan2(X[tip].linear()(1, 0), X[tip].linear()(0, 0)), q1 + q2, kTol);
  EXPECT_LT((X[l2].translation() - Eigen::Vector3d(0.4 * std::cos(q1), 0.4 * std::sin(q1), 0.5)).norm(), kTol);
}

TEST(Kinematics, PrismaticAlongOffAxisThenRevoluteAboutTiltedAxis) {
  test::ModelBuilder b("mixed");
  const Eigen::Vector3d slide = Eigen::Vector3d(1, 1, 0).normalized();
  const LinkIndex carriage = b.addLink("carriage", 0, JointType::kPrismatic, translation(1, 2, 3), slide);
  Eigen::Isometry3d X_PJ = translation(0, 0, 0.2);
  X_PJ.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();  // J's z = P's -y
  const Eigen::Vector3d tilt = Eigen::Vector3d(0, 1, 1).normalized();
  const LinkIndex arm = b.addLink("arm", carriage, JointType::kRevolute, X_PJ, tilt);
  const Model model = b.finish();
  std::vector<Eigen::Isometry3d> X(model.kinematics.links.size());
  const double s = 0.25, theta = 0.7;
  computeLinkPoses(model, Eigen::Vector2d(s, theta), X);

  const Eigen::Vector3d p_carriage = Eigen::Vector3d(1, 2, 3) + s * slide;
  EXPECT_LT((X[carriage].translation() - p_carriage).norm(), kTol);
  EXPECT_LT((X[carriage].linear() - Eigen::Matrix3d::Identity()).norm(), kTol);
  // Rotation: R_x(90 deg) * R(tilt, theta), computed by Rodrigues' formula by hand.
  const Eigen::Matrix3d K = (Eigen::Matrix3d() << 0, -tilt.z(), tilt.y(), tilt.z(), 0, -tilt.x(), -tilt.y(), tilt.x(), 0).finished();
  const Eigen::Matrix3d R_tilt = Eigen::Matrix3d::Identity() + std::sin(theta) * K + (1 - std::cos(theta)) * K * K;
  const Eigen::Matrix3d R_x = (Eigen::Matrix3d() << 1, 0, 0, 0, 0, -1, 0, 1, 0).finished();
  EXPECT_LT((X[arm].linear() - R_x * R_tilt).norm(), kTol);
  EXPECT_LT((X[arm].translation() - (p_carriage + Eigen::Vector3d(0, 0, 0.2))).norm(), kTol);
  // A point on the arm: the tilted axis direction itself is invariant under the joint rotation.
  EXPECT_LT((X[arm].linear() * tilt - R_x * tilt).norm(), kTol);
}

TEST(Kinematics, BranchesDoNotInfluenceEachOther) {
  test::ModelBuilder b("branch");
  const LinkIndex base = b.addLink("base", 0, JointType::kRevolute, translation(0, 0, 1), Eigen::Vector3d::UnitZ());
  const LinkIndex left = b.addLink("left", base, JointType::kRevolute, translation(0, 0.2, 0), Eigen::Vector3d::UnitX());
  const LinkIndex right = b.addLink("right", base, JointType::kRevolute, translation(0, -0.2, 0), Eigen::Vector3d::UnitX());
  const Model model = b.finish();
  std::vector<Eigen::Isometry3d> X1(model.kinematics.links.size()), X2(X1.size());
  computeLinkPoses(model, Eigen::Vector3d(0.4, 0.1, 0.9), X1);
  computeLinkPoses(model, Eigen::Vector3d(0.4, 0.1, -2.0), X2);
  EXPECT_TRUE(X1[left].isApprox(X2[left], kTol));
  EXPECT_FALSE(X1[right].isApprox(X2[right], 1e-3));
  EXPECT_LT((X1[left].translation() - Eigen::Vector3d(-0.2 * std::sin(0.4), 0.2 * std::cos(0.4), 1)).norm(), kTol);
}

TEST(Kinematics, SetDynamicsConfigurationIsComputeLinkPosesThenSetConfigurationAndAllocatesNothing) {
  const Model model = loadModel(test::modelsDir() / "panda");
  const auto n = model.dof();
  const auto by_helper = makeDynamicsBackend("reference", model), by_hand = makeDynamicsBackend("reference", model);
  ASSERT_TRUE(by_helper->allocationFree());
  std::mt19937 rng(5);
  std::vector<Eigen::Isometry3d> X_helper(model.kinematics.links.size()), X_hand(X_helper.size());
  Eigen::MatrixXd M_helper(n, n), M_hand(n, n);
  for (int sample = 0; sample < 3; ++sample) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    std::int64_t allocations = 0;
    {
      test::AllocationCounter counter;
      setDynamicsConfiguration(model, q, X_helper, *by_helper);
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << "sample " << sample;
    computeLinkPoses(model, q, X_hand);
    by_hand->setConfiguration(q, X_hand);
    // The same operations in the same order: equal to the last bit.
    for (std::size_t k = 0; k < X_hand.size(); ++k)
      EXPECT_EQ(X_helper[k].matrix(), X_hand[k].matrix()) << "sample " << sample << ", link " << k;
    by_helper->massMatrix(M_helper);
    by_hand->massMatrix(M_hand);
    EXPECT_EQ(M_helper, M_hand) << "sample " << sample;
  }
}

}  // namespace
}  // namespace sca
