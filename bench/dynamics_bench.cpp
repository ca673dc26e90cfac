// Dynamics/<backend>: computeLinkPoses (2) + setConfiguration + massMatrix (18) + gravityTorques (32) on the standard
// workload's configurations (bench_common), for every registered dynamics backend, in one run.
// Jacobians/<backend>: computeLinkPoses + setConfiguration + one point Jacobian (19) per link.
#include <memory>
#include <string>
#include <vector>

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

}  // namespace

int main(int argc, char** argv) {
  sca::bench::initialize(&argc, argv);
  for (const auto& b : sca::dynamicsBackends())
    sca::bench::registerPerModel("Dynamics/" + b.name, massAndGravity, b.name);
  for (const auto& b : sca::dynamicsBackends())
    sca::bench::registerPerModel("Jacobians/" + b.name, jacobians, b.name);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
