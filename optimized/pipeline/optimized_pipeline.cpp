// The optimized control cycle, Pipeline "optimized". See optimized_pipeline.hpp.
#include "optimized/pipeline/optimized_pipeline.hpp"

#include <cmath>
#include <span>

#include "src/registry.hpp"

namespace sca::optimized {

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
  if (!frame_.beginCycle(in, out)) return out.mode;  // sizes, then finiteness
  core::computeClosestPairs(model_, in.q, *distance_, X_WL_, all_pairs_, n_p_, out);  // steps 1-5
  // Step 7: M (18), g (10); M = L^T L (tree-sparse).
  if (!core::computeMassAndGravity(*dynamics_, in.q, X_WL_, M_, g_, frame_) || !factorize())
    return frame_.engageBrakes(StopReason::kNumericalFailure, out);
  // Steps 6, 8, 9, 12: the core's per-pair rules with this pipeline's support-path motion and torques.
  tau_coll_.setZero();
  const core::PairOutcomes outcomes = core::evaluatePairs(
      model_, out, [&](const ContactPair& c) { return pairMotion(c, in.qd); },
      [&](const ContactPair& c, double s) { addPairTorque(c, s); });
  // Steps 10, 11 and the brake latch: admittance (31), tau_cmd (32).
  return frame_.finishCycle(in, M_, tau_coll_, g_, outcomes.stop, outcomes.any_max_force, out);
}

core::PairMotion OptimizedPipeline::pairMotion(const ContactPair& c, const VectorView& qd) {
  const Eigen::Vector3d& e = c.world.e_W;  // (21)
  // (19), (22), (23): J_i = e^T J_x,i and d_dot_i on the path of link a; likewise for b (direct
  // influence only, (12)).
  dynamics_->pointJacobian(c.link_a, c.p_La_a, J_x_a_);
  dynamics_->pointJacobian(c.link_b, c.p_Lb_b, J_x_b_);
  core::PairMotion m;
  for (const std::int32_t* q = pathBegin(c.link_a); q != pathEnd(c.link_a); ++q) {
    J_a_[*q] = J_x_a_.col(*q).dot(e);
    m.d_dot_a += J_a_[*q] * qd[*q];
  }
  for (const std::int32_t* q = pathBegin(c.link_b); q != pathEnd(c.link_b); ++q) {
    J_b_[*q] = J_x_b_.col(*q).dot(e);
    m.d_dot_b += J_b_[*q] * qd[*q];
  }
  // (24), (25) through the tree-sparse factor; the core's immovable-point rule.
  m.inv_mass_a = core::movableInverseMass(inverseMass(c.link_a, J_a_, x_a_));
  m.inv_mass_b = core::movableInverseMass(inverseMass(c.link_b, J_b_, x_b_));
  if (core::keepsCoupling(model_.params, m.inv_mass_a, m.inv_mass_b))
    for (const std::int32_t* q = pathBegin(c.link_a); q != pathEnd(c.link_a); ++q) m.inv_mass_ab += x_a_[*q] * x_b_[*q];
  return m;
}

void OptimizedPipeline::addPairTorque(const ContactPair& c, double s) {
  // (29): tau += (J_j - J_i)^T s over the union of both support paths.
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
