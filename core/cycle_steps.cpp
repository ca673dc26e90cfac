// The shared steps of one control cycle. See cycle_steps.hpp.
#include "core/cycle_steps.hpp"

#include "sca/kinematics.hpp"

namespace sca::core {

void computeClosestPairs(const Model& model, const VectorView& q, DistanceBackend& distance,
                         std::span<Eigen::Isometry3d> X_WL, std::span<PairDistance> all, std::size_t n_p,
                         CycleOutput& out) {
  computeLinkPoses(model, q, X_WL);       // (2)
  distance.computeDistances(X_WL, all);  // (3)-(5)
  out.n_pairs = selectClosestPairs(model, all, X_WL, n_p, std::span<ContactPair>(out.contacts.data(), n_p));
}

bool computeMassAndGravity(DynamicsBackend& dynamics, const VectorView& q, std::span<const Eigen::Isometry3d> X_WL,
                           Eigen::MatrixXd& M, Eigen::VectorXd& g, CycleFrame& frame) {
  dynamics.setConfiguration(q, X_WL);
  dynamics.massMatrix(M);  // (18)
  dynamics.gravityTorques(g);  // (10)
  frame.rememberGravity(g);
  return M.allFinite() && g.allFinite();
}

}  // namespace sca::core
