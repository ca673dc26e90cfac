// The closed-loop simulator (include/sca/simulation.hpp): the Pipeline at cycle_period with a
// zero-order hold on Simbody's forward dynamics (backends/simbody/simtk_simulator.hpp), a
// collision monitor over every checked pair, brakes, and the measures of Section V.
#include "sca/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "backends/simbody/body_specs.hpp"
#include "backends/simbody/simtk_simulator.hpp"
#include "sca/distance.hpp"
#include "sca/dynamics.hpp"
#include "sca/kinematics.hpp"
#include "sca/model_io.hpp"
#include "sca/pipeline.hpp"

namespace sca {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void checkFreeDofs(const Model& model, const std::vector<std::int32_t>& free_dofs) {
  for (std::size_t i = 0; i < free_dofs.size(); ++i) {
    if (free_dofs[i] < 0 || free_dofs[i] >= model.dof())
      throw std::invalid_argument("simulation: free dof " + std::to_string(free_dofs[i]) + " out of range");
    if (i > 0 && free_dofs[i] <= free_dofs[i - 1])
      throw std::invalid_argument("simulation: free dofs must be ascending and distinct");
  }
  if (free_dofs.empty()) throw std::invalid_argument("simulation: no free joint");
}

/// Share of the pair's field energy E_rep(0) used at distance d: E_rep(d)/E_rep(0) (14).
double fieldEnergyShare(const Model& model, VolumeIndex a, VolumeIndex b, double d) {
  return pairFieldEnergy(model, a, b, d) / pairFieldEnergy(model, a, b, 0.0);
}

std::int32_t findPair(const Model& model, VolumeIndex a, VolumeIndex b) {
  if (a > b) std::swap(a, b);
  for (std::size_t p = 0; p < model.checked_pairs.size(); ++p)
    if (model.checked_pairs[p].a == a && model.checked_pairs[p].b == b) return static_cast<std::int32_t>(p);
  return kNoIndex;
}

}  // namespace

Model lockJoints(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, const std::vector<std::int32_t>& free_dofs) {
  if (q.size() != model.dof() || !q.allFinite())
    throw std::invalid_argument("lockJoints: q needs " + std::to_string(model.dof()) + " finite entries");
  checkFreeDofs(model, free_dofs);
  std::vector<bool> is_free(model.dof(), false);
  for (const std::int32_t i : free_dofs) is_free[i] = true;

  Model out = model;
  out.name = model.name;
  out.configurations.clear();
  Kinematics& k = out.kinematics;
  k.joint_of_dof.clear();
  for (std::size_t j = 0; j < k.joints.size(); ++j) {
    Joint& joint = k.joints[j];
    if (joint.type == JointType::kFixed) continue;
    if (is_free[joint.q_index]) {
      joint.q_index = static_cast<std::int32_t>(k.joint_of_dof.size());
      k.joint_of_dof.push_back(static_cast<JointIndex>(j));
    } else {
      joint.X_PJ = joint.X_PJ * jointMotion(model.kinematics.joints[j], q[joint.q_index]);
      joint.type = JointType::kFixed;
      joint.q_index = kNoIndex;
    }
  }
  // Rigid groups: a link joins its parent's group through a fixed joint.
  std::vector<LinkIndex> group(k.links.size(), 0);
  for (std::size_t j = 0; j < k.joints.size(); ++j) {
    const Joint& joint = k.joints[j];
    group[joint.child_link] = joint.type == JointType::kFixed ? group[joint.parent_link] : joint.child_link;
  }
  for (const VolumePair& p : model.checked_pairs)
    if (group[model.volumes[p.a].link] == group[model.volumes[p.b].link]) out.excluded_pairs.push_back({p.a, p.b, "rigid"});
  finalizeModel(out, model.name + " (joints locked)");
  return out;
}

RunResult simulate(const Model& model, const Scenario& scenario, const SimulationOptions& options) {
  if (scenario.q0.size() != model.dof() || scenario.qd0.size() != model.dof() || !scenario.q0.allFinite() ||
      !scenario.qd0.allFinite())
    throw std::invalid_argument("simulate: q0 and qd0 need " + std::to_string(model.dof()) + " finite entries");
  if (!(scenario.duration > 0.0) || !std::isfinite(scenario.duration))
    throw std::invalid_argument("simulate: duration must be > 0");
  if (!(scenario.zeta >= 0.0) || !std::isfinite(scenario.zeta)) throw std::invalid_argument("simulate: zeta must be >= 0");
  if (!(options.integrator_accuracy > 0.0) || !(options.brake_torque > 0.0) || !(options.brake_speed_band > 0.0))
    throw std::invalid_argument("simulate: integrator accuracy, brake torque and speed band must be > 0");

  Model reduced = lockJoints(model, scenario.q0, scenario.free_dofs);
  reduced.params.zeta_1 = reduced.params.zeta_2 = scenario.zeta;
  reduced.params.emergency_logic = options.emergency_logic;
  const AvoidanceParameters& params = reduced.params;
  const int n = reduced.dof();
  const auto& free = scenario.free_dofs;

  auto pipeline = makePipeline(reduced, {options.implementation, "", ""});
  CycleOutput out = pipeline->makeOutput();
  simtk::Simulator sim(simtk::mergeFixedBodies(simtk::bodySpecs(reduced)), params.gravity_W, n,
                       options.integrator_accuracy);
  Eigen::VectorXd q(n), qd(n);
  for (int i = 0; i < n; ++i) {
    q[i] = scenario.q0[free[i]];
    qd[i] = scenario.qd0[free[i]];
  }
  sim.initialize(q, qd);

  const std::vector<std::int32_t> torque_dofs = reduced.torqueDofs(), position_dofs = reduced.positionDofs();
  Eigen::VectorXd joint_inertia(n);  // servo damping D = 2 sqrt(K M_ii), M at q0
  {
    auto dyn = makeDynamicsBackend("reference", reduced);
    Eigen::MatrixXd M(n, n);
    std::vector<Eigen::Isometry3d> X_WL0(reduced.kinematics.links.size());
    setDynamicsConfiguration(reduced, q, X_WL0, *dyn);
    dyn->massMatrix(M);
    joint_inertia = M.diagonal();
  }
  Eigen::VectorXd brake_torque(n);
  for (int i = 0; i < n; ++i) {
    const Joint& joint = reduced.kinematics.joints[reduced.kinematics.joint_of_dof[i]];
    brake_torque[i] = std::min(options.brake_torque, joint.effort_limit);
  }

  // Collision monitor: every checked pair of the locked model with the reference backend; pairs
  // made rigid by the locking are constant and evaluated once on the full model.
  auto monitor = makeDistanceBackend("reference", reduced);
  const std::size_t n_pairs = reduced.checked_pairs.size();
  std::vector<Eigen::Isometry3d> X_WL(reduced.kinematics.links.size());
  std::vector<PairDistance> all(n_pairs);
  RunResult r;
  r.scenario = scenario.name;
  r.implementation = options.implementation;
  r.zeta = scenario.zeta;
  r.emergency_logic = options.emergency_logic;
  r.min_distance = kInf;
  {
    auto full_monitor = makeDistanceBackend("reference", model);
    std::vector<Eigen::Isometry3d> X_full(model.kinematics.links.size());
    std::vector<PairDistance> full(model.checked_pairs.size());
    computeLinkPoses(model, scenario.q0, X_full);
    full_monitor->computeDistances(X_full, full);
    for (std::size_t p = 0; p < full.size(); ++p) {
      const VolumePair& vp = model.checked_pairs[p];
      if (findPair(reduced, vp.a, vp.b) != kNoIndex) continue;
      if (full[p].distance < r.min_distance) {
        r.min_distance = full[p].distance;
        r.min_distance_a = vp.a;
        r.min_distance_b = vp.b;
      }
      if (full[p].distance < 0.0) r.collisions.push_back({0.0, vp.a, vp.b, full[p].distance});
    }
  }

  const double dt = params.cycle_period;
  const auto n_cycles = static_cast<std::size_t>(std::ceil(scenario.duration / dt - 1e-9));
  Eigen::VectorXd q_measured(n), qd_measured(n);  // what the controller reads (q may carry a fault)
  const CycleInput in{q_measured, qd_measured};    // views of the two
  Eigen::VectorXd tau_held = Eigen::VectorXd::Zero(n), q_prev(n), q_full = scenario.q0;
  std::vector<bool> in_collision(n_pairs, false), inside_start(n_pairs, false), had_field(n_pairs, false),
      inside_at_start(n_pairs, false);
  std::vector<double> pair_min(n_pairs, kInf), pair_min_time(n_pairs, 0.0);
  std::vector<std::vector<double>> distance_history;
  std::vector<std::vector<std::pair<std::int32_t, PairReport>>> report_history;
  bool braking = false, nan_pending = options.inject_nan_at >= 0.0;
  std::int32_t brake_pair = kNoIndex;
  double brake_pair_min = kInf, e_mech_prev = 0.0, balance = 0.0, total0 = 0.0, total_min = kInf;
  const auto wall_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();

  for (std::size_t k = 0; k <= n_cycles; ++k) {
    const double t = static_cast<double>(k) * dt;
    sim.positions(q_measured);
    sim.velocities(qd_measured);
    q = q_measured;
    if (nan_pending && t >= options.inject_nan_at - 1e-12) {
      q_measured[0] = std::numeric_limits<double>::quiet_NaN();  // a sensor fault, controller side only
      nan_pending = false;
    }
    pipeline->step(in, out);

    // Monitor (true state).
    computeLinkPoses(reduced, q, X_WL);
    monitor->computeDistances(X_WL, all);
    for (std::size_t p = 0; p < n_pairs; ++p) {
      const double d = all[p].distance;
      const VolumePair& vp = reduced.checked_pairs[p];
      if (d < r.min_distance) {
        r.min_distance = d;
        r.min_distance_a = vp.a;
        r.min_distance_b = vp.b;
        r.min_distance_time = t;
      }
      if (d < pair_min[p]) {
        pair_min[p] = d;
        pair_min_time[p] = t;
      }
      if (d < 0.0 && !in_collision[p]) r.collisions.push_back({t, vp.a, vp.b, d});
      in_collision[p] = d < 0.0;
      if (d <= params.d_start) inside_start[p] = true;
      if (k == 0) inside_at_start[p] = d <= params.d_start;
      if (braking) r.min_distance_after_brake = std::min(r.min_distance_after_brake, d);
    }
    if (braking && brake_pair != kNoIndex) brake_pair_min = std::min(brake_pair_min, all[brake_pair].distance);

    // Energies: kinetic (Simbody), field (14) over the pairs the controller gave a field.
    CycleRecord rec;
    rec.time = t;
    rec.mode = out.mode;
    rec.kinetic_energy = sim.kineticEnergy();
    rec.gravity_energy = sim.gravityPotential();
    for (std::size_t i = 0; i < out.n_pairs; ++i) {
      const PairReport& pr = out.pairs[i];
      if (pr.action == PairAction::kOutside) continue;
      had_field[out.contacts[i].pair] = true;
      if (pr.action == PairAction::kMaxForce) r.max_force_applied = true;
      rec.field_energy += pairFieldEnergy(reduced, pr.volume_a, pr.volume_b, pr.distance);  // (14)
    }
    const double total = rec.kinetic_energy + rec.field_energy;
    if (k == 0) {
      r.initial_kinetic_energy = rec.kinetic_energy;
      total0 = total;
    }
    total_min = std::min(total_min, total);
    r.total_energy_max_rise = std::max(r.total_energy_max_rise, total - total_min);
    r.total_energy_max_deviation = std::max(r.total_energy_max_deviation, std::abs(total - total0));
    // Integrator check: with tau held over the cycle, dE_mech = tau . dq exactly.
    const double e_mech = rec.kinetic_energy + rec.gravity_energy;
    if (k > 0 && !braking && position_dofs.empty()) {
      balance += (e_mech - e_mech_prev) - tau_held.dot(q - q_prev);
      r.energy_balance_error = std::max(r.energy_balance_error, std::abs(balance));
    }
    e_mech_prev = e_mech;
    q_prev = q;

    if (options.record) {
      r.cycle_records.push_back(rec);
      for (int i = 0; i < n; ++i) q_full[free[i]] = q[i];
      r.q.push_back(q_full);
      std::vector<double> d_all(n_pairs);
      for (std::size_t p = 0; p < n_pairs; ++p) d_all[p] = all[p].distance;
      distance_history.push_back(std::move(d_all));
      std::vector<std::pair<std::int32_t, PairReport>> reports;
      for (std::size_t i = 0; i < out.n_pairs; ++i) reports.emplace_back(out.contacts[i].pair, out.pairs[i]);
      report_history.push_back(std::move(reports));
    }
    r.cycles = k + 1;
    r.duration = t;
    if (k == n_cycles) break;

    // Brakes: engaged by the controller, each joint with its bounded torque until it stops.
    if (out.mode == CycleMode::kBrakesEngaged && !braking) {
      braking = true;
      r.brakes_engaged = true;
      r.brake_time = t;
      r.brake_reason = out.reason;
      r.min_distance_after_brake = kInf;
      for (std::size_t i = 0; i < out.n_pairs; ++i) {
        const PairReport& pr = out.pairs[i];
        if (pr.action == PairAction::kBrakeGeometric || pr.action == PairAction::kBrakeOvershoot) {
          brake_pair = out.contacts[i].pair;
          r.brake_a = pr.volume_a;
          r.brake_b = pr.volume_b;
          r.brake_distance = pr.distance;
          r.brake_d_os = pr.d_os;
          brake_pair_min = all[brake_pair].distance;
          break;
        }
      }
      for (int i = 0; i < n; ++i) sim.engageBrake(i, brake_torque[i], options.brake_speed_band);
    }
    if (braking) {
      bool all_locked = true;
      for (int i = 0; i < n; ++i) {
        if (!sim.locked(i) && std::abs(qd_measured[i]) < options.brake_speed_band) sim.lock(i);
        all_locked = all_locked && sim.locked(i);
      }
      if (all_locked && r.stop_time < 0.0) r.stop_time = t;
      if (r.stop_time >= 0.0 && t >= r.stop_time + options.after_stop - 1e-12) break;
    }

    // Zero-order hold: tau_cmd (32) on torque joints, q_d (31) to the servos of position joints.
    tau_held.setZero();
    for (const std::int32_t i : torque_dofs) tau_held[i] = out.tau_cmd[i];
    for (std::size_t j = 0; j < position_dofs.size(); ++j) {
      const std::int32_t i = position_dofs[j];
      const double K = options.servo_stiffness;
      sim.setServo(i, K, 2.0 * std::sqrt(K * joint_inertia[i]), out.q_d[static_cast<Eigen::Index>(j)]);
    }
    sim.setHeldTorques(tau_held);
    if (!sim.advanceTo(static_cast<double>(k + 1) * dt)) {
      r.integrator_failed = true;
      r.integrator_error = sim.lastError();
      break;
    }
  }
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  r.real_time_factor = r.wall_time > 0.0 ? r.duration / r.wall_time : 0.0;
  r.cpu_time = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  r.cpu_real_time_factor = r.cpu_time > 0.0 ? r.duration / r.cpu_time : 0.0;
  r.integrator_steps = sim.stepsTaken();
  if (r.brakes_engaged) {
    r.brake_overshoot = brake_pair != kNoIndex ? r.brake_distance - brake_pair_min : 0.0;
    r.brake_margin = r.brake_d_os - r.brake_overshoot;
  }

  // Crucial pair and relevant pairs.
  r.min_distance_brought_in = params.d_start;
  for (std::size_t p = 0; p < n_pairs; ++p) {
    if (!inside_at_start[p]) r.min_distance_brought_in = std::min(r.min_distance_brought_in, pair_min[p]);
    if (had_field[p]) ++r.relevant_pairs;
    if (had_field[p] && inside_at_start[p]) ++r.pairs_in_field_at_start;
    const double share = fieldEnergyShare(reduced, reduced.checked_pairs[p].a, reduced.checked_pairs[p].b, pair_min[p]);
    r.max_energy_share_any_pair = std::max(r.max_energy_share_any_pair, share);
    if (!inside_at_start[p] && share > r.crucial_pair_energy_share) {
      r.crucial_pair_energy_share = share;
      r.crucial_a = reduced.checked_pairs[p].a;
      r.crucial_b = reduced.checked_pairs[p].b;
      r.crucial_pair_time = pair_min_time[p];
      r.E_rep0 = pairFieldEnergy(reduced, r.crucial_a, r.crucial_b, 0.0);
    }
  }

  // Traces of every pair that entered d_start or got a field, ordered by minimum distance.
  if (options.record) {
    std::vector<std::int32_t> traced;
    for (std::size_t p = 0; p < n_pairs; ++p)
      if (inside_start[p] || had_field[p]) traced.push_back(static_cast<std::int32_t>(p));
    std::sort(traced.begin(), traced.end(), [&](std::int32_t x, std::int32_t y) { return pair_min[x] < pair_min[y]; });
    for (const std::int32_t p : traced) {
      PairTrace tr;
      tr.volume_a = reduced.checked_pairs[p].a;
      tr.volume_b = reduced.checked_pairs[p].b;
      tr.min_distance = pair_min[p];
      tr.min_distance_time = pair_min_time[p];
      for (std::size_t k = 0; k < r.cycles; ++k) {
        const PairReport* pr = nullptr;
        for (const auto& [index, report] : report_history[k])
          if (index == p) pr = &report;
        if (pr) {
          const double d_dot = pr->d_dot_b - pr->d_dot_a;
          tr.d.push_back(pr->distance);
          tr.d_dot.push_back(d_dot);
          tr.F_rep.push_back(pr->action == PairAction::kOutside ? 0.0 : pr->force);
          tr.F_damp.push_back(-pr->damping * d_dot);  // (28): relative mode, > 0 repels
          tr.E_pair.push_back(pr->e_pair);
          tr.d_ke.push_back(pr->d_ke);
          tr.d_os.push_back(pr->d_os);
          tr.action.push_back(pr->action);
        } else {
          tr.d.push_back(distance_history[k][p]);
          for (auto* v : {&tr.d_dot, &tr.F_rep, &tr.F_damp, &tr.E_pair, &tr.d_ke, &tr.d_os}) v->push_back(0.0);
          tr.action.push_back(PairAction::kOutside);
        }
      }
      // Continuity measures: first and second differences per cycle, over the unbraked cycles.
      const std::size_t end = r.brakes_engaged ? std::min(r.cycles, static_cast<std::size_t>(r.brake_time / dt)) : r.cycles;
      tr.inside_at_start = inside_at_start[p];
      for (std::size_t k = 1; k < end; ++k) {
        tr.max_F_rep_jump = std::max(tr.max_F_rep_jump, std::abs(tr.F_rep[k] - tr.F_rep[k - 1]));
        tr.max_F_damp_jump = std::max(tr.max_F_damp_jump, std::abs(tr.F_damp[k] - tr.F_damp[k - 1]));
        if (k + 1 < end) {
          tr.max_F_rep_slope_jump = std::max(tr.max_F_rep_slope_jump, std::abs(tr.F_rep[k + 1] - 2.0 * tr.F_rep[k] + tr.F_rep[k - 1]));
          tr.max_F_damp_slope_jump = std::max(tr.max_F_damp_slope_jump, std::abs(tr.F_damp[k + 1] - 2.0 * tr.F_damp[k] + tr.F_damp[k - 1]));
        }
      }
      if (!tr.inside_at_start) {
        r.max_F_rep_jump = std::max(r.max_F_rep_jump, tr.max_F_rep_jump);
        r.max_F_damp_jump = std::max(r.max_F_damp_jump, tr.max_F_damp_jump);
        r.max_F_rep_slope_jump = std::max(r.max_F_rep_slope_jump, tr.max_F_rep_slope_jump);
        r.max_F_damp_slope_jump = std::max(r.max_F_damp_slope_jump, tr.max_F_damp_slope_jump);
      }
      r.pairs.push_back(std::move(tr));
    }
  }
  return r;
}

}  // namespace sca
