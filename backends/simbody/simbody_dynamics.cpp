// The "simbody" DynamicsBackend: sca::Model -> simtk::System (simtk_system.cpp), which holds the
// Simbody 3.7 MultibodySystem. This file sees no Simbody header (see CMakeLists.txt here).
//
// Simbody allocates inside calcM, calcResidualForceIgnoringConstraints and calcStationJacobian
// (SimTK::Matrix / Vector temporaries): allocationFree() is false. Use this backend as a
// cross-check and a speed baseline, not inside the real-time cycle.
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "backends/simbody/simtk_system.hpp"
#include "sca/dynamics.hpp"
#include "src/registry.hpp"

namespace sca {
namespace {

std::vector<simtk::BodySpec> bodySpecs(const Model& model) {
  const Kinematics& k = model.kinematics;
  std::vector<simtk::BodySpec> bodies(k.links.size());
  for (std::size_t l = 0; l < k.links.size(); ++l) {
    const Inertia& I = k.links[l].inertia;
    bodies[l].mass = I.mass;
    bodies[l].p_L_com = I.p_L_com;
    bodies[l].I_com_L = I.I_com_L;
  }
  for (const Joint& joint : k.joints) {
    simtk::BodySpec& b = bodies[joint.child_link];
    switch (joint.type) {
      case JointType::kFixed: b.joint = simtk::BodySpec::Joint::kFixed; break;
      case JointType::kRevolute: b.joint = simtk::BodySpec::Joint::kRevolute; break;
      case JointType::kPrismatic: b.joint = simtk::BodySpec::Joint::kPrismatic; break;
    }
    b.parent = joint.parent_link;
    b.X_PJ = joint.X_PJ;
    b.axis_J = joint.axis_J;
    b.q_index = joint.q_index;
  }
  return bodies;
}

class SimbodyDynamics final : public DynamicsBackend {
 public:
  explicit SimbodyDynamics(const Model& model) : system_(bodySpecs(model), model.params.gravity_W, model.dof()) {}

  std::string_view name() const override { return "simbody"; }
  bool allocationFree() const override { return false; }
  /// Simbody realizes its own kinematics from q: the caller's poses are not used.
  void setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q, std::span<const Eigen::Isometry3d>) override {
    system_.setConfiguration(q);
  }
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
