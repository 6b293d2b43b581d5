// The threads a world's tick may share its spring and node passes with
// (tofu_world_def.threads): the internal pool, or a host's task system
// (tofu_world_def.enqueue_task / finish_task). The work is cut into fixed
// parts that do not depend on how many threads there are, so the results
// do not either.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "tofu/tofu.h"

namespace tofu {

// tofu_world_def.threads at most.
constexpr unsigned kMaxThreads = 64;
// A world runs on at most one thread per this many springs: below that the
// waking and waiting cost more than the share of the work saves.
constexpr size_t kSpringsPerThread = 16384;
// A run cuts its work into this many parts per thread, which the threads
// claim one at a time (as Box2D v3's b2ParallelFor cuts into blocks): a
// thread that the machine descheduled, or that wakes late, delays the run
// by the part it holds at most, and the others take the rest.
constexpr unsigned kPartsPerThread = 4;
constexpr unsigned kMaxParts = kMaxThreads * kPartsPerThread;

// A host's task system: tofu_world_def's callbacks, both set or both NULL.
struct HostTasks {
  tofu_enqueue_task_fn* enqueue = nullptr;
  tofu_finish_task_fn* finish = nullptr;
  void* context = nullptr;
};

class WorkerPool {
 public:
  using Job = void (*)(void* context, unsigned part, unsigned parts);

  // threads - 1 helpers, the caller of run() the first thread: the pool's
  // own workers, or (host.enqueue set) tasks of the host's system.
  WorkerPool(unsigned threads, const HostTasks& host);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  unsigned threads() const { return threads_; }
  // The parts a run cuts its work into (kPartsPerThread per thread).
  unsigned parts() const { return parts_; }
  // job(context, part, parts()) once for every part, on whichever thread
  // claims it first, the caller among them; returns when all are done.
  void run(Job job, void* context);

 private:
  // Claims and runs parts of the current run until none is left.
  void run_parts();
  void work();
  static void host_task(void* pool);

  unsigned threads_, parts_;
  HostTasks host_;
  std::vector<std::thread> workers_;
  // The run's number (high 32 bits) and its next unclaimed part (low 32):
  // one word, so that a claim is of this run's parts or of none.
  std::atomic<uint64_t> ticket_;
  std::atomic<unsigned> finished_{0};  // parts of this run done
  Job job_ = nullptr;                  // published by ticket_
  void* context_ = nullptr;
  // Sleeping workers, woken by run() only when there are some.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<unsigned> sleepers_{0};
  std::atomic<bool> stop_{false};
  // How long a worker waits for the next run before it sleeps: spinning
  // keeps it ready through the tick's serial part (contacts, guard) for the
  // next pass; yielding after the first stretch gives the core to whoever
  // else the host runs (the caller itself, on a loaded machine). Between
  // ticks of a 1 kHz loop it then sleeps, and since the caller no longer
  // waits for it to wake (it claims every part itself if need be), waking
  // late costs the run nothing.
  static constexpr std::chrono::microseconds kSpinTime{50};
  static constexpr std::chrono::microseconds kYieldTime{500};
};

}  // namespace tofu
