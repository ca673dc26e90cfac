#pragma once
/// @file
/// Rigid-body dynamics quantities the torque half needs: mass matrix M(q) (18), gravity torques
/// g(q) (10), (32), and Jacobians of points fixed on links (19), (20).

#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sca/backend_info.hpp"
#include "sca/model.hpp"

namespace sca {

class DynamicsBackend {
 public:
  virtual ~DynamicsBackend() = default;
  virtual std::string_view name() const = 0;
  virtual bool allocationFree() const = 0;
  /// Set the configuration every following query refers to, with the link poses the caller's
  /// forward kinematics computed for it, so that a cycle runs forward kinematics once (2):
  /// X_WL = computeLinkPoses(model, q) (sca/kinematics.hpp; setDynamicsConfiguration there does
  /// both). A backend that keeps its own kinematics (Simbody) uses q only.
  /// @pre q.size() == dof, X_WL.size() == links and X_WL are the poses at q.
  virtual void setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q,
                                std::span<const Eigen::Isometry3d> X_WL) = 0;
  /// Joint-space mass matrix M(q) (18). @pre M is dof x dof.
  virtual void massMatrix(Eigen::Ref<Eigen::MatrixXd> M) = 0;
  /// Gravity torques g(q): the joint torques that hold the robot still against gravity, the
  /// term added in (10) and (32). @pre g.size() == dof.
  virtual void gravityTorques(Eigen::Ref<Eigen::VectorXd> g) = 0;
  /// Jacobian J_x (19) of the point p_L fixed on `link`, world-frame rows: p_W_dot = J_W q_dot.
  /// @pre J_W is 3 x dof.
  virtual void pointJacobian(LinkIndex link, const Eigen::Vector3d& p_L,
                             Eigen::Ref<Eigen::Matrix3Xd> J_W) = 0;
};

/// Create a dynamics backend for `model` by name ("reference", "simbody", ...).
/// @throws std::invalid_argument for an unknown name.
std::unique_ptr<DynamicsBackend> makeDynamicsBackend(std::string_view name, const Model& model);
std::vector<BackendInfo> dynamicsBackends();

}  // namespace sca
