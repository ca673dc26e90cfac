#pragma once
// Shared by the benchmark executables: the models under test and the standard workload.
//
// Every executable runs each benchmark once per model, named `<benchmark>/model=<name>`: by
// default every model listed in models/models.txt (the bundled robots), or the one given with
// --sca_model=PATH. --sca_configs=N (default 64) sets the workload size. Both flags go before
// Google Benchmark's own.

#include <sched.h>

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include "sca/model.hpp"

namespace sca::bench {

struct BenchContext {
  Model model;
  std::vector<Eigen::VectorXd> configurations;  ///< standardWorkload(model)
  std::string model_path;
  std::string label;  ///< the `model=` part of the benchmark names
};

/// Parses and removes the --sca_* flags, loads the models and their workloads, then hands the
/// remaining arguments to benchmark::Initialize. Exits with status 2 on a bad flag or model.
const std::vector<BenchContext>& initialize(int* argc, char** argv);
const std::vector<BenchContext>& contexts();

/// The cycle benchmarks' joint velocities, one per workload configuration: seeded normal, sigma
/// 0.3 rad/s (cycle_bench, latency_bench --latency_workload=standard).
std::vector<Eigen::VectorXd> workloadVelocities(const BenchContext& ctx);

/// Registers `name + "/model=" + label` for every model: fn(state, context, args...).
template <class Fn, class... Args>
void registerPerModel(const std::string& name, Fn fn, Args... args) {
  for (const BenchContext& ctx : contexts()) {
    benchmark::RegisterBenchmark((name + "/model=" + ctx.label).c_str(),
                                 [fn, &ctx, args...](benchmark::State& state) { fn(state, ctx, args...); })
        ->Unit(benchmark::kMicrosecond);
  }
}

/// Pins the calling thread to the CPU it runs on for the object's lifetime (then restores its
/// affinity). For the 2-core pipeline, whose worker is pinned to another CPU when it is made:
/// an unpinned benchmark thread can otherwise migrate onto the worker's CPU, and the two then
/// spin against each other on one core.
class PinToCurrentCpu {
 public:
  PinToCurrentCpu();
  ~PinToCurrentCpu();
  PinToCurrentCpu(const PinToCurrentCpu&) = delete;
  PinToCurrentCpu& operator=(const PinToCurrentCpu&) = delete;

 private:
  cpu_set_t saved_;  ///< the previous affinity
  bool pinned_ = false;
};

/// Counters for a benchmark whose iteration is one cycle: ns/cycle.
void setCycleCounters(benchmark::State& state);
/// Counters for a benchmark whose iteration queries `pairs` pairs (the distance half): ns/cycle
/// and ns/pair = ns/cycle / pairs.
void setPairCounters(benchmark::State& state, double pairs);

}  // namespace sca::bench
