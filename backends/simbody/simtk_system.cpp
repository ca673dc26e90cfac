// The Simbody 3.7 side of the "simbody" dynamics backend: a SimTK::MultibodySystem built from
// sca's tree, queried for M(q) (18), g(q) (10), (32) and station Jacobians (19).
//
// Compiled as C++17 without NDEBUG (simtk_headers.hpp checks it; CMakeLists.txt beside this file).
//
// Mapping sca -> Simbody:
//  - link k -> one MobilizedBody whose body frame B is the link frame L; mass properties are
//    taken about B's origin in B (Simbody's convention), shifted from the COM by the parallel-
//    axis theorem (Inertia::shiftFromMassCenter);
//  - revolute joint -> MobilizedBody::Pin (rotation about the mobilizer's z): inboard frame
//    X_PF = X_PJ * R_JF and outboard frame X_BM = R_JF, with R_JF a rotation taking z to axis_J.
//    Then X_PB(q) = X_PJ R_JF Rz(q) R_JF^T = X_PJ R(axis_J, q), sca's joint motion;
//  - prismatic joint -> MobilizedBody::Slider (translation along the mobilizer's x), R_JF taking
//    x to axis_J;
//  - fixed joint -> MobilizedBody::Weld at X_PJ;
//  - gravity -> Force::UniformGravity(gravity_W).
// sca's q order is mapped to Simbody's QIndex / UIndex per mobilized body after realizeModel,
// explicitly (never assumed from creation order).
#include "backends/simbody/simtk_system.hpp"

#include <stdexcept>

#include "backends/simbody/simtk_headers.hpp"
#include "backends/simbody/simtk_tree.hpp"

namespace sca::simtk {
namespace {

SimTK::Vec3 toSimTK(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

SimTK::Mat33 toSimTK(const Eigen::Matrix3d& m) {
  SimTK::Mat33 out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = m(r, c);
  return out;
}

SimTK::Transform toSimTK(const Eigen::Isometry3d& X) {
  // Model rotations are orthonormal to round-off (finalizeModel checks): "trust me" constructor.
  return SimTK::Transform(SimTK::Rotation(toSimTK(Eigen::Matrix3d(X.linear())), true),
                          toSimTK(Eigen::Vector3d(X.translation())));
}

/// Mass properties about the body (link) origin, in the body frame, from the COM form.
SimTK::MassProperties massProperties(const BodySpec& b) {
  if (b.mass == 0.0) return SimTK::MassProperties(0.0, SimTK::Vec3(0), SimTK::Inertia(0));
  const SimTK::Inertia I_com(toSimTK(Eigen::Matrix3d(0.5 * (b.I_com_L + b.I_com_L.transpose()))));
  const SimTK::Vec3 com = toSimTK(b.p_L_com);
  return SimTK::MassProperties(b.mass, com, I_com.shiftFromMassCenter(com, b.mass));
}

}  // namespace

struct System::Impl {
  int dof = 0;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::State state;
  std::vector<SimTK::MobilizedBodyIndex> body_of_link;
  std::vector<SimTK::QIndex> q_of_dof;
  std::vector<SimTK::UIndex> u_of_dof;
  SimTK::Vector zero_udot, residual;
  SimTK::Matrix M, JS;
};

Tree addTree(SimTK::SimbodyMatterSubsystem& matter, const std::vector<BodySpec>& bodies, int dof) {
  // The root link is Ground; its inertia never moves and does not enter M or g.
  Tree tree;
  tree.body_of_link.assign(bodies.size(), SimTK::GroundIndex);
  tree.mobod_of_dof.resize(dof);
  std::vector<SimTK::MobilizedBody> mobod_of_link(bodies.size());
  mobod_of_link[0] = matter.updGround();
  for (std::size_t k = 1; k < bodies.size(); ++k) {
    const BodySpec& b = bodies[k];
    SimTK::MobilizedBody& parent = mobod_of_link[b.parent];
    const SimTK::Body::Rigid body(massProperties(b));
    const SimTK::Transform X_PJ = toSimTK(b.X_PJ);
    switch (b.joint) {
      case BodySpec::Joint::kRevolute: {
        const SimTK::Rotation R_JF(SimTK::UnitVec3(toSimTK(b.axis_J)), SimTK::ZAxis);  // F's z = axis
        mobod_of_link[k] = SimTK::MobilizedBody::Pin(parent, X_PJ * SimTK::Transform(R_JF), body, SimTK::Transform(R_JF));
        break;
      }
      case BodySpec::Joint::kPrismatic: {
        const SimTK::Rotation R_JF(SimTK::UnitVec3(toSimTK(b.axis_J)), SimTK::XAxis);  // F's x = axis
        mobod_of_link[k] = SimTK::MobilizedBody::Slider(parent, X_PJ * SimTK::Transform(R_JF), body, SimTK::Transform(R_JF));
        break;
      }
      case BodySpec::Joint::kFixed:
        mobod_of_link[k] = SimTK::MobilizedBody::Weld(parent, X_PJ, body, SimTK::Transform());
        break;
    }
    tree.body_of_link[k] = mobod_of_link[k].getMobilizedBodyIndex();
    if (b.q_index >= 0) tree.mobod_of_dof.at(b.q_index) = mobod_of_link[k];
  }
  return tree;
}

void mapDofs(const SimTK::State& state, const Tree& tree, int dof, std::vector<SimTK::QIndex>& q_of_dof,
             std::vector<SimTK::UIndex>& u_of_dof) {
  if (state.getNU() != dof || state.getNQ() != dof)
    throw std::invalid_argument("simbody backend: the model maps to " + std::to_string(state.getNU()) +
                                " mobilities, expected " + std::to_string(dof));
  q_of_dof.resize(dof);
  u_of_dof.resize(dof);
  for (int i = 0; i < dof; ++i) {
    const SimTK::MobilizedBody& m = tree.mobod_of_dof[i];
    if (m.getNumQ(state) != 1 || m.getNumU(state) != 1)
      throw std::invalid_argument("simbody backend: dof " + std::to_string(i) + " has no single q and u");
    q_of_dof[i] = m.getFirstQIndex(state);
    u_of_dof[i] = m.getFirstUIndex(state);
  }
}

System::System(const std::vector<BodySpec>& bodies, const Eigen::Vector3d& gravity_W, int dof)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.dof = dof;
  SimTK::Force::UniformGravity(s.forces, s.matter, toSimTK(gravity_W));
  const Tree tree = addTree(s.matter, bodies, dof);
  s.body_of_link = tree.body_of_link;

  s.system.realizeTopology();
  s.state = s.system.getDefaultState();
  s.system.realizeModel(s.state);
  mapDofs(s.state, tree, dof, s.q_of_dof, s.u_of_dof);
  s.state.updU() = 0.0;  // g(q) is evaluated at rest
  s.zero_udot.resize(dof);
  s.zero_udot = 0.0;
  s.residual.resize(dof);
  s.M.resize(dof, dof);
  s.system.realize(s.state, SimTK::Stage::Position);
}

System::~System() = default;

void System::setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q) {
  Impl& s = *impl_;
  SimTK::Vector& q_sb = s.state.updQ();
  for (int i = 0; i < s.dof; ++i) q_sb[s.q_of_dof[i]] = q[i];
  s.system.realize(s.state, SimTK::Stage::Position);
}

void System::massMatrix(Eigen::Ref<Eigen::MatrixXd> M) {
  Impl& s = *impl_;
  s.matter.calcM(s.state, s.M);  // (18)
  for (int j = 0; j < s.dof; ++j)
    for (int i = 0; i < s.dof; ++i) M(i, j) = s.M(s.u_of_dof[i], s.u_of_dof[j]);
}

void System::gravityTorques(Eigen::Ref<Eigen::VectorXd> g) {
  // With u = 0 and udot = 0 the residual M udot + C(q, u) - f_applied is minus the applied
  // (gravity) generalized force: the torque that holds the robot still.  (10), (32)
  Impl& s = *impl_;
  s.system.realize(s.state, SimTK::Stage::Dynamics);
  s.matter.calcResidualForceIgnoringConstraints(
      s.state, s.system.getMobilityForces(s.state, SimTK::Stage::Dynamics),
      s.system.getRigidBodyForces(s.state, SimTK::Stage::Dynamics), s.zero_udot, s.residual);
  for (int i = 0; i < s.dof; ++i) g[i] = s.residual[s.u_of_dof[i]];
}

void System::stationJacobian(int link, const Eigen::Vector3d& p_L, Eigen::Ref<Eigen::Matrix3Xd> J_W) {
  Impl& s = *impl_;
  s.matter.calcStationJacobian(s.state, s.body_of_link[link], toSimTK(p_L), s.JS);  // (19): 3 x nu
  for (int i = 0; i < s.dof; ++i)
    for (int r = 0; r < 3; ++r) J_W(r, i) = s.JS(r, s.u_of_dof[i]);
}

}  // namespace sca::simtk
