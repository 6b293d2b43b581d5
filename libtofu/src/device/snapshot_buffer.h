// The lock-free triple buffer between the servo thread (one writer) and the
// renderers (readers, serialised among themselves by the runner).
//
// Three slots: the writer owns `back_`, the reader owns `front_`, and the
// third index lives in the atomic `middle_` with a "fresh" bit. Publishing
// is one exchange (back <-> middle, fresh set); taking is one exchange
// (front <-> middle, fresh cleared) done only when fresh is set. Neither
// side ever waits for the other, and a slot is never written while read.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "tofu/tofu.h"

namespace tofu {

struct SnapshotSlot {
  uint64_t tick = 0;
  uint64_t runner_tick = 0;
  std::vector<double> positions;
  std::vector<uint8_t> spring_alive;
  double tool_position[3] = {0, 0, 0};
  double tool_orientation[4] = {1, 0, 0, 0};
  uint32_t buttons = 0;
  double force_sent[3] = {0, 0, 0};
  tofu_step_report report{};
  uint64_t checksum = 0;
};

class SnapshotBuffer {
 public:
  void resize(size_t node_count, size_t spring_count) {
    for (SnapshotSlot& s : slots_) {
      s.positions.assign(3 * node_count, 0.0);
      s.spring_alive.assign(spring_count, 1);
    }
  }

  // Writer side: fill back(), then publish().
  SnapshotSlot& back() { return slots_[back_]; }
  void publish() { back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndex; }

  // Reader side: the newest published slot (the same one again if nothing
  // new was published since the last call).
  const SnapshotSlot& take() {
    if (middle_.load(std::memory_order_acquire) & kFresh)
      front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    return slots_[front_];
  }

 private:
  static constexpr uint32_t kIndex = 3u, kFresh = 4u;
  SnapshotSlot slots_[3];
  uint32_t back_ = 0;                   // writer's
  std::atomic<uint32_t> middle_{1};     // shared
  uint32_t front_ = 2;                  // reader's
};

}  // namespace tofu
