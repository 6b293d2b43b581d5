// The host's handle on one plugin instance (struct tofu_device).
#pragma once

#include <atomic>
#include <cstdint>

#include "device/plugin_loader.h"
#include "tofu/tofu_device.h"

struct tofu_device {
  tofu::LoadedPlugin plugin;
  void* instance = nullptr;
  tofu_device_info info{};
  bool started = false;

  // Safety state, touched by the one thread that reads and writes.
  tofu_device_state last_good{};
  bool have_good = false;
  double last_force[3] = {0, 0, 0};
  double max_force_step = 0;  // 0: no rate limit

  // Counters, read by any thread (tofu_device_get_stats).
  std::atomic<uint64_t> reads{0}, writes{0}, clamped{0}, rate_limited{0}, nonfinite{0},
      rejected{0}, errors{0};
  std::atomic<double> sent[3];

  tofu_device() {
    for (auto& s : sent) s.store(0.0, std::memory_order_relaxed);
  }
};
