// CycleInput takes views of the caller's vectors: the README's per-cycle example allocates
// nothing, with a VectorXd the controller owns and with a Map over its own fixed buffer; and
// debug builds check the documented preconditions of step() and computeDistances.
#include <array>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "sca/distance.hpp"
#include "sca/model_io.hpp"
#include "sca/pipeline.hpp"
#include "support/test_support.hpp"

namespace sca {
namespace {

const Model& justin() {
  static const Model model = loadModel(test::modelsDir() / "justin");
  return model;
}

PipelineOptions implementation(const char* name) {
  PipelineOptions options;
  options.implementation = name;
  return options;
}

// The README's loop: the controller's q, qd are updated in place every cycle (here from seeded
// configurations), CycleInput{q, qd} is built inside the loop and binds to them without a copy.
TEST(CycleInput, PerCycleExampleAllocatesNothingWithCallerOwnedVectors) {
  const Model& model = justin();
  for (const char* name : {"reference", "optimized"}) {
    auto cycle = makePipeline(model, implementation(name));
    CycleOutput out = cycle->makeOutput();
    std::mt19937 rng(21);
    std::normal_distribution<double> speed(0.0, 0.4);
    std::vector<Eigen::VectorXd> measured_q, measured_qd;
    for (int k = 0; k < 16; ++k) {
      measured_q.push_back(test::randomConfiguration(model, rng));
      measured_qd.push_back(Eigen::VectorXd::NullaryExpr(model.dof(), [&] { return speed(rng); }));
    }
    Eigen::VectorXd q = measured_q[0], qd = measured_qd[0];  // the controller's own state
    cycle->step(CycleInput{q, qd}, out);                     // warm-up
    int braked = 0;
    test::AllocationCounter counter;
    for (std::size_t k = 0; k < measured_q.size(); ++k) {
      q = measured_q[k];  // same size: an in-place copy, no allocation
      qd = measured_qd[k];
      const CycleInput in{q, qd};
      EXPECT_EQ(in.q.data(), q.data()) << "the view must bind to the caller's vector, not a copy";
      braked += cycle->step(in, out) == CycleMode::kBrakesEngaged;
      cycle->reset();
    }
    EXPECT_EQ(counter.count(), 0) << name;
    EXPECT_LT(braked, static_cast<int>(measured_q.size())) << name << ": some cycles must run the field";
  }
}

// A controller that keeps its state in its own fixed buffers (no Eigen vector at all) passes
// them through Eigen::Map; q_r the same way. Same output as with VectorXd, no allocation.
TEST(CycleInput, MapOverTheControllersBufferAllocatesNothingAndMatchesVectors) {
  const Model& model = justin();
  auto cycle = makePipeline(model, implementation("reference"));
  CycleOutput out_map = cycle->makeOutput(), out_vec = cycle->makeOutput();
  std::mt19937 rng(22);
  const Eigen::VectorXd q = test::randomConfiguration(model, rng);
  const Eigen::VectorXd qd = Eigen::VectorXd::Constant(model.dof(), 0.05);
  std::array<double, 64> q_buffer{}, qd_buffer{};
  ASSERT_LE(model.dof(), static_cast<int>(q_buffer.size()));
  for (int i = 0; i < model.dof(); ++i) {
    q_buffer[i] = q[i];
    qd_buffer[i] = qd[i];
  }
  cycle->step(CycleInput{q, qd}, out_vec);
  cycle->reset();
  test::AllocationCounter counter;
  const CycleInput in{Eigen::Map<const Eigen::VectorXd>(q_buffer.data(), model.dof()),
                      Eigen::Map<const Eigen::VectorXd>(qd_buffer.data(), model.dof())};
  EXPECT_EQ(in.q.data(), q_buffer.data());
  cycle->step(in, out_map);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(out_map.mode, out_vec.mode);
  EXPECT_EQ(out_map.n_pairs, out_vec.n_pairs);
  EXPECT_EQ((out_map.tau_coll - out_vec.tau_coll).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((out_map.tau_cmd - out_vec.tau_cmd).cwiseAbs().maxCoeff(), 0.0);
}

// Defaults: q_r empty means "hold"; an explicit q_r view of the wrong size brakes, never reads
// out of bounds.
TEST(CycleInput, DefaultReferencePositionsAreEmptyAndWrongSizesBrake) {
  const Model& model = justin();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof()), qd = Eigen::VectorXd::Zero(model.dof());
  const CycleInput in{q, qd};
  EXPECT_EQ(in.q_r.size(), 0);
  auto cycle = makePipeline(model, implementation("optimized"));
  CycleOutput out = cycle->makeOutput();
  EXPECT_NE(cycle->step(in, out), CycleMode::kBrakesEngaged);
  const Eigen::VectorXd q_r_wrong = Eigen::VectorXd::Zero(model.dofPosition() + 3);
  cycle->reset();
  EXPECT_EQ(cycle->step(CycleInput{q, qd, q_r_wrong}, out), CycleMode::kBrakesEngaged);
  EXPECT_EQ(out.reason, StopReason::kSizeMismatch);
  cycle->reset();
  EXPECT_EQ(cycle->step(CycleInput{q.head(model.dof() - 1), qd}, out), CycleMode::kBrakesEngaged);
  EXPECT_EQ(out.reason, StopReason::kSizeMismatch);
}

#ifndef NDEBUG
// Debug builds check the documented preconditions (pipeline.hpp, distance.hpp); Release builds
// do not pay for them (NDEBUG compiles the checks out, so these tests exist only in debug builds).
TEST(DebugChecksDeathTest, StepRejectsAnInputThatViewsTheOutput) {
  const Model& model = justin();
  auto cycle = makePipeline(model, implementation("reference"));
  CycleOutput out = cycle->makeOutput();
  const Eigen::VectorXd qd = Eigen::VectorXd::Zero(model.dof());
  EXPECT_DEATH(cycle->step(CycleInput{out.tau_cmd, qd}, out), "must not alias CycleOutput");
}

TEST(DebugChecksDeathTest, ComputeDistancesRejectsMisSizedSpans) {
  const Model& model = justin();
  for (const char* name : {"reference", "optimized"}) {
    auto backend = makeDistanceBackend(name, model);
    std::vector<Eigen::Isometry3d> X_WL(model.kinematics.links.size(), Eigen::Isometry3d::Identity());
    std::vector<PairDistance> short_out(model.checked_pairs.size() - 1);
    EXPECT_DEATH(backend->computeDistances(X_WL, short_out), "out.size\\(\\) == checked pairs") << name;
    std::vector<PairDistance> out(model.checked_pairs.size());
    X_WL.pop_back();
    EXPECT_DEATH(backend->computeDistances(X_WL, out), "X_WL.size\\(\\) == links") << name;
  }
}
#endif

}  // namespace
}  // namespace sca
