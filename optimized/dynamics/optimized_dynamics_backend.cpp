// Dynamics backend "optimized": TreeDynamics behind sca::DynamicsBackend (forward kinematics by
// the shared computeLinkPoses, then the one-pass CRBA + L^T L + g).
#include <memory>

#include "optimized/dynamics/tree_dynamics.hpp"
#include "sca/dynamics.hpp"
#include "sca/kinematics.hpp"
#include "src/registry.hpp"

namespace sca::optimized {
namespace {

class OptimizedDynamicsBackend final : public DynamicsBackend {
 public:
  explicit OptimizedDynamicsBackend(const Model& model)
      : model_(model), tree_(model_), X_WL_(model_.kinematics.links.size(), Eigen::Isometry3d::Identity()) {
    setConfiguration(Eigen::VectorXd::Zero(model_.dof()));
  }
  std::string_view name() const override { return "optimized"; }
  bool allocationFree() const override { return true; }
  void setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q) override {
    computeLinkPoses(model_, q, X_WL_);
    tree_.update(X_WL_);  // a failed factorization leaves M and g as computed: the caller checks
  }
  void massMatrix(Eigen::Ref<Eigen::MatrixXd> M) override { tree_.massMatrix(M); }
  void gravityTorques(Eigen::Ref<Eigen::VectorXd> g) override { g = tree_.gravity(); }
  void pointJacobian(LinkIndex link, const Eigen::Vector3d& p_L, Eigen::Ref<Eigen::Matrix3Xd> J_W) override {
    tree_.pointJacobian(link, X_WL_[link] * p_L, J_W);
  }

 private:
  Model model_;
  TreeDynamics tree_;
  std::vector<Eigen::Isometry3d> X_WL_;
};

const detail::DynamicsRegistry::Registrar kReg{
    "optimized",
    "fixed-joint bodies merged; CRBA, tree-sparse M = L^T L and g in one pass over the dofs (world "
    "coordinates); support-path Jacobians; allocation-free",
    [](const Model& m) -> std::unique_ptr<DynamicsBackend> { return std::make_unique<OptimizedDynamicsBackend>(m); }};

}  // namespace
}  // namespace sca::optimized
