#pragma once
// Hand-built trees shared by the dynamics test suites (dynamics_*_test.cpp): chains, branches,
// revolute + prismatic joints about off-axis directions, fixed joints carrying mass, massless
// intermediate links. Every model is seeded, so a failure names a reproducible case.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sca/kinematics.hpp"
#include "sca/model.hpp"
#include "support/test_support.hpp"

namespace sca::test {

inline Eigen::Vector3d randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

inline Eigen::Isometry3d randomPose(std::mt19937& rng, double reach = 0.3) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI * u(rng), randomUnit(rng)).toRotationMatrix();
  X.translation() = reach * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

struct NamedModel {
  std::string name;
  Model model;
};

/// Serial chain of `n` joints: revolute about random axes, every `prismatic_every`-th prismatic.
inline Model randomChain(std::uint32_t seed, int n, int prismatic_every = 0) {
  std::mt19937 rng(seed);
  ModelBuilder b("chain" + std::to_string(seed));
  LinkIndex parent = 0;
  for (int i = 0; i < n; ++i) {
    const bool prismatic = prismatic_every > 0 && i % prismatic_every == prismatic_every - 1;
    std::string name = "l";  // not "l" + to_string(i): GCC 12's false -Wrestrict (PR 105329)
    name += std::to_string(i);
    parent = b.addLink(name, parent, prismatic ? JointType::kPrismatic : JointType::kRevolute,
                       randomPose(rng), randomUnit(rng), randomInertia(rng));
  }
  return b.finish();
}

/// A torso with two arms and a head: branches, fixed joints with masses (a "hand" welded to
/// each wrist, a sensor welded mid-arm), a massless link between two joints, and a prismatic lift.
inline Model randomHumanoidTree(std::uint32_t seed) {
  std::mt19937 rng(seed);
  ModelBuilder b("tree" + std::to_string(seed));
  const LinkIndex lift = b.addLink("lift", 0, JointType::kPrismatic, randomPose(rng), randomUnit(rng), randomInertia(rng));
  const LinkIndex torso1 = b.addLink("torso1", lift, JointType::kRevolute, randomPose(rng), Eigen::Vector3d::UnitZ(), randomInertia(rng));
  const LinkIndex torso2 = b.addLink("torso2", torso1, JointType::kRevolute, randomPose(rng), randomUnit(rng), Inertia{});  // massless
  const LinkIndex chest = b.addLink("chest", torso2, JointType::kRevolute, randomPose(rng), randomUnit(rng), randomInertia(rng));
  for (const std::string side : {"left", "right"}) {
    LinkIndex parent = chest;
    for (int i = 0; i < 5; ++i) {
      parent = b.addLink(side + "_arm" + std::to_string(i), parent, JointType::kRevolute, randomPose(rng),
                         randomUnit(rng), randomInertia(rng));
      if (i == 2) b.addLink(side + "_sensor", parent, JointType::kFixed, randomPose(rng), Eigen::Vector3d::UnitZ(), randomInertia(rng));
    }
    const LinkIndex hand = b.addLink(side + "_hand", parent, JointType::kFixed, randomPose(rng), Eigen::Vector3d::UnitZ(), randomInertia(rng));
    b.addLink(side + "_finger", hand, JointType::kPrismatic, randomPose(rng), randomUnit(rng), randomInertia(rng));
  }
  const LinkIndex neck = b.addLink("neck", chest, JointType::kRevolute, randomPose(rng), randomUnit(rng), randomInertia(rng));
  b.addLink("head", neck, JointType::kRevolute, randomPose(rng), randomUnit(rng), randomInertia(rng));
  return b.finish();
}

/// A massive link welded to the root (fixed joint first) and a chain hanging from it.
inline Model fixedFirstTree(std::uint32_t seed) {
  std::mt19937 rng(seed);
  ModelBuilder b("fixed_first" + std::to_string(seed));
  const LinkIndex base = b.addLink("base", 0, JointType::kFixed, randomPose(rng), Eigen::Vector3d::UnitZ(), randomInertia(rng));
  const LinkIndex a = b.addLink("a", base, JointType::kRevolute, randomPose(rng), randomUnit(rng), randomInertia(rng));
  const LinkIndex w = b.addLink("welded", a, JointType::kFixed, randomPose(rng), Eigen::Vector3d::UnitZ(), randomInertia(rng));
  const LinkIndex c = b.addLink("c", w, JointType::kPrismatic, randomPose(rng), randomUnit(rng), randomInertia(rng));
  b.addLink("d", a, JointType::kRevolute, randomPose(rng), randomUnit(rng), randomInertia(rng));  // branch at a
  b.addLink("e", c, JointType::kRevolute, randomPose(rng), randomUnit(rng), randomInertia(rng));
  return b.finish();
}

inline std::vector<NamedModel> handBuiltModels() {
  std::vector<NamedModel> out;
  out.push_back({"chain7_revolute", randomChain(1, 7)});
  out.push_back({"chain12_mixed", randomChain(2, 12, 3)});
  out.push_back({"humanoid_tree", randomHumanoidTree(3)});
  out.push_back({"humanoid_tree_b", randomHumanoidTree(4)});
  out.push_back({"fixed_first", fixedFirstTree(5)});
  return out;
}

/// Potential energy V(q) = -sum_k m_k g_W . p_com,k (the g of dynamics.hpp is dV/dq).
inline double potentialEnergy(const Model& model, const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> X(model.kinematics.links.size());
  computeLinkPoses(model, q, X);
  double V = 0.0;
  for (std::size_t k = 0; k < X.size(); ++k) {
    const Inertia& I = model.kinematics.links[k].inertia;
    V -= I.mass * model.params.gravity_W.dot(X[k] * I.p_L_com);
  }
  return V;
}

/// Relative error max|A - B| / max(max|B|, floor), the element-wise max norm.
inline double relativeError(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double floor = 1e-12) {
  return (A - B).cwiseAbs().maxCoeff() / std::max(B.cwiseAbs().maxCoeff(), floor);
}

}  // namespace sca::test
