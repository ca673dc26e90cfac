// Dynamics/<backend>: computeLinkPoses (2) + setConfiguration + massMatrix (18) + gravityTorques (32) on the standard
// workload's configurations (bench_common), for every registered dynamics backend, in one run.
// Jacobians/<backend>: computeLinkPoses + setConfiguration + one point Jacobian (19) per link.
// DynamicsFactored/<impl>: exactly M (18) + its factorization + g (32) from link poses computed
// once per configuration outside the timed region (no kinematics, no dense copy of M), issue 11's
// "<= 2 us" stage. reference: setConfiguration + massMatrix + Eigen LLT + gravityTorques;
// optimized: setConfiguration (TreeDynamics::update: CRBA, tree-sparse L^T L, g in one pass) +
// gravityTorques.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "sca/dynamics.hpp"
#include "sca/kinematics.hpp"
#include "support/bench_common.hpp"

namespace {

std::unique_ptr<sca::DynamicsBackend> make(benchmark::State& state, const sca::Model& model, const std::string& name) {
  try {
    return sca::makeDynamicsBackend(name, model);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

void setDofCounters(benchmark::State& state, double dof) {
  state.counters["dof"] = dof;
  state.counters["configs/s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

void massAndGravity(benchmark::State& state, const sca::bench::BenchContext& ctx, const std::string& backend_name) {
  const auto n = ctx.model.dof();
  auto backend = make(state, ctx.model, backend_name);
  if (!backend) return;
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd g(n);
  std::vector<Eigen::Isometry3d> X_WL(ctx.model.kinematics.links.size());
  std::size_t k = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& q = ctx.configurations[k++ % ctx.configurations.size()];
    sca::setDynamicsConfiguration(ctx.model, q, X_WL, *backend);  // (2): the cycle's kinematics, for every backend
    backend->massMatrix(M);
    backend->gravityTorques(g);
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(g.data());
    benchmark::ClobberMemory();
  }
  setDofCounters(state, n);
}

void jacobians(benchmark::State& state, const sca::bench::BenchContext& ctx, const std::string& backend_name) {
  const auto n = ctx.model.dof();
  const auto links = static_cast<sca::LinkIndex>(ctx.model.kinematics.links.size());
  auto backend = make(state, ctx.model, backend_name);
  if (!backend) return;
  Eigen::Matrix3Xd J(3, n);
  const Eigen::Vector3d p_L(0.01, 0.02, 0.03);
  std::vector<Eigen::Isometry3d> X_WL(ctx.model.kinematics.links.size());
  std::size_t k = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& q = ctx.configurations[k++ % ctx.configurations.size()];
    sca::setDynamicsConfiguration(ctx.model, q, X_WL, *backend);
    for (sca::LinkIndex l = 0; l < links; ++l) {
      backend->pointJacobian(l, p_L, J);
      benchmark::DoNotOptimize(J.data());
    }
    benchmark::ClobberMemory();
  }
  setDofCounters(state, n);
  state.counters["ns/jacobian"] = benchmark::Counter(links * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// The link poses of every workload configuration, computed once (outside the timed region).
std::vector<std::vector<Eigen::Isometry3d>> workloadPoses(const sca::bench::BenchContext& ctx) {
  std::vector<std::vector<Eigen::Isometry3d>> poses(ctx.configurations.size(),
                                                    std::vector<Eigen::Isometry3d>(ctx.model.kinematics.links.size()));
  for (std::size_t k = 0; k < poses.size(); ++k) sca::computeLinkPoses(ctx.model, ctx.configurations[k], poses[k]);
  return poses;
}

void factoredMassAndGravity(benchmark::State& state, const sca::bench::BenchContext& ctx, const std::string& impl) {
  const auto n = ctx.model.dof();
  auto backend = make(state, ctx.model, impl);
  if (!backend) return;
  const auto poses = workloadPoses(ctx);
  const bool dense = impl != "optimized";  // the optimized backend factors inside setConfiguration
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd g(n);
  Eigen::LLT<Eigen::MatrixXd> llt(n);
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t c = k++ % poses.size();
    backend->setConfiguration(ctx.configurations[c], poses[c]);
    if (dense) {
      backend->massMatrix(M);
      llt.compute(M);
      benchmark::DoNotOptimize(llt.matrixLLT().data());
    }
    backend->gravityTorques(g);
    benchmark::DoNotOptimize(g.data());
    benchmark::ClobberMemory();
  }
  setDofCounters(state, n);
}

}  // namespace

int main(int argc, char** argv) {
  sca::bench::initialize(&argc, argv);
  for (const auto& b : sca::dynamicsBackends())
    sca::bench::registerPerModel("Dynamics/" + b.name, massAndGravity, b.name);
  for (const auto& b : sca::dynamicsBackends())
    sca::bench::registerPerModel("Jacobians/" + b.name, jacobians, b.name);
  for (const char* impl : {"reference", "optimized"})
    sca::bench::registerPerModel(std::string("DynamicsFactored/") + impl, factoredMassAndGravity, std::string(impl));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
