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
  void reserve(size_t nodes) { moved_.reserve(nodes); }

  // A full pass just made the forces of the current positions.
  void mark_current() {
    current_ = true;
    moved_.clear();
  }

  // A body moved node i: its springs' forces are stale, the others' not.
  void mark_moved(uint32_t node) {
    if (!current_) return;
    if (moved_.size() < moved_.capacity())
      moved_.push_back(node);
    else
      invalidate();  // more moves than nodes: a full pass is as cheap
  }

  // The positions changed everywhere (a substep, set_state, a load, a
  // rollback), or the springs did (a cut): the next pass starts afresh.
  void invalidate() {
    current_ = false;
    moved_.clear();
  }

  // The forces are those of the positions but for the springs of moved().
  bool current() const { return current_; }
  // ... at every node.
  bool exact() const { return current_ && moved_.empty(); }
  const std::vector<uint32_t>& moved() const { return moved_; }

  size_t memory_bytes() const { return moved_.capacity() * sizeof(uint32_t); }

 private:
  bool current_ = false;
  std::vector<uint32_t> moved_;  // capacity n
};

}  // namespace tofu
