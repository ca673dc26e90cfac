#pragma once
// Internal to the Simbody backend: a SimTK::MultibodySystem behind a C++17 interface that sees
// only Eigen, so that Simbody's headers (C++17 only, no NDEBUG) stay in simtk_system.cpp and sca's
// C++20 headers stay in simbody_dynamics.cpp. See CMakeLists.txt beside this file.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sca::simtk {

/// One link of the tree in depth-first order, with the joint that carries it (link 0: the root,
/// fixed to Ground; its joint fields are ignored).
struct BodySpec {
  enum class Joint { kFixed, kRevolute, kPrismatic };
  Joint joint = Joint::kFixed;
  int parent = -1;                                        // parent link index (< own index)
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();      // unit axis in J
  int q_index = -1;                                       // sca dof, -1 for fixed
  double mass = 0.0;                                      // [kg]
  Eigen::Vector3d p_L_com = Eigen::Vector3d::Zero();      // COM in the link frame
  Eigen::Matrix3d I_com_L = Eigen::Matrix3d::Zero();      // about the COM, link axes
};

class System {
 public:
  /// @throws std::invalid_argument when Simbody's mobilities do not map one to one onto dofs.
  System(const std::vector<BodySpec>& bodies, const Eigen::Vector3d& gravity_W, int dof);
  ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  // All in sca's q order; sizes as in sca::DynamicsBackend.
  void setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q);
  void massMatrix(Eigen::Ref<Eigen::MatrixXd> M);
  void gravityTorques(Eigen::Ref<Eigen::VectorXd> g);
  void stationJacobian(int link, const Eigen::Vector3d& p_L, Eigen::Ref<Eigen::Matrix3Xd> J_W);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sca::simtk
