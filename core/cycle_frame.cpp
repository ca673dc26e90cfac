// The cycle frame shared by every pipeline: validation, brakes, admittance (31), tau_cmd (32).
#include "core/cycle_frame.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace sca::core {

CycleFrame::CycleFrame(const Model& model)
    : params_(model.params),
      dof_(model.dof()),
      torque_dofs_(model.torqueDofs()),
      position_dofs_(model.positionDofs()),
      n_p_(std::min<std::size_t>(static_cast<std::size_t>(std::max(model.params.n_p, 0)),
                                 model.checked_pairs.size())) {
  const auto n_pc = static_cast<Eigen::Index>(position_dofs_.size());
  g_last_ = Eigen::VectorXd::Zero(dof_);
  e_pc_ = e_dot_pc_ = q_r_hold_ = q_d_last_ = Eigen::VectorXd::Zero(n_pc);
}

CycleOutput CycleFrame::makeOutput() const {
  CycleOutput out;
  out.tau_coll = Eigen::VectorXd::Zero(dof_);
  out.tau_cmd = Eigen::VectorXd::Zero(dof_);
  out.q_d = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(position_dofs_.size()));
  out.pairs.assign(n_p_, PairReport{});
  out.contacts.assign(n_p_, ContactPair{});
  return out;
}

void CycleFrame::reset() {
  brakes_latched_ = false;
  have_hold_ = false;
  e_pc_.setZero();
  e_dot_pc_.setZero();
}

bool CycleFrame::outputSized(const CycleOutput& out) const {
  return out.tau_coll.size() == dof_ && out.tau_cmd.size() == dof_ &&
         out.q_d.size() == static_cast<Eigen::Index>(position_dofs_.size()) && out.pairs.size() >= n_p_ &&
         out.contacts.size() >= n_p_;
}

#ifndef NDEBUG
namespace {
// True when the view and the vector share memory (step()'s precondition, pipeline.hpp).
bool overlaps(const VectorView& view, const Eigen::VectorXd& v) {
  if (view.size() == 0 || v.size() == 0) return false;
  const double* a = view.data();
  const double* b = v.data();
  return a < b + v.size() && b < a + view.size();
}
bool aliases(const CycleInput& in, const CycleOutput& out) {
  for (const VectorView* view : {&in.q, &in.qd, &in.q_r})
    if (overlaps(*view, out.tau_coll) || overlaps(*view, out.tau_cmd) || overlaps(*view, out.q_d)) return true;
  return false;
}
}  // namespace
#endif

bool CycleFrame::beginCycle(const CycleInput& in, CycleOutput& out) {
  assert(!aliases(in, out) && "Pipeline::step: the views of CycleInput must not alias CycleOutput");
  const auto n_pc = static_cast<Eigen::Index>(position_dofs_.size());
  out.n_pairs = 0;
  // Sizes, then finiteness. Never throw, never a NaN out.
  if (!outputSized(out) || in.q.size() != dof_ || in.qd.size() != dof_ ||
      (in.q_r.size() != 0 && in.q_r.size() != n_pc)) {
    if (outputSized(out)) out.tau_coll.setZero();
    engageBrakes(StopReason::kSizeMismatch, out);
    return false;
  }
  out.tau_coll.setZero();
  if (!in.q.allFinite() || !in.qd.allFinite() || !in.q_r.allFinite()) {
    engageBrakes(StopReason::kNonFiniteInput, out);
    return false;
  }
  return true;
}

void CycleFrame::rememberGravity(const Eigen::VectorXd& g) {
  if (g.allFinite()) g_last_ = g;
}

CycleMode CycleFrame::engageBrakes(StopReason reason, CycleOutput& out) {
  brakes_latched_ = true;
  out.mode = CycleMode::kBrakesEngaged;
  out.reason = reason;
  if (!outputSized(out)) return out.mode;  // nothing else can be written without allocating
  // With brakes engaged the commanded torques are gravity compensation only (32); position-
  // controlled joints hold their last commanded q_d. g_last_ is the last finite g (0 before).
  out.tau_cmd.setZero();
  for (const std::int32_t i : torque_dofs_) out.tau_cmd[i] = g_last_[i];
  out.q_d = q_d_last_;
  if (!out.tau_coll.allFinite()) out.tau_coll.setZero();
  e_dot_pc_.setZero();
  return out.mode;
}

CycleMode CycleFrame::finishCycle(const CycleInput& in,
                                  const Eigen::Ref<const Eigen::VectorXd, 0, Eigen::InnerStride<>>& M_diagonal,
                                  const Eigen::VectorXd& tau_coll, const Eigen::VectorXd& g, StopReason stop,
                                  bool any_max_force, CycleOutput& out) {
  if (!tau_coll.allFinite()) return engageBrakes(StopReason::kNumericalFailure, out);
  out.tau_coll = tau_coll;
  if (stop != StopReason::kNone) return engageBrakes(stop, out);
  if (brakes_latched_) return engageBrakes(StopReason::kLatched, out);

  // Steps 10, 11: split (30); admittance (31) for the position-controlled joints; tau_cmd (32)
  // = tau_tc + g for the torque-controlled ones.
  const auto n_pc = static_cast<Eigen::Index>(position_dofs_.size());
  if (!have_hold_) {
    for (Eigen::Index k = 0; k < n_pc; ++k) q_r_hold_[k] = in.q[position_dofs_[k]];
    have_hold_ = true;
  }
  const double dt = params_.cycle_period;
  const double K_pc = params_.admittance.stiffness;
  for (Eigen::Index k = 0; k < n_pc; ++k) {
    const std::int32_t i = position_dofs_[k];
    const double m = M_diagonal[i];  // M_pc: diagonal of M
    const double D_pc = 2.0 * params_.admittance.damping_ratio * std::sqrt(K_pc * m);
    // Backward (implicit) Euler on m e'' + D e' + K e = tau_pc, e = q_d - q_r: unconditionally
    // stable for any K/m at the cycle period (small neck inertias, stiff gains), slightly
    // over-damped, which is the safe side for a safety admittance.
    const double tau_pc = tau_coll[i];
    e_dot_pc_[k] = (m * e_dot_pc_[k] + dt * (tau_pc - K_pc * e_pc_[k])) / (m + dt * D_pc + dt * dt * K_pc);
    e_pc_[k] += dt * e_dot_pc_[k];
    const double q_r = in.q_r.size() == n_pc ? in.q_r[k] : q_r_hold_[k];
    out.q_d[k] = q_r + e_pc_[k];
  }
  if (!out.q_d.allFinite()) {
    e_pc_.setZero();
    e_dot_pc_.setZero();
    return engageBrakes(StopReason::kNumericalFailure, out);
  }
  q_d_last_ = out.q_d;
  out.tau_cmd.setZero();
  for (const std::int32_t i : torque_dofs_) out.tau_cmd[i] = tau_coll[i] + g[i];  // (32)
  out.mode = any_max_force ? CycleMode::kMaxForce : CycleMode::kNormal;
  out.reason = StopReason::kNone;
  return out.mode;
}

}  // namespace sca::core
