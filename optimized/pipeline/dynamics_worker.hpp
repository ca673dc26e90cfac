#pragma once
/// @file
/// The second core of Pipeline "optimized-2core": a worker thread, pinned to another CPU than
/// the one that creates it, that runs one job per cycle while the calling thread computes the
/// distance half. Wait-free hand-off through two sequence numbers (each written by one side
/// only, std::atomic, lock-free on every supported target): no lock, no allocation, no system
/// call per cycle. Both sides spin (with a pause instruction) while waiting; the worker yields
/// its time slice every few thousand spins so that an oversubscribed machine still progresses.
/// Where no second CPU can be had (a one-CPU process, or a cpuset that holds only the caller's
/// CPU) there is no thread: start() runs the job inline and wait() returns at once, so the cycle
/// is the one-core cycle instead of two threads spinning against each other on one core.

#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>

namespace sca::optimized {

class DynamicsWorker {
 public:
  /// Starts the thread; `job` runs once per start() on the worker (set-up may allocate).
  explicit DynamicsWorker(std::function<void()> job);
  ~DynamicsWorker();
  DynamicsWorker(const DynamicsWorker&) = delete;
  DynamicsWorker& operator=(const DynamicsWorker&) = delete;

  /// Hands the job to the worker (release: everything written before is visible to it).
  void start();
  /// Waits until the job of the last start() has finished (acquire: its writes are visible).
  void wait();
  /// CPU the worker is pinned to, or -1 where there is no second CPU (the job then runs inline).
  int cpu() const { return cpu_; }

 private:
  void run();

  std::function<void()> job_;
  alignas(64) std::atomic<std::uint64_t> requested_{0};  ///< written by the caller only
  alignas(64) std::atomic<std::uint64_t> finished_{0};   ///< written by the worker only
  alignas(64) std::atomic<bool> stop_{false};
  std::uint64_t sequence_ = 0;
  int cpu_ = -1;
  std::thread thread_;
};

}  // namespace sca::optimized
