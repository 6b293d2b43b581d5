// Servo timing statistics: written by the servo thread only, read at any
// time by other threads, so every field is a relaxed atomic (a reader may
// see a tick half-counted, never a torn number).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>

namespace tofu {

class TimingStats {
 public:
  // 1 us bins up to 20 ms; longer periods land in the last bin (the max is
  // kept exactly).
  static constexpr int kBins = 20000;

  TimingStats() { reset(); }

  void reset() {
    for (auto& b : bins_) b.store(0, std::memory_order_relaxed);
    for (auto* a : {&ticks, &overruns, &missed_periods, &device_errors, &world_errors, &first_ns,
                    &last_ns, &work_sum_ns, &work_max_ns, &jitter_max_ns, &jitter_count})
      a->store(0, std::memory_order_relaxed);
  }

  void add_jitter(int64_t ns) {
    if (ns < 0) ns = -ns;
    int bin = static_cast<int>(std::min<int64_t>(ns / 1000, kBins - 1));
    bump(bins_[bin]);
    bump(jitter_count);
    raise(jitter_max_ns, static_cast<uint64_t>(ns));
  }

  void add_work(int64_t ns) {
    work_sum_ns.store(work_sum_ns.load(std::memory_order_relaxed) + static_cast<uint64_t>(ns),
                      std::memory_order_relaxed);
    raise(work_max_ns, static_cast<uint64_t>(ns));
  }

  // The p-quantile (0..1) of the jitter, us, at bin resolution (bin centre).
  double jitter_quantile_us(double p) const {
    uint64_t total = jitter_count.load(std::memory_order_relaxed);
    if (total == 0) return 0.0;
    uint64_t want = static_cast<uint64_t>(p * static_cast<double>(total - 1)) + 1, seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += bins_[i].load(std::memory_order_relaxed);
      if (seen >= want) return i + 0.5;
    }
    return kBins - 0.5;
  }

  // The one writer bumps with load+store: no locked instruction needed.
  static void bump(std::atomic<uint64_t>& a) {
    a.store(a.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  static void raise(std::atomic<uint64_t>& a, uint64_t v) {
    if (v > a.load(std::memory_order_relaxed)) a.store(v, std::memory_order_relaxed);
  }

  std::atomic<uint64_t> ticks{0}, overruns{0}, missed_periods{0}, device_errors{0},
      world_errors{0};
  std::atomic<uint64_t> first_ns{0}, last_ns{0};  // wake times of first and last tick
  std::atomic<uint64_t> work_sum_ns{0}, work_max_ns{0}, jitter_max_ns{0}, jitter_count{0};

 private:
  std::atomic<uint64_t> bins_[kBins];
};

}  // namespace tofu
