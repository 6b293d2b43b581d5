// The threads a world's tick may share its spring and node passes with
// (tofu_world_def.threads). The work is cut into fixed parts that do not
// depend on how many threads there are, so the results do not either.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace tofu {

// tofu_world_def.threads at most.
constexpr unsigned kMaxThreads = 64;
// A world runs on at most one thread per this many springs: below that the
// waking and waiting cost more than the share of the work saves.
constexpr size_t kSpringsPerThread = 16384;

class WorkerPool {
 public:
  using Job = void (*)(void* context, unsigned part, unsigned parts);

  // threads - 1 workers; the caller of run() is the first thread.
  explicit WorkerPool(unsigned threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  unsigned threads() const { return unsigned(workers_.size()) + 1; }
  // job(context, part, threads()) for every part, part 0 on this thread;
  // returns when all are done.
  void run(Job job, void* context);

 private:
  void work(unsigned part);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  // How long a thread spins for the next job (or the end of one) before it
  // sleeps: waking a sleeping thread takes tens to hundreds of microseconds
  // on a VM, more than a pass of a mid-size mesh; spinning through the
  // tick's serial part keeps the worker ready for the next pass. Between
  // ticks of a 1 kHz loop it then sleeps, giving the core back.
  static constexpr std::chrono::microseconds kSpinTime{500};
  std::atomic<uint64_t> generation_{0};
  std::atomic<unsigned> pending_{0};
  std::atomic<bool> stop_{false};
  Job job_ = nullptr;  // published by generation_
  void* context_ = nullptr;
};

}  // namespace tofu
