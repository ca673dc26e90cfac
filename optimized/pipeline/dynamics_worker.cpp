// The 2-core hand-off of Pipeline "optimized-2core" (see dynamics_worker.hpp).
#include "optimized/pipeline/dynamics_worker.hpp"

#include <pthread.h>
#include <sched.h>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define SCA_CPU_RELAX() _mm_pause()
#else
#define SCA_CPU_RELAX() ((void)0)
#endif

namespace sca::optimized {

static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "the hand-off must not take a lock");

namespace {
/// An allowed CPU other than the caller's, or -1.
int otherCpu() {
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof(allowed), &allowed) != 0) return -1;
  const int here = sched_getcpu();
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &allowed) && c != here) return c;
  return -1;
}
}  // namespace

DynamicsWorker::DynamicsWorker(std::function<void()> job) : job_(std::move(job)), cpu_(otherCpu()) {
  thread_ = std::thread([this] { run(); });
  if (cpu_ >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu_, &set);
    if (pthread_setaffinity_np(thread_.native_handle(), sizeof(set), &set) != 0) cpu_ = -1;
  }
}

DynamicsWorker::~DynamicsWorker() {
  stop_.store(true, std::memory_order_release);
  thread_.join();
}

void DynamicsWorker::start() { requested_.store(++sequence_, std::memory_order_release); }

void DynamicsWorker::wait() {
  while (finished_.load(std::memory_order_acquire) != sequence_) SCA_CPU_RELAX();
}

void DynamicsWorker::run() {
  std::uint64_t done = 0;
  std::uint32_t spins = 0;
  while (!stop_.load(std::memory_order_acquire)) {
    if (requested_.load(std::memory_order_acquire) == done) {
      SCA_CPU_RELAX();
      if (++spins % 4096 == 0) std::this_thread::yield();
      continue;
    }
    spins = 0;
    job_();
    finished_.store(++done, std::memory_order_release);
  }
}

}  // namespace sca::optimized
