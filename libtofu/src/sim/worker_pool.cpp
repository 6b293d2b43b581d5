#include "sim/worker_pool.h"

#include <algorithm>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace tofu {
namespace {
inline void pause() {
#if defined(__x86_64__)
  _mm_pause();
#endif
}

constexpr uint64_t kPartMask = 0xffffffffull;

// Waits until done(): spins for `spin`, then yields the core until `yield`
// has passed; true if done() came true in that time.
template <class Done>
bool wait_briefly(Done done, std::chrono::microseconds spin, std::chrono::microseconds yield) {
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (done()) return true;
      pause();
    }
    const auto waited = std::chrono::steady_clock::now() - start;
    if (waited >= yield) return done();
    if (waited >= spin) std::this_thread::yield();
  }
}
}  // namespace

WorkerPool::WorkerPool(unsigned threads, const HostTasks& host)
    : threads_(std::max(1u, threads)), parts_(threads_ * kPartsPerThread), host_(host) {
  ticket_.store(parts_, std::memory_order_relaxed);  // run 0: every part claimed
  if (host_.enqueue) return;
  for (unsigned t = 1; t < threads_; ++t) workers_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  stop_.store(true, std::memory_order_seq_cst);
  {
    std::lock_guard<std::mutex> lock(mutex_);
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkerPool::run_parts() {
  uint64_t t = ticket_.load(std::memory_order_acquire);
  while ((t & kPartMask) < parts_) {
    if (!ticket_.compare_exchange_weak(t, t + 1, std::memory_order_acq_rel, std::memory_order_acquire)) continue;
    // A part of this run is claimed and not yet finished, so the run (and
    // job_, context_) cannot have moved on.
    job_(context_, unsigned(t & kPartMask), parts_);
    finished_.fetch_add(1, std::memory_order_acq_rel);
    t = ticket_.load(std::memory_order_acquire);
  }
}

void WorkerPool::host_task(void* pool) { static_cast<WorkerPool*>(pool)->run_parts(); }

void WorkerPool::run(Job job, void* context) {
  job_ = job;
  context_ = context;
  finished_.store(0, std::memory_order_relaxed);
  const uint64_t run = (ticket_.load(std::memory_order_relaxed) >> 32) + 1;
  ticket_.store(run << 32, std::memory_order_seq_cst);  // publishes job_ and context_
  if (host_.enqueue) {
    void* tasks[kMaxThreads];
    for (unsigned t = 1; t < threads_; ++t) tasks[t] = host_.enqueue(host_task, this, host_.context);
    run_parts();
    // NULL: the host ran the task within enqueue_task.
    for (unsigned t = 1; t < threads_; ++t)
      if (tasks[t]) host_.finish(tasks[t], host_.context);
  } else {
    if (sleepers_.load(std::memory_order_seq_cst) > 0) {
      { std::lock_guard<std::mutex> lock(mutex_); }
      wake_.notify_all();
    }
    run_parts();
  }
  // Only parts that another thread claimed and is running are left: wait
  // for them without sleeping (a worker that was descheduled holding one
  // gets the core back sooner when this thread yields).
  while (finished_.load(std::memory_order_acquire) < parts_)
    wait_briefly([this] { return finished_.load(std::memory_order_acquire) == parts_; }, kSpinTime, kYieldTime);
}

void WorkerPool::work() {
  const auto has_work = [this] {
    return (ticket_.load(std::memory_order_seq_cst) & kPartMask) < parts_ || stop_.load(std::memory_order_seq_cst);
  };
  for (;;) {
    if (!wait_briefly(has_work, kSpinTime, kYieldTime)) {
      std::unique_lock<std::mutex> lock(mutex_);
      sleepers_.fetch_add(1, std::memory_order_seq_cst);
      wake_.wait(lock, has_work);
      sleepers_.fetch_sub(1, std::memory_order_relaxed);
    }
    if (stop_.load(std::memory_order_relaxed)) return;
    run_parts();
  }
}

}  // namespace tofu
