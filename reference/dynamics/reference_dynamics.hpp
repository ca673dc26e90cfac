#pragma once
/// @file
/// Reference rigid-body dynamics of a fixed-base tree (internal header: the public interface is
/// sca::DynamicsBackend, registered as "reference"). Tests and tools may include this header to
/// reach the extra inverse-dynamics entry point.
///
/// Algorithms from R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008:
///  - spatial (Plücker) motion and force vectors, cross products, rigid-body inertia: Ch. 2;
///  - joint motion subspaces and the parent array λ(i): Ch. 4;
///  - recursive Newton-Euler algorithm (RNEA), gravity as a fictitious base acceleration: §5.3;
///  - composite-rigid-body algorithm (CRBA) for the joint-space inertia matrix H = M: §6.1-6.2;
///  - the choice of absolute (world) coordinates for all spatial quantities: Ch. 10.
///
/// All spatial quantities are expressed in world coordinates W at the world origin O (Ch. 10,
/// "absolute coordinates"). Then the motion subspace S_i of every joint, every body velocity and
/// every composite inertia lives in one frame and the CRBA needs no coordinate transforms on the
/// way to the root: H_ij = S_j^T (I^c_i S_i) for j on the support path of i. A composite inertia
/// about O is the plain sum of its bodies' inertias about O.
///
/// Fixed joints carry no degree of freedom but their child's inertia composites through them.
/// Every buffer is sized in the constructor; no query allocates.

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sca/dynamics.hpp"
#include "sca/model.hpp"

namespace sca::reference {

/// A spatial motion vector m = [omega; v_O] in Plücker coordinates at O (Featherstone Ch. 2):
/// angular velocity omega and velocity v_O of the body-fixed point at the world origin.
struct Motion {
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();
};

/// A spatial force vector f = [n_O; f] (Featherstone Ch. 2): moment about O and force.
struct Force {
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
};

/// Rigid-body inertia about the world origin O (Featherstone Ch. 2):
///   I_O = [ Ibar_O  h^ ; h^T  m 1 ],  h = m c (first moment), Ibar_O rotational inertia about O.
/// Stored as its 10 independent numbers; adding two of them composites two bodies (§6.2).
struct SpatialInertia {
  double mass = 0.0;                                   ///< m [kg]
  Eigen::Vector3d h = Eigen::Vector3d::Zero();         ///< m c [kg m]
  Eigen::Matrix3d I_O = Eigen::Matrix3d::Zero();       ///< rotational inertia about O [kg m^2]

  SpatialInertia& operator+=(const SpatialInertia& other) {
    mass += other.mass;
    h += other.h;
    I_O += other.I_O;
    return *this;
  }
  /// f = I m: momentum of a body moving with m (or the force it needs for acceleration m).
  Force operator*(const Motion& m) const {
    return {I_O * m.angular + h.cross(m.linear), mass * m.linear + m.angular.cross(h)};
  }
};

/// Power pairing S^T f of a motion and a force vector (Featherstone Ch. 2, scalar product).
inline double dot(const Motion& m, const Force& f) {
  return m.angular.dot(f.moment) + m.linear.dot(f.force);
}

class ReferenceDynamics final : public DynamicsBackend {
 public:
  explicit ReferenceDynamics(const Model& model);

  std::string_view name() const override { return "reference"; }
  bool allocationFree() const override { return true; }
  void setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q,
                        std::span<const Eigen::Isometry3d> X_WL) override;
  void massMatrix(Eigen::Ref<Eigen::MatrixXd> M) override;
  void gravityTorques(Eigen::Ref<Eigen::VectorXd> g) override;
  void pointJacobian(LinkIndex link, const Eigen::Vector3d& p_L,
                     Eigen::Ref<Eigen::Matrix3Xd> J_W) override;

  /// Inverse dynamics by the RNEA (Featherstone §5.3, Table 5.1) at the configuration of the
  /// last setConfiguration: tau = M(q) qdd + C(q, qd) qd + g(q). Allocation-free.
  void inverseDynamics(const Eigen::Ref<const Eigen::VectorXd>& qd,
                       const Eigen::Ref<const Eigen::VectorXd>& qdd, Eigen::Ref<Eigen::VectorXd> tau);

 private:
  Kinematics kinematics_;  // a copy: the backend does not require the Model to outlive it
  Eigen::Vector3d gravity_W_;

  // Per link k (index 0 = root, fixed to the world).
  std::vector<Eigen::Isometry3d> X_WL_;    // pose of link k in W
  std::vector<SpatialInertia> I_body_;     // link k's own inertia about O, in W
  std::vector<SpatialInertia> I_comp_;     // composite inertia I^c_k of the subtree at k (§6.2)
  std::vector<Motion> v_, a_;              // RNEA body velocities and accelerations
  std::vector<Force> f_;                   // RNEA body forces, then subtree forces

  // Per degree of freedom i (q order).
  std::vector<LinkIndex> link_of_dof_;     // the child link of dof i's joint
  std::vector<std::int32_t> lambda_;       // parent dof λ(i) on the support path; -1 at the root
  std::vector<Motion> S_;                  // motion subspace S_i in W (Ch. 4)

  // Per link: the nearest movable joint at or above it (its dof), -1 when welded to the root.
  std::vector<std::int32_t> dof_above_link_;
};

}  // namespace sca::reference
