#include "support/bench_common.hpp"

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>

#include "sca/model_io.hpp"
#include "sca/workload.hpp"

namespace sca::bench {
namespace {
std::unique_ptr<BenchContext> g_context;
}

const BenchContext& initialize(int* argc, char** argv) {
  std::string model_path = std::string(SCA_SOURCE_DIR) + "/models/justin";
  std::size_t count = 64;
  int out = 1;
  for (int i = 1; i < *argc; ++i) {
    const char* a = argv[i];
    if (std::strncmp(a, "--sca_model=", 12) == 0) {
      model_path = a + 12;
    } else if (std::strncmp(a, "--sca_configs=", 14) == 0) {
      count = std::strtoul(a + 14, nullptr, 10);
      if (count == 0) {
        std::cerr << argv[0] << ": --sca_configs needs a positive number\n";
        std::exit(2);
      }
    } else {
      argv[out++] = argv[i];
    }
  }
  *argc = out;
  try {
    g_context = std::make_unique<BenchContext>();
    g_context->model = loadModel(model_path);
    g_context->model_path = model_path;
    WorkloadOptions options;
    options.count = count;
    g_context->configurations = standardWorkload(g_context->model, options);
  } catch (const std::exception& e) {
    std::cerr << argv[0] << ": " << e.what() << "\n";
    std::exit(2);
  }
  benchmark::AddCustomContext("sca_model", g_context->model.name + " (" + model_path + ")");
  benchmark::AddCustomContext("sca_checked_pairs", std::to_string(g_context->model.checked_pairs.size()));
  benchmark::AddCustomContext("sca_configurations", std::to_string(count));
  benchmark::Initialize(argc, argv);
  return *g_context;
}

const BenchContext& context() { return *g_context; }

void setCycleCounters(benchmark::State& state) {
  using benchmark::Counter;
  state.counters["ns/cycle"] = Counter(1e-9, Counter::kIsIterationInvariantRate | Counter::kInvert);
}

void setPairCounters(benchmark::State& state, double pairs) {
  using benchmark::Counter;
  setCycleCounters(state);
  state.counters["ns/pair"] = Counter(pairs * 1e-9, Counter::kIsIterationInvariantRate | Counter::kInvert);
}

}  // namespace sca::bench
