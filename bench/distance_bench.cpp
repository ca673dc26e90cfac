// Distance/<backend>: the distance half of one cycle (steps 1-5: forward kinematics, every
// checked pair's distance, the n_p closest with link-frame contact points) on the standard
// workload, for every registered distance backend, in one run.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "sca/distance.hpp"
#include "sca/kinematics.hpp"
#include "support/bench_common.hpp"

namespace {

void distanceCycle(benchmark::State& state, const sca::bench::BenchContext& ctx, const std::string& backend_name) {
  const sca::Model& model = ctx.model;
  std::unique_ptr<sca::DistanceBackend> backend;
  try {
    backend = sca::makeDistanceBackend(backend_name, model);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  std::vector<Eigen::Isometry3d> X_WL(model.kinematics.links.size());
  std::vector<sca::PairDistance> all(model.checked_pairs.size());
  std::vector<sca::ContactPair> closest(static_cast<std::size_t>(model.params.n_p));
  std::size_t k = 0;
  for (auto _ : state) {
    const Eigen::VectorXd& q = ctx.configurations[k++ % ctx.configurations.size()];
    sca::computeLinkPoses(model, q, X_WL);
    backend->computeDistances(X_WL, all);
    const std::size_t n = sca::selectClosestPairs(model, all, X_WL, closest.size(), closest);
    benchmark::DoNotOptimize(n);
    benchmark::ClobberMemory();
  }
  sca::bench::setPairCounters(state, static_cast<double>(model.checked_pairs.size()));
}

}  // namespace

int main(int argc, char** argv) {
  sca::bench::initialize(&argc, argv);
  for (const auto& b : sca::distanceBackends()) {
    sca::bench::registerPerModel("Distance/" + b.name, distanceCycle, b.name);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
