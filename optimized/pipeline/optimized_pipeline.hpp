#pragma once
/// @file
/// The optimized control cycle, registered as Pipeline "optimized": the outputs of Pipeline
/// "reference" (same mode, reason and per-pair actions; torques to rounding, see
/// tests/equivalence_pipeline_test.cpp) with less work per cycle:
///  - distances by the backend named in the options (the cycle benchmark passes "optimized");
///  - M = L^T L, the tree-structured factorization (Featherstone, RBDA §6.5): L has the
///    branch-induced sparsity of M (no fill-in), so the factorization costs sum depth(i)^2
///    instead of n^3/3 for a dense LLT;
///  - inverse reflected masses J M^-1 J^T = |L^-T J^T|^2 (25): with J^T non-zero only on the
///    support path of the contact link, L^-T J^T is too, so each solve costs depth^2, not n^2;
///  - e^T J_x (23), d_dot (23) and the torque update (29) over the support paths only;
///  - every buffer sized in the constructor (fixed capacity), nothing allocated in step().
/// Dynamics: by default its own (optimized/dynamics/tree_dynamics.hpp: merged bodies, CRBA +
/// L^T L + g in one pass on the cycle's link poses, Jacobians along the support paths), so the
/// cycle calls no reference code; another dynamics backend by name for comparisons.
/// Internal header: the public interface is sca::Pipeline.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sca/distance.hpp"
#include "sca/dynamics.hpp"
#include "sca/model.hpp"
#include "sca/cycle_frame.hpp"
#include "sca/pipeline.hpp"
#include "optimized/dynamics/tree_dynamics.hpp"
#include "optimized/pipeline/dynamics_worker.hpp"

namespace sca::optimized {

class OptimizedPipeline final : public Pipeline {
 public:
  /// @throws std::invalid_argument for an unknown backend name.
  /// two_core: Pipeline "optimized-2core": the dynamics (TreeDynamics::update) on a pinned
  /// worker thread while this thread computes the distance half (own dynamics only; with
  /// another dynamics backend the cycle stays on one core).
  OptimizedPipeline(const Model& model, const PipelineOptions& options, bool two_core = false);
  ~OptimizedPipeline() override;

  std::string_view name() const override { return worker_ ? "optimized-2core" : "optimized"; }
  CycleOutput makeOutput() const override;
  CycleMode step(const CycleInput& in, CycleOutput& out) override;
  void reset() override;

 private:
  /// M's diagonal, g and L of this cycle from the link poses in X_WL_ (own dynamics): on the
  /// worker in the 2-core variant. Writes only tree_, g_, M_'s diagonal and dynamics_ok_.
  void ownDynamics();
  /// Support path of a link: its dofs from the nearest movable joint up to the root.
  const std::int32_t* pathBegin(LinkIndex link) const { return tree_.path(link).data(); }
  const std::int32_t* pathEnd(LinkIndex link) const { return tree_.path(link).data() + tree_.path(link).size(); }

  Model model_;
  std::unique_ptr<DistanceBackend> distance_;
  /// Null with the default dynamics ("optimized"): TreeDynamics runs on the cycle's link poses.
  /// Another backend by name: M and g from it, factorized by TreeDynamics::factorize.
  std::unique_ptr<DynamicsBackend> dynamics_;
  TreeDynamics tree_;
  std::size_t n_p_ = 0;

  // Workspace, sized once.
  std::vector<Eigen::Isometry3d> X_WL_;
  std::vector<PairDistance> all_pairs_;
  Eigen::MatrixXd M_;  ///< with the own dynamics only its diagonal is written (all CycleFrame reads)
  Eigen::VectorXd g_;
  Eigen::Matrix3Xd J_x_a_, J_x_b_;
  Eigen::VectorXd J_a_, J_b_;  ///< e^T J_x on the support paths, zero elsewhere between pairs
  Eigen::VectorXd x_a_, x_b_;  ///< L^-T J^T, same
  Eigen::VectorXd tau_coll_;
  std::vector<std::uint32_t> stamp_;  ///< per dof: pair counter, for the union of two paths
  std::uint32_t stamp_now_ = 0;
  bool dynamics_ok_ = true;
  std::unique_ptr<DynamicsWorker> worker_;  ///< the second core; null on one core

  CycleFrame frame_;  ///< validation, brakes, admittance (31), tau_cmd (32): shared by every pipeline
};

}  // namespace sca::optimized
