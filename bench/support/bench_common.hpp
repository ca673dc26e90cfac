#pragma once
// Shared by the benchmark executables: the model under test and the standard workload.
//
// Every executable takes --sca_model=PATH (default: the bundled models/justin) and
// --sca_configs=N (default 64) before Google Benchmark's own flags.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include "sca/model.hpp"

namespace sca::bench {

struct BenchContext {
  Model model;
  std::vector<Eigen::VectorXd> configurations;  ///< standardWorkload(model)
  std::string model_path;
};

/// Parses and removes the --sca_* flags, loads the model and the workload, then hands the
/// remaining arguments to benchmark::Initialize. Exits with status 2 on a bad flag or model.
const BenchContext& initialize(int* argc, char** argv);
const BenchContext& context();

/// Counters for a benchmark whose iteration is one cycle: ns/cycle.
void setCycleCounters(benchmark::State& state);
/// Counters for a benchmark whose iteration queries `pairs` pairs (the distance half): ns/cycle
/// and ns/pair = ns/cycle / pairs.
void setPairCounters(benchmark::State& state, double pairs);

}  // namespace sca::bench
