#include "support/bench_common.hpp"

#include <pthread.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "sca/model_io.hpp"
#include "sca/workload.hpp"

namespace sca::bench {
namespace {

std::vector<BenchContext> g_contexts;

/// The directories listed in models/models.txt ('#' comments, one name a line).
std::vector<std::string> bundledModelPaths() {
  const std::filesystem::path models = std::filesystem::path(SCA_SOURCE_DIR) / "models";
  std::ifstream in(models / "models.txt");
  std::vector<std::string> paths;
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find('#'));
    const auto first = line.find_first_not_of(" \t\r"), last = line.find_last_not_of(" \t\r");
    if (first != std::string::npos) paths.push_back((models / line.substr(first, last - first + 1)).string());
  }
  return paths;
}

}  // namespace

const std::vector<BenchContext>& initialize(int* argc, char** argv) {
  std::vector<std::string> model_paths;
  std::size_t count = 64;
  int out = 1;
  for (int i = 1; i < *argc; ++i) {
    const char* a = argv[i];
    if (std::strncmp(a, "--sca_model=", 12) == 0) {
      model_paths.push_back(a + 12);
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
  if (model_paths.empty()) model_paths = bundledModelPaths();
  if (model_paths.empty()) {
    std::cerr << argv[0] << ": no models (models/models.txt is empty or missing; give --sca_model=PATH)\n";
    std::exit(2);
  }
  std::string names, pairs;
  for (const std::string& path : model_paths) {
    try {
      BenchContext ctx;
      ctx.model = loadModel(path);
      ctx.model_path = path;
      const std::filesystem::path p(path);
      ctx.label = (std::filesystem::is_directory(p) ? p.filename() : p.stem()).string();  // unique, unlike robot names
      WorkloadOptions options;
      options.count = count;
      ctx.configurations = standardWorkload(ctx.model, options);
      names += (names.empty() ? "" : ", ") + ctx.label + " (" + path + ")";
      pairs += (pairs.empty() ? "" : ", ") + ctx.label + " " + std::to_string(ctx.model.checked_pairs.size());
      g_contexts.push_back(std::move(ctx));
    } catch (const std::exception& e) {
      std::cerr << argv[0] << ": " << e.what() << "\n";
      std::exit(2);
    }
  }
  benchmark::AddCustomContext("sca_models", names);
  benchmark::AddCustomContext("sca_checked_pairs", pairs);
  benchmark::AddCustomContext("sca_configurations", std::to_string(count));
  benchmark::Initialize(argc, argv);
  return g_contexts;
}

const std::vector<BenchContext>& contexts() { return g_contexts; }

PinToCurrentCpu::PinToCurrentCpu() {
  if (pthread_getaffinity_np(pthread_self(), sizeof(saved_), &saved_) != 0) return;
  const int cpu = sched_getcpu();
  if (cpu < 0) return;
  cpu_set_t here;
  CPU_ZERO(&here);
  CPU_SET(cpu, &here);
  pinned_ = pthread_setaffinity_np(pthread_self(), sizeof(here), &here) == 0;
}

PinToCurrentCpu::~PinToCurrentCpu() {
  if (pinned_) pthread_setaffinity_np(pthread_self(), sizeof(saved_), &saved_);
}

std::vector<Eigen::VectorXd> workloadVelocities(const BenchContext& ctx) {
  std::mt19937 rng(250);
  std::normal_distribution<double> speed(0.0, 0.3);
  std::vector<Eigen::VectorXd> velocities;
  for (std::size_t c = 0; c < ctx.configurations.size(); ++c)
    velocities.push_back(Eigen::VectorXd::NullaryExpr(ctx.model.dof(), [&] { return speed(rng); }));
  return velocities;
}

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
