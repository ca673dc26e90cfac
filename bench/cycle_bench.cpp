// Cycle/<implementation>: one whole control cycle (steps 1-12 of DESIGN.md: kinematics,
// distances of every checked pair, the n_p closest, dynamics, fields, damping, admittance,
// commanded torques, emergency logic) on the standard workload, for every registered pipeline
// implementation with the reference backends, in one run. Target on the robot: <= 250 us.
//
// Velocities: a fixed, seeded q_dot per configuration (normal, sigma 0.3 rad/s), so that the
// damping and energy terms are exercised. reset() before each step keeps a braked configuration
// from latching the next ones (reset is a few stores; the brake path computes the full cycle).
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "sca/pipeline.hpp"
#include "support/bench_common.hpp"

namespace {

void cycle(benchmark::State& state, const std::string& implementation) {
  const sca::bench::BenchContext& ctx = sca::bench::context();
  const sca::Model& model = ctx.model;
  std::unique_ptr<sca::Pipeline> pipeline;
  try {
    sca::PipelineOptions options;
    options.implementation = implementation;
    pipeline = sca::makePipeline(model, options);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  std::vector<sca::CycleInput> inputs;
  std::mt19937 rng(250);
  std::normal_distribution<double> speed(0.0, 0.3);
  for (const Eigen::VectorXd& q : ctx.configurations) {
    sca::CycleInput in;
    in.q = q;
    in.qd = Eigen::VectorXd::NullaryExpr(model.dof(), [&] { return speed(rng); });
    inputs.push_back(std::move(in));
  }
  sca::CycleOutput out = pipeline->makeOutput();
  std::size_t k = 0;
  for (auto _ : state) {
    pipeline->reset();
    sca::CycleMode mode = pipeline->step(inputs[k++ % inputs.size()], out);
    benchmark::DoNotOptimize(mode);
    benchmark::ClobberMemory();
  }
  sca::bench::setPairCounters(state, static_cast<double>(model.checked_pairs.size()));
  state.counters["n_p"] = static_cast<double>(out.pairs.size());
}

}  // namespace

int main(int argc, char** argv) {
  sca::bench::initialize(&argc, argv);
  for (const auto& p : sca::pipelineImplementations()) {
    benchmark::RegisterBenchmark(("Cycle/" + p.name).c_str(), cycle, p.name)->Unit(benchmark::kMicrosecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
