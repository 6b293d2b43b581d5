// Servo timing statistics: written by the servo thread only, read at any
// time by other threads, so every field is a relaxed atomic (a reader may
// see a tick half-counted, never a torn number).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>

namespace tofu {

// The one writer bumps with load+store: no locked instruction needed.
inline void bump_relaxed(std::atomic<uint64_t>& a) {
  a.store(a.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
}

// Durations in 1 us bins up to kBins us; longer ones land in the last bin.
template <int kBins>
class MicrosecondHistogram {
 public:
  void reset() {
    for (auto& b : bins_) b.store(0, std::memory_order_relaxed);
    count_.store(0, std::memory_order_relaxed);
  }
  void add(int64_t ns) {
    const int bin = static_cast<int>(std::min<int64_t>(ns / 1000, kBins - 1));
    bump_relaxed(bins_[bin]);
    bump_relaxed(count_);
  }
  // The p-quantile (0..1), us, at bin resolution (bin centre); 0 when empty.
  double quantile_us(double p) const {
    const uint64_t total = count_.load(std::memory_order_relaxed);
    if (total == 0) return 0.0;
    const uint64_t want = static_cast<uint64_t>(p * static_cast<double>(total - 1)) + 1;
    uint64_t seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += bins_[i].load(std::memory_order_relaxed);
      if (seen >= want) return i + 0.5;
    }
    return kBins - 0.5;
  }

 private:
  std::atomic<uint64_t> bins_[kBins];
  std::atomic<uint64_t> count_{0};
};

class TimingStats {
 public:
  TimingStats() { reset(); }

  void reset() {
    jitter_.reset();
    work_.reset();
    for (auto* a : {&ticks, &overruns, &missed_periods, &device_errors, &world_errors, &first_ns,
                    &last_ns, &work_sum_ns, &work_max_ns, &jitter_max_ns})
      a->store(0, std::memory_order_relaxed);
  }

  void add_jitter(int64_t ns) {
    if (ns < 0) ns = -ns;
    jitter_.add(ns);
    raise(jitter_max_ns, static_cast<uint64_t>(ns));
  }

  void add_work(int64_t ns) {
    work_sum_ns.store(work_sum_ns.load(std::memory_order_relaxed) + static_cast<uint64_t>(ns),
                      std::memory_order_relaxed);
    work_.add(ns);
    raise(work_max_ns, static_cast<uint64_t>(ns));
  }

  // The p-quantile (0..1) of the jitter and of the work per tick, us.
  double jitter_quantile_us(double p) const { return jitter_.quantile_us(p); }
  double work_quantile_us(double p) const { return work_.quantile_us(p); }

  static void bump(std::atomic<uint64_t>& a) { bump_relaxed(a); }
  static void raise(std::atomic<uint64_t>& a, uint64_t v) {
    if (v > a.load(std::memory_order_relaxed)) a.store(v, std::memory_order_relaxed);
  }

  std::atomic<uint64_t> ticks{0}, overruns{0}, missed_periods{0}, device_errors{0},
      world_errors{0};
  std::atomic<uint64_t> first_ns{0}, last_ns{0};  // wake times of first and last tick
  std::atomic<uint64_t> work_sum_ns{0}, work_max_ns{0}, jitter_max_ns{0};

 private:
  MicrosecondHistogram<20000> jitter_;  // periods up to 20 ms (the max is kept exactly)
  MicrosecondHistogram<5000> work_;     // ticks up to 5 ms
};

}  // namespace tofu
