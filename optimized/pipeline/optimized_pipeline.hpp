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
/// Dynamics (M, g, point Jacobians) by the backend named in the options (default "reference").
/// Formulas, per-pair rules (core/pair_rules.hpp), forward kinematics, n_p selection and the
/// cycle frame are the core's; this class keeps only what it does faster.
/// Internal header: the public interface is sca::Pipeline.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/cycle_frame.hpp"
#include "core/cycle_steps.hpp"
#include "core/pair_rules.hpp"
#include "sca/distance.hpp"
#include "sca/dynamics.hpp"
#include "sca/model.hpp"
#include "sca/pipeline.hpp"

namespace sca::optimized {

class OptimizedPipeline final : public Pipeline {
 public:
  /// @throws std::invalid_argument for an unknown backend name.
  OptimizedPipeline(const Model& model, const PipelineOptions& options);

  std::string_view name() const override { return "optimized"; }
  CycleOutput makeOutput() const override;
  CycleMode step(const CycleInput& in, CycleOutput& out) override;
  void reset() override;

 private:
  /// Step 6 and (25) for one pair over the support paths: J_a_, J_b_, x_a_, x_b_ filled there.
  core::PairMotion pairMotion(const ContactPair& c, const VectorView& qd);
  /// (29) for one pair over the union of both paths; then J_a_, J_b_, x_a_, x_b_ back to zero.
  void addPairTorque(const ContactPair& c, double s);
  /// M = L^T L in place on the lower triangle of L_ (ancestor entries only). False if M is not
  /// positive definite.
  bool factorize();
  /// x = L^-T J^T on the support path of `link` (x is zero elsewhere and stays so); returns
  /// |x|^2 = J M^-1 J^T.
  double inverseMass(LinkIndex link, const Eigen::VectorXd& J, Eigen::VectorXd& x) const;
  /// Support path of a link: its dofs from the nearest movable joint up to the root.
  const std::int32_t* pathBegin(LinkIndex link) const { return path_.data() + path_offset_[link]; }
  const std::int32_t* pathEnd(LinkIndex link) const { return path_.data() + path_offset_[link + 1]; }

  Model model_;
  std::unique_ptr<DistanceBackend> distance_;
  std::unique_ptr<DynamicsBackend> dynamics_;
  std::size_t n_p_ = 0;

  std::vector<std::int32_t> lambda_;       ///< parent dof on the support path, -1 at the root
  std::vector<std::int32_t> path_offset_;  ///< per link (+1): range in path_
  std::vector<std::int32_t> path_;         ///< support paths, each bottom-up (descending dofs)

  // Workspace, sized once.
  std::vector<Eigen::Isometry3d> X_WL_;
  std::vector<PairDistance> all_pairs_;
  Eigen::MatrixXd M_, L_;
  Eigen::VectorXd g_;
  Eigen::Matrix3Xd J_x_a_, J_x_b_;
  Eigen::VectorXd J_a_, J_b_;  ///< e^T J_x on the support paths, zero elsewhere between pairs
  Eigen::VectorXd x_a_, x_b_;  ///< L^-T J^T, same
  Eigen::VectorXd tau_coll_;
  std::vector<std::uint32_t> stamp_;  ///< per dof: pair counter, for the union of two paths
  std::uint32_t stamp_now_ = 0;

  core::CycleFrame frame_;  ///< validation, brakes, admittance (31), tau_cmd (32): shared by every pipeline
};

}  // namespace sca::optimized
