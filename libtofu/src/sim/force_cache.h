// The stored forces a tick starts from, and how far they are still those
// of the positions: eq 5 per spring (w.spring_force) in the paper model,
// the element forces (w.solid->force) in the solid model.
//
// The closing pass of a tick leaves the forces of its final positions; the
// next tick's contacts then move a few nodes, and only those nodes' springs
// need eq 5 again (patch_spring_forces), which gives the same bits as a
// full pass. Everything that moves nodes or makes the forces says so here,
// and nothing else writes these two members.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tofu {

class ForceCache {
 public:
  // Room for every node, so that mark_moved never allocates in a tick.
  void reserve(size_t nodes) {
    moved_.reserve(nodes);
    is_moved_.assign(nodes, 0);
  }

  // A full pass just made the forces of the current positions.
  void mark_current() {
    clear_moved();
    current_ = true;
  }

  // A body moved node i: its springs' forces are stale, the others' not.
  void mark_moved(uint32_t node) {
    if (!current_) return;
    if (moved_.size() < moved_.capacity()) {
      moved_.push_back(node);
      is_moved_[node] = 1;
    } else {
      invalidate();  // more moves than nodes: a full pass is as cheap
    }
  }

  // The positions changed everywhere (a substep, set_state, a load, a
  // rollback), or the springs did (a cut): the next pass starts afresh.
  void invalidate() {
    clear_moved();
    current_ = false;
  }

  // The forces are those of the positions but for the springs of moved().
  bool current() const { return current_; }
  // ... at every node.
  bool exact() const { return current_ && moved_.empty(); }
  const std::vector<uint32_t>& moved() const { return moved_; }
  // Node i is in moved() (the stored forces of its springs are stale).
  bool is_moved(uint32_t node) const { return is_moved_[node] != 0; }

  size_t memory_bytes() const { return moved_.capacity() * sizeof(uint32_t) + is_moved_.capacity(); }

 private:
  void clear_moved() {
    for (uint32_t node : moved_) is_moved_[node] = 0;
    moved_.clear();
  }

  bool current_ = false;
  std::vector<uint32_t> moved_;    // capacity n
  std::vector<uint8_t> is_moved_;  // per node: 1 while in moved_
};

}  // namespace tofu
