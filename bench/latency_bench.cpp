// Latency distribution of the control cycle (issue 11): for every registered pipeline
// implementation, N consecutive cycles (default 100,000) along the workload's entangling motion
// sampled at the model's cycle period (bench/support/trajectory.hpp), each cycle timed on its own
// with steady_clock; then the same with the caches flushed before every cycle (a write over a
// buffer larger than the last-level cache: a cold worst case; default 10,000 cycles, since each
// flush costs about a millisecond); then the code's own cost with the machine's noise taken out:
// P passes (default 7) over one period of the trajectory, each cycle's time the minimum over the
// passes (an interrupt or a neighbour on a shared machine delays a cycle in one pass, rarely in
// all). Prints p50 / p99 / p99.9 / max and writes JSON with the percentiles and a log-spaced
// histogram; scripts/latency_report.py turns it into results/latency.md and results/latency.png.
//
//   latency_bench [--sca_model=PATH] [--latency_cycles=N] [--latency_flush_cycles=N]
//                 [--latency_flush_bytes=B] [--latency_out=FILE.json] [--latency_filter=NAME[,NAME...]]
//                 [--latency_cpu=K]   (pin the cycle thread to CPU K)
//                 [--latency_passes=P]  (0: no minimum-of-passes run)
//                 [--latency_workload=standard]  (instead of the trajectory: the Cycle benchmark's
//                 loop, the standard workload's configurations in turn with seeded q_dot and
//                 reset() before each step; for callgrind: a fixed number of cycles)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <pthread.h>
#include <sched.h>
#include <string>
#include <vector>

#include "sca/pipeline.hpp"
#include "support/bench_common.hpp"
#include "support/trajectory.hpp"

namespace {

struct Run {
  std::string implementation;
  bool flushed = false;
  std::size_t passes = 1;  ///< > 1: each cycle's time is its minimum over this many passes
  std::size_t cycles = 0;
  double p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;  // [ns]
  std::vector<std::size_t> histogram;  // log-spaced bins, see kBin*
  std::size_t brakes = 0, max_force = 0;
};

constexpr double kBinLow = 100.0;    // [ns]
constexpr double kBinHigh = 1e7;     // [ns]
constexpr int kBins = 250;

int binOf(double ns) {
  const double x = std::log(std::max(ns, kBinLow) / kBinLow) / std::log(kBinHigh / kBinLow);
  return std::min(kBins - 1, static_cast<int>(x * kBins));
}

double percentile(std::vector<double>& sorted, double p) {
  const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size()))) - 1;
  return sorted[std::min(k, sorted.size() - 1)];
}

/// The input of cycle k: along the trajectory, or (standard) the workload's configurations in turn
/// with cycle_bench's seeded velocities.
struct Inputs {
  const sca::bench::EntanglingTrajectory* trajectory = nullptr;
  const std::vector<Eigen::VectorXd>* configurations = nullptr;  // standard workload
  std::vector<Eigen::VectorXd> velocities;
  double period = 0.0;
  void sample(std::size_t k, Eigen::VectorXd& q, Eigen::VectorXd& qd) const {
    if (configurations == nullptr) return trajectory->sample(static_cast<double>(k) * period, q, qd);
    q = (*configurations)[k % configurations->size()];
    qd = velocities[k % velocities.size()];
  }
};

/// `cycles` consecutive cycles from k = 0, `passes` times (the pipeline reset before each pass);
/// a cycle's time is its minimum over the passes; brakes and max-force cycles are counted in the
/// first pass.
Run measure(const sca::Model& model, const std::string& implementation, const Inputs& inputs, std::size_t cycles,
            bool flush, std::size_t passes, std::vector<unsigned char>& flush_buffer) {
  sca::PipelineOptions options;
  options.implementation = implementation;
  const auto pipeline = sca::makePipeline(model, options);
  sca::CycleOutput out = pipeline->makeOutput();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof()), qd = q;  // the input's views read these
  const sca::CycleInput in{q, qd};
  std::vector<double> ns(cycles, std::numeric_limits<double>::infinity());
  Run run;
  run.implementation = implementation;
  run.flushed = flush;
  run.passes = passes;
  run.cycles = cycles;
  // Warm-up: one trajectory second, untimed.
  for (std::size_t k = 0; k < 1000; ++k) {
    inputs.sample(k, q, qd);
    if (inputs.configurations != nullptr) pipeline->reset();
    pipeline->step(in, out);
  }
  unsigned char sink = 0;
  for (std::size_t pass = 0; pass < passes; ++pass) {
    pipeline->reset();
    for (std::size_t k = 0; k < cycles; ++k) {
      inputs.sample(k, q, qd);
      if (inputs.configurations != nullptr) pipeline->reset();
      if (flush) {
        for (std::size_t b = 0; b < flush_buffer.size(); b += 64) flush_buffer[b] = static_cast<unsigned char>(k + b);
        sink ^= flush_buffer[k % flush_buffer.size()];
      }
      const auto t0 = std::chrono::steady_clock::now();
      const sca::CycleMode mode = pipeline->step(in, out);
      const auto t1 = std::chrono::steady_clock::now();
      ns[k] = std::min(ns[k], std::chrono::duration<double, std::nano>(t1 - t0).count());
      if (mode == sca::CycleMode::kBrakesEngaged) {
        run.brakes += pass == 0;
        pipeline->reset();  // keep measuring the full cycle (a latched brake would short-cut it)
      }
      run.max_force += pass == 0 && mode == sca::CycleMode::kMaxForce;
    }
  }
  benchmark::DoNotOptimize(sink);
  run.histogram.assign(kBins, 0);
  double sum = 0;
  for (const double v : ns) {
    ++run.histogram[binOf(v)];
    sum += v;
  }
  std::sort(ns.begin(), ns.end());
  run.p50 = percentile(ns, 0.5);
  run.p90 = percentile(ns, 0.9);
  run.p99 = percentile(ns, 0.99);
  run.p999 = percentile(ns, 0.999);
  run.max = ns.back();
  run.mean = sum / static_cast<double>(ns.size());
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t cycles = 100'000, flush_cycles = 10'000, flush_bytes = 64u << 20, passes = 7;
  std::string out_path, filter, workload = "trajectory";
  int cpu = -1;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    auto value = [&](const char* key) -> const char* {
      const std::size_t n = std::strlen(key);
      return std::strncmp(a, key, n) == 0 ? a + n : nullptr;
    };
    if (const char* v = value("--latency_cycles=")) cycles = std::strtoul(v, nullptr, 10);
    else if (const char* v = value("--latency_flush_cycles=")) flush_cycles = std::strtoul(v, nullptr, 10);
    else if (const char* v = value("--latency_flush_bytes=")) flush_bytes = std::strtoul(v, nullptr, 10);
    else if (const char* v = value("--latency_out=")) out_path = v;
    else if (const char* v = value("--latency_filter=")) filter = v;
    else if (const char* v = value("--latency_cpu=")) cpu = std::atoi(v);
    else if (const char* v = value("--latency_passes=")) passes = std::strtoul(v, nullptr, 10);
    else if (const char* v = value("--latency_workload=")) workload = v;
    else argv[kept++] = argv[i];
  }
  argc = kept;
  if (cycles == 0) {
    std::cerr << argv[0] << ": --latency_cycles needs a positive number\n";
    return 2;
  }
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (pthread_setaffinity_np(pthread_self(), sizeof(set), &set) != 0)
      std::cerr << argv[0] << ": cannot pin to CPU " << cpu << " (running unpinned)\n";
  }
  // The standard workload: the first model of the list (the Justin-like model unless --sca_model).
  const sca::bench::BenchContext& ctx = sca::bench::initialize(&argc, argv).front();
  if (workload != "trajectory" && workload != "standard") {
    std::cerr << argv[0] << ": --latency_workload is trajectory or standard, not '" << workload << "'\n";
    return 2;
  }
  const sca::bench::EntanglingTrajectory trajectory(ctx.model);
  Inputs inputs;
  inputs.trajectory = &trajectory;
  inputs.period = ctx.model.params.cycle_period;
  if (workload == "standard") {
    inputs.configurations = &ctx.configurations;
    inputs.velocities = sca::bench::workloadVelocities(ctx);  // cycle_bench's
  }
  std::vector<unsigned char> flush_buffer(std::max<std::size_t>(flush_bytes, 64));
  // One trajectory period in cycles, for the minimum-of-passes run.
  const auto period_cycles = static_cast<std::size_t>(
      std::llround(sca::bench::EntanglingTrajectory::kPeriod / ctx.model.params.cycle_period));
  struct Series {
    bool flush;
    std::size_t cycles, passes;
  };
  std::vector<Run> runs;
  for (const Series& series : {Series{false, cycles, 1}, Series{true, flush_cycles, 1}, Series{false, period_cycles, passes}}) {
    if (series.cycles == 0 || series.passes == 0) continue;
    for (const auto& p : sca::pipelineImplementations()) {
      if (!filter.empty() && ("," + filter + ",").find("," + p.name + ",") == std::string::npos) continue;
      runs.push_back(measure(ctx.model, p.name, inputs, series.cycles, series.flush, series.passes, flush_buffer));
      const Run& r = runs.back();
      const std::string condition = r.passes > 1 ? "min of " + std::to_string(r.passes) : r.flushed ? "flushed" : "warm";
      std::printf("%-18s %-9s %7zu cycles  p50 %8.0f ns  p99 %8.0f ns  p99.9 %8.0f ns  max %9.0f ns  (brakes %zu)\n",
                  r.implementation.c_str(), condition.c_str(), r.cycles, r.p50, r.p99, r.p999, r.max, r.brakes);
      std::fflush(stdout);
    }
  }
  if (!out_path.empty()) {
    std::ofstream f(out_path);
    f << "{\n  \"model\": \"" << ctx.model.name << "\", \"model_path\": \"" << ctx.model_path << "\", \"workload\": \""
      << workload << "\",\n"
      << "  \"checked_pairs\": " << ctx.model.checked_pairs.size() << ", \"dof\": " << ctx.model.dof()
      << ", \"cycle_period_s\": " << ctx.model.params.cycle_period << ", \"flush_bytes\": " << flush_buffer.size()
      << ",\n  \"histogram\": {\"low_ns\": " << kBinLow << ", \"high_ns\": " << kBinHigh << ", \"bins\": " << kBins
      << ", \"spacing\": \"log\"},\n  \"runs\": [\n";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const Run& r = runs[i];
      f << "    {\"implementation\": \"" << r.implementation << "\", \"flushed\": " << (r.flushed ? "true" : "false")
        << ", \"passes\": " << r.passes << ", \"cycles\": " << r.cycles << ", \"p50_ns\": " << r.p50 << ", \"p90_ns\": " << r.p90
        << ", \"p99_ns\": " << r.p99 << ", \"p999_ns\": " << r.p999 << ", \"max_ns\": " << r.max
        << ", \"mean_ns\": " << r.mean << ", \"brakes\": " << r.brakes << ", \"max_force\": " << r.max_force
        << ", \"histogram\": [";
      for (int b = 0; b < kBins; ++b) f << (b ? "," : "") << r.histogram[b];
      f << "]}" << (i + 1 < runs.size() ? "," : "") << "\n";
    }
    f << "  ]\n}\n";
  }
  return 0;
}
