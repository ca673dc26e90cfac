// The reference control cycle, Pipeline "reference". See reference_pipeline.hpp.
#include "reference/controller/reference_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "reference/controller/avoidance.hpp"
#include "sca/kinematics.hpp"
#include "src/registry.hpp"

namespace sca::reference {
namespace {
/// Inverse reflected mass J M^-1 J^T below which a contact point counts as immovable [1/kg].
constexpr double kImmovableInverseMass = 1e-12;
}  // namespace

ReferencePipeline::ReferencePipeline(const Model& model, const PipelineOptions& options)
    : model_(model), frame_(model) {
  // Empty backend names mean this implementation's defaults (pipeline.hpp, resolveOptions).
  PipelineOptions resolved = options;
  resolved.implementation = "reference";
  resolved = resolveOptions(resolved);
  distance_ = makeDistanceBackend(resolved.distance_backend, model_);
  dynamics_ = makeDynamicsBackend(resolved.dynamics_backend, model_);
  n_p_ = frame_.pairCapacity();
  const Eigen::Index n = model_.dof();
  X_WL_.assign(model_.kinematics.links.size(), Eigen::Isometry3d::Identity());
  all_pairs_.assign(model_.checked_pairs.size(), PairDistance{});
  M_ = Eigen::MatrixXd::Zero(n, n);
  // Sizes the factor's storage. (Not LLT(n): its copy would read the uninitialised info flag.)
  llt_.compute(Eigen::MatrixXd::Identity(n, n));
  g_ = Eigen::VectorXd::Zero(n);
  J_x_a_ = Eigen::Matrix3Xd::Zero(3, n);
  J_x_b_ = Eigen::Matrix3Xd::Zero(3, n);
  J_a_ = J_b_ = Linv_J_a_ = Linv_J_b_ = tau_coll_ = Eigen::VectorXd::Zero(n);
}

CycleOutput ReferencePipeline::makeOutput() const { return frame_.makeOutput(); }

void ReferencePipeline::reset() { frame_.reset(); }

CycleMode ReferencePipeline::step(const CycleInput& in, CycleOutput& out) {
  const AvoidanceParameters& p = model_.params;
  // ---- validate inputs (sizes, then finiteness): CycleFrame, shared by every pipeline.
  if (!frame_.beginCycle(in, out)) return out.mode;

  // ---- steps 1-5: link poses (2), distances (3)-(5), the n_p closest pairs (6)-(9).
  computeLinkPoses(model_, in.q, X_WL_);
  distance_->computeDistances(X_WL_, all_pairs_);
  const std::size_t n_pairs = selectClosestPairs(model_, all_pairs_, X_WL_, n_p_,
                                                 std::span<ContactPair>(out.contacts.data(), n_p_));
  out.n_pairs = n_pairs;

  // ---- step 7: dynamics at q; M = L L^T for every M^-1 product below.
  dynamics_->setConfiguration(in.q);
  dynamics_->massMatrix(M_);
  dynamics_->gravityTorques(g_);
  frame_.rememberGravity(g_);
  if (!M_.allFinite() || !g_.allFinite()) return frame_.engageBrakes(StopReason::kNumericalFailure, out);
  llt_.compute(M_);
  if (llt_.info() != Eigen::Success) return frame_.engageBrakes(StopReason::kNumericalFailure, out);

  // ---- steps 6, 8, 9, 12 per pair.
  StopReason stop = StopReason::kNone;
  bool any_max_force = false;
  tau_coll_.setZero();
  for (std::size_t k = 0; k < n_pairs; ++k) {
    const ContactPair& c = out.contacts[k];
    PairReport& r = out.pairs[k];
    r = PairReport{};
    r.volume_a = c.volume_a;
    r.volume_b = c.volume_b;
    const double d = c.world.distance;
    const Eigen::Vector3d& e = c.world.e_W;  // (21), from x_i to x_j
    r.distance = d;
    if (!std::isfinite(d) || !e.allFinite()) {
      stop = StopReason::kNumericalFailure;
      continue;
    }
    const FieldParameters field{p.d_start, std::min(model_.volumes[c.volume_a].F_max,
                                                    model_.volumes[c.volume_b].F_max)};

    // (19), (23): J_i = e^T J_x,i at x_i^i on link a, J_j = e^T J_x,j at x_j^j on link b.
    dynamics_->pointJacobian(c.link_a, c.p_La_a, J_x_a_);
    dynamics_->pointJacobian(c.link_b, c.p_Lb_b, J_x_b_);
    J_a_.noalias() = J_x_a_.transpose() * e;
    J_b_.noalias() = J_x_b_.transpose() * e;
    const double d_dot_a = J_a_.dot(in.qd);  // (23)
    const double d_dot_b = J_b_.dot(in.qd);
    r.d_dot_a = d_dot_a;
    r.d_dot_b = d_dot_b;

    // (25): inverse reflected masses J M^-1 J^T through the Cholesky factor, never an explicit
    // inverse: with M = L L^T and y = L^-1 J^T (one triangular solve), J M^-1 J^T = y^T y and the
    // coupling J_i M^-1 J_j^T = y_i^T y_j. A point on a link without DoF (J = 0) gives 0:
    // M_d = infinity, immovable.
    Linv_J_a_ = J_a_;
    llt_.matrixL().solveInPlace(Linv_J_a_);
    Linv_J_b_ = J_b_;
    llt_.matrixL().solveInPlace(Linv_J_b_);
    // Below kImmovableInverseMass (M_d > 1e12 kg: a contact point on, or within round-off of, the
    // axis of the only joints that move it) the point counts as immovable, so that round-off in
    // J does not show up as absurd masses; the torque such a point receives is ~|J| and vanishes.
    const auto immovableIfTiny = [](double inv_m) { return inv_m > kImmovableInverseMass ? inv_m : 0.0; };
    const double inv_m_a = immovableIfTiny(Linv_J_a_.squaredNorm());
    const double inv_m_b = immovableIfTiny(Linv_J_b_.squaredNorm());
    // Reported M_d = 0 stands for "immovable" (M_d = infinity; no non-finite output).
    r.reflected_mass_a = inv_m_a > 0.0 ? 1.0 / inv_m_a : 0.0;
    r.reflected_mass_b = inv_m_b > 0.0 ? 1.0 / inv_m_b : 0.0;
    // (17) drops J_i M^-1 J_j^T; the coupled variant keeps it (DESIGN.md).
    const double inv_m_ab =
        p.coupled_reflected_mass && inv_m_a > 0.0 && inv_m_b > 0.0 ? Linv_J_a_.dot(Linv_J_b_) : 0.0;
    // m_rel > 1e12 kg: the relative mode cannot move (d independent of q up to round-off, e.g.
    // two points rigidly connected along e); treated as immovable, no damping (its joint-space
    // damping c (J_j - J_i)^T (J_j - J_i) would be ~|J_j - J_i| -> 0 anyway).
    double m_rel = relativeModeMass(inv_m_a, inv_m_b, inv_m_ab);
    if (m_rel * kImmovableInverseMass > 1.0) m_rel = std::numeric_limits<double>::infinity();

    // (33)-(36) and the overshoot model, then the reconstructed (37).
    r.e_pair = pairKineticEnergy(d_dot_a, d_dot_b, inv_m_a, inv_m_b);
    r.d_ke = kineticEnergyDistance(r.e_pair, field);
    r.d_os = overshootDistance(d_dot_a, d_dot_b, p.d_os);
    // params.emergency_logic = false (simulation comparisons only): fields (15) alone.
    r.action = p.emergency_logic
                   ? emergencyAction(d, isApproaching(d_dot_a, d_dot_b), r.d_ke, r.d_os, p.d_geom, p.d_start)
                   : (d > p.d_start ? PairAction::kOutside : PairAction::kField);
    if (r.action == PairAction::kBrakeGeometric && stop == StopReason::kNone)
      stop = StopReason::kGeometricDistance;
    if (r.action == PairAction::kBrakeOvershoot && stop == StopReason::kNone)
      stop = StopReason::kOvershootDistance;
    if (r.action == PairAction::kMaxForce) any_max_force = true;

    // (15) or F_max (37.3); damping (28) with the local stiffness (27) at the actual distance,
    // kept in the F_max case as well.
    r.force = r.action == PairAction::kMaxForce ? field.F_max : repulsiveForce(d, field);
    r.damping = relativeModeDamping(localStiffness(d, field), m_rel, p.zeta_2);
    // (29) with D* = c w w^T:
    //   [J_i; J_j]^T ([-F; F] - D* [d_dot_i; d_dot_j]) = (J_j - J_i)^T (F - c (d_dot_j - d_dot_i)).
    const double s = r.force - r.damping * (d_dot_b - d_dot_a);
    if (s != 0.0) tau_coll_.noalias() += s * (J_b_ - J_a_);
  }
  // ---- steps 10, 11 and the brake latch: admittance (31), tau_cmd (32) (CycleFrame).
  return frame_.finishCycle(in, M_, tau_coll_, g_, stop, any_max_force, out);
}

namespace {
const detail::PipelineRegistry::Registrar kReg{
    "reference",
    "clear, equation-cited cycle: fields (15), double-diagonalization damping (28) in closed form, "
    "admittance (31) by backward Euler, reconstructed emergency logic (37); allocation-free",
    [](const Model& m, const PipelineOptions& o) -> std::unique_ptr<Pipeline> {
      return std::make_unique<ReferencePipeline>(m, o);
    }};
}  // namespace

}  // namespace sca::reference
