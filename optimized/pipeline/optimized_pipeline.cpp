// The optimized control cycle, Pipeline "optimized". See optimized_pipeline.hpp.
#include "optimized/pipeline/optimized_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "optimized/pipeline/field_math.hpp"
#include "sca/kinematics.hpp"
#include "src/registry.hpp"

namespace sca::optimized {
namespace {
/// Inverse reflected mass J M^-1 J^T below which a contact point counts as immovable [1/kg]
/// (the reference pipeline's threshold: the same points are immovable in both).
constexpr double kImmovableInverseMass = 1e-12;
}  // namespace

OptimizedPipeline::OptimizedPipeline(const Model& model, const PipelineOptions& options) : model_(model), frame_(model) {
  // Empty backend names mean this implementation's defaults (pipeline.hpp, resolveOptions).
  PipelineOptions resolved = options;
  resolved.implementation = "optimized";
  resolved = resolveOptions(resolved);
  distance_ = makeDistanceBackend(resolved.distance_backend, model_);
  dynamics_ = makeDynamicsBackend(resolved.dynamics_backend, model_);
  n_p_ = frame_.pairCapacity();
  const Kinematics& kin = model_.kinematics;
  const Eigen::Index n = model_.dof();

  // Tree structure in dof terms: the nearest movable joint at or above each link, the parent dof
  // lambda(i), and each link's support path (bottom-up). Parents precede children (model.hpp).
  std::vector<std::int32_t> dof_above(kin.links.size(), -1);
  for (std::size_t l = 1; l < kin.links.size(); ++l) {
    const Joint& j = kin.joints[kin.links[l].parent_joint];
    dof_above[l] = j.q_index != kNoIndex ? j.q_index : dof_above[j.parent_link];
  }
  lambda_.assign(static_cast<std::size_t>(n), -1);
  for (Eigen::Index i = 0; i < n; ++i) lambda_[i] = dof_above[kin.joints[kin.joint_of_dof[i]].parent_link];
  path_offset_.assign(kin.links.size() + 1, 0);
  for (std::size_t l = 0; l < kin.links.size(); ++l) {
    path_offset_[l] = static_cast<std::int32_t>(path_.size());
    for (std::int32_t i = dof_above[l]; i != -1; i = lambda_[i]) path_.push_back(i);
  }
  path_offset_[kin.links.size()] = static_cast<std::int32_t>(path_.size());

  X_WL_.assign(kin.links.size(), Eigen::Isometry3d::Identity());
  all_pairs_.assign(model_.checked_pairs.size(), PairDistance{});
  M_ = L_ = Eigen::MatrixXd::Zero(n, n);
  g_ = Eigen::VectorXd::Zero(n);
  J_x_a_ = J_x_b_ = Eigen::Matrix3Xd::Zero(3, n);
  J_a_ = J_b_ = x_a_ = x_b_ = tau_coll_ = Eigen::VectorXd::Zero(n);
  stamp_.assign(static_cast<std::size_t>(n), 0);
}

CycleOutput OptimizedPipeline::makeOutput() const { return frame_.makeOutput(); }

void OptimizedPipeline::reset() { frame_.reset(); }

bool OptimizedPipeline::factorize() {
  // Featherstone RBDA Table 6.3 (LTL): for k = n-1 ... 0, L_kk = sqrt(H_kk), L_ki = H_ki / L_kk
  // for the ancestors i of k, then H_ij -= L_ki L_kj for the ancestors j of i (i included).
  // Only ancestor entries are read or written: the branch-induced sparsity of M is kept exactly.
  const auto n = static_cast<std::int32_t>(model_.dof());
  for (std::int32_t k = 0; k < n; ++k) {
    L_(k, k) = M_(k, k);
    for (std::int32_t i = lambda_[k]; i != -1; i = lambda_[i]) L_(k, i) = M_(k, i);
  }
  for (std::int32_t k = n - 1; k >= 0; --k) {
    const double h_kk = L_(k, k);
    if (!(h_kk > 0.0) || !std::isfinite(h_kk)) return false;
    const double l_kk = std::sqrt(h_kk);
    L_(k, k) = l_kk;
    for (std::int32_t i = lambda_[k]; i != -1; i = lambda_[i]) L_(k, i) /= l_kk;
    for (std::int32_t i = lambda_[k]; i != -1; i = lambda_[i]) {
      const double l_ki = L_(k, i);
      for (std::int32_t j = i; j != -1; j = lambda_[j]) L_(i, j) -= l_ki * L_(k, j);
    }
  }
  return true;
}

double OptimizedPipeline::inverseMass(LinkIndex link, const Eigen::VectorXd& J, Eigen::VectorXd& x) const {
  // Back substitution L^T x = J^T along the path (descendants before ancestors): row j of L^T
  // holds L_jj and L_ij for the descendants i of j, so entries off the path stay 0.     (25)
  const std::int32_t* const begin = pathBegin(link);
  const std::int32_t* const end = pathEnd(link);
  for (const std::int32_t* p = begin; p != end; ++p) x[*p] = J[*p];
  double sum = 0.0;
  for (const std::int32_t* p = begin; p != end; ++p) {
    const std::int32_t i = *p;
    const double x_i = x[i] / L_(i, i);
    x[i] = x_i;
    sum += x_i * x_i;
    for (const std::int32_t* q = p + 1; q != end; ++q) x[*q] -= L_(i, *q) * x_i;
  }
  return sum;
}

CycleMode OptimizedPipeline::step(const CycleInput& in, CycleOutput& out) {
  const AvoidanceParameters& p = model_.params;
  // ---- validate inputs (sizes, then finiteness): CycleFrame, shared by every pipeline.
  if (!frame_.beginCycle(in, out)) return out.mode;

  // ---- steps 1-5.
  computeLinkPoses(model_, in.q, X_WL_);
  distance_->computeDistances(X_WL_, all_pairs_);
  const std::size_t n_pairs =
      selectClosestPairs(model_, all_pairs_, X_WL_, n_p_, std::span<ContactPair>(out.contacts.data(), n_p_));
  out.n_pairs = n_pairs;

  // ---- step 7: M, g; M = L^T L (tree-sparse).
  dynamics_->setConfiguration(in.q);
  dynamics_->massMatrix(M_);
  dynamics_->gravityTorques(g_);
  frame_.rememberGravity(g_);
  if (!M_.allFinite() || !g_.allFinite()) return frame_.engageBrakes(StopReason::kNumericalFailure, out);
  if (!factorize()) return frame_.engageBrakes(StopReason::kNumericalFailure, out);

  // ---- steps 6, 8, 9, 12 per pair, over the support paths.
  StopReason stop = StopReason::kNone;
  bool any_max_force = false;
  tau_coll_.setZero();
  const auto immovableIfTiny = [](double inv_m) { return inv_m > kImmovableInverseMass ? inv_m : 0.0; };
  for (std::size_t k = 0; k < n_pairs; ++k) {
    const ContactPair& c = out.contacts[k];
    PairReport& r = out.pairs[k];
    r = PairReport{};
    r.volume_a = c.volume_a;
    r.volume_b = c.volume_b;
    const double d = c.world.distance;
    const Eigen::Vector3d& e = c.world.e_W;  // (21)
    r.distance = d;
    if (!std::isfinite(d) || !e.allFinite()) {
      stop = StopReason::kNumericalFailure;
      continue;
    }
    const Field field{p.d_start, std::min(model_.volumes[c.volume_a].F_max, model_.volumes[c.volume_b].F_max)};

    // (19), (23): J_i = e^T J_x,i and d_dot_i on the path of link a; likewise for b.
    dynamics_->pointJacobian(c.link_a, c.p_La_a, J_x_a_);
    dynamics_->pointJacobian(c.link_b, c.p_Lb_b, J_x_b_);
    double d_dot_a = 0.0, d_dot_b = 0.0;
    for (const std::int32_t* q = pathBegin(c.link_a); q != pathEnd(c.link_a); ++q) {
      J_a_[*q] = J_x_a_.col(*q).dot(e);
      d_dot_a += J_a_[*q] * in.qd[*q];
    }
    for (const std::int32_t* q = pathBegin(c.link_b); q != pathEnd(c.link_b); ++q) {
      J_b_[*q] = J_x_b_.col(*q).dot(e);
      d_dot_b += J_b_[*q] * in.qd[*q];
    }
    r.d_dot_a = d_dot_a;
    r.d_dot_b = d_dot_b;

    // (25) through the tree-sparse factor; immovable points as in the reference.
    const double inv_m_a = immovableIfTiny(inverseMass(c.link_a, J_a_, x_a_));
    const double inv_m_b = immovableIfTiny(inverseMass(c.link_b, J_b_, x_b_));
    r.reflected_mass_a = inv_m_a > 0.0 ? 1.0 / inv_m_a : 0.0;
    r.reflected_mass_b = inv_m_b > 0.0 ? 1.0 / inv_m_b : 0.0;
    double inv_m_ab = 0.0;  // (17) drops J_i M^-1 J_j^T; the coupled variant keeps it
    if (p.coupled_reflected_mass && inv_m_a > 0.0 && inv_m_b > 0.0)
      for (const std::int32_t* q = pathBegin(c.link_a); q != pathEnd(c.link_a); ++q) inv_m_ab += x_a_[*q] * x_b_[*q];
    double m_rel = relativeModeMass(inv_m_a, inv_m_b, inv_m_ab);
    if (m_rel * kImmovableInverseMass > 1.0) m_rel = std::numeric_limits<double>::infinity();

    // (33)-(36), overshoot model, reconstructed (37).
    r.e_pair = pairKineticEnergy(d_dot_a, d_dot_b, inv_m_a, inv_m_b);
    r.d_ke = kineticEnergyDistance(r.e_pair, field);
    r.d_os = overshootDistance(d_dot_a, d_dot_b, p.d_os);
    // params.emergency_logic = false (simulation comparisons only): fields (15) alone.
    r.action = p.emergency_logic
                   ? emergencyAction(d, isApproaching(d_dot_a, d_dot_b), r.d_ke, r.d_os, p.d_geom, p.d_start)
                   : (d > p.d_start ? PairAction::kOutside : PairAction::kField);
    if (r.action == PairAction::kBrakeGeometric && stop == StopReason::kNone) stop = StopReason::kGeometricDistance;
    if (r.action == PairAction::kBrakeOvershoot && stop == StopReason::kNone) stop = StopReason::kOvershootDistance;
    if (r.action == PairAction::kMaxForce) any_max_force = true;

    // (15) / F_max (37.3); damping (28); (29): tau += (J_j - J_i)^T (F - c (d_dot_j - d_dot_i))
    // over the union of both paths.
    r.force = r.action == PairAction::kMaxForce ? field.F_max : repulsiveForce(d, field);
    r.damping = relativeModeDamping(localStiffness(d, field), m_rel, p.zeta_2);
    const double s = r.force - r.damping * (d_dot_b - d_dot_a);
    ++stamp_now_;
    if (s != 0.0) {
      for (const std::int32_t* q = pathBegin(c.link_b); q != pathEnd(c.link_b); ++q) {
        tau_coll_[*q] += s * (J_b_[*q] - J_a_[*q]);
        stamp_[*q] = stamp_now_;
      }
      for (const std::int32_t* q = pathBegin(c.link_a); q != pathEnd(c.link_a); ++q)
        if (stamp_[*q] != stamp_now_) tau_coll_[*q] += s * (J_b_[*q] - J_a_[*q]);
    }
    // Back to all-zero for the next pair.
    for (const std::int32_t* q = pathBegin(c.link_a); q != pathEnd(c.link_a); ++q) J_a_[*q] = x_a_[*q] = 0.0;
    for (const std::int32_t* q = pathBegin(c.link_b); q != pathEnd(c.link_b); ++q) J_b_[*q] = x_b_[*q] = 0.0;
  }
  // ---- steps 10, 11 and the brake latch: admittance (31), tau_cmd (32) (CycleFrame).
  return frame_.finishCycle(in, M_, tau_coll_, g_, stop, any_max_force, out);
}

namespace {
const detail::PipelineRegistry::Registrar kReg{
    "optimized",
    "reference semantics; tree-sparse M = L^T L, support-path Jacobians and solves (25), fixed buffers; "
    "distance and dynamics backends by name",
    [](const Model& m, const PipelineOptions& o) -> std::unique_ptr<Pipeline> {
      return std::make_unique<OptimizedPipeline>(m, o);
    }};
}  // namespace

}  // namespace sca::optimized
