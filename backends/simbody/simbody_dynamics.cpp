// The "simbody" DynamicsBackend: sca::Model -> simtk::System (simtk_system.cpp), which holds the
// Simbody 3.7 MultibodySystem. This file sees no Simbody header (see CMakeLists.txt here).
//
// Simbody allocates inside calcM, calcResidualForceIgnoringConstraints and calcStationJacobian
// (SimTK::Matrix / Vector temporaries): allocationFree() is false. Use this backend as a
// cross-check and a speed baseline, not inside the real-time cycle.
#include <memory>
#include <string_view>
#include <vector>

#include "backends/simbody/body_specs.hpp"
#include "backends/simbody/simtk_system.hpp"
#include "sca/dynamics.hpp"
#include "src/registry.hpp"

namespace sca {
namespace {

class SimbodyDynamics final : public DynamicsBackend {
 public:
  explicit SimbodyDynamics(const Model& model) : system_(simtk::bodySpecs(model), model.params.gravity_W, model.dof()) {}

  std::string_view name() const override { return "simbody"; }
  bool allocationFree() const override { return false; }
  void setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q) override { system_.setConfiguration(q); }
  void massMatrix(Eigen::Ref<Eigen::MatrixXd> M) override { system_.massMatrix(M); }
  void gravityTorques(Eigen::Ref<Eigen::VectorXd> g) override { system_.gravityTorques(g); }
  void pointJacobian(LinkIndex link, const Eigen::Vector3d& p_L, Eigen::Ref<Eigen::Matrix3Xd> J_W) override {
    system_.stationJacobian(link, p_L, J_W);
  }

 private:
  simtk::System system_;
};

const detail::DynamicsRegistry::Registrar kReg{
    "simbody",
    "Simbody 3.7 (SimbodyMatterSubsystem::calcM, calcResidualForceIgnoringConstraints, "
    "calcStationJacobian); allocates",
    [](const Model& m) -> std::unique_ptr<DynamicsBackend> { return std::make_unique<SimbodyDynamics>(m); }};

}  // namespace
}  // namespace sca
