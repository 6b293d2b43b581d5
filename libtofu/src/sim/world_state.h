// The world's mutable state, listed once, as MuJoCo's MJDATA_POINTERS
// (include/mujoco/mjxmacro.h) lists mjData's arrays for its allocation,
// copy and I/O. The one list drives:
//   - the tick guard's snapshot, kept and put back on a rollback (sim/guard.cpp);
//   - the checkpoint writer and reader (io/checkpoint.cpp);
//   - tofu_world_set_state (sim/world_api.cpp);
//   - tofu_world_memory_bytes, with the lists of what the world derives
//     from the state and what it makes once at creation, below.
// A new piece of state is one more line here: the rest follows.
//
// X(id, path, member, width, since, tick, set_state):
//   id         its name in WorldState (the copy a snapshot or a load fills)
//   path       where checkpoints keep it: a dataset ("positions"), a group
//              ("contacts", "report", "guard"), or an attribute
//              ("force_history_count" of the root, "tool/placed" of /tool)
//   member     the member of struct tofu_world it is, of any type with the
//              overloads below and in io/checkpoint.cpp (a vector of
//              any element type, a scalar, a Pose, the contacts, ...)
//   width      values per row of an array (3 per node for a position), else 1
//   since      the checkpoint format that first saved it (older files:
//              io/checkpoint.cpp says what stands in)
//   tick       kTick: a tick changes it before its guard accepts the tick,
//              so the snapshot keeps it; kAfter: only after (the force
//              filter), or never (what the caller sets: the tool's target)
//   set_state  what tofu_world_set_state does to it: kGiven (the caller's
//              arrays), kCleared (the contacts released), kRestarted (the
//              guard's ledger: as at creation), kKept
#pragma once

#include <algorithm>
#include <cstring>
#include <type_traits>
#include <utility>
#include <vector>

#include "sim/world.h"

// The order is the checkpoint reader's (a damaged file fails at the first
// entry it cannot read: tests/bad_inputs expects the same entry each time).
#define TOFU_WORLD_STATE(X)                                                                             \
  X(force_history_count, "force_history_count", force_history_count, 1, 1, kAfter, kKept)               \
  X(force_history_head, "force_history_head", force_history_head, 1, 1, kAfter, kKept)                  \
  X(positions, "positions", positions, 3, 1, kTick, kGiven)                                             \
  X(velocities, "velocities", velocities, 3, 1, kTick, kGiven)                                          \
  X(spring_alive, "spring_alive", spring_alive, 1, 1, kTick, kKept)                                     \
  X(hold, "hold", hold, 1, 1, kTick, kCleared)                                                          \
  X(force_history, "force_history", force_history, 3, 1, kAfter, kKept)                                 \
  X(contacts, "contacts", contacts, 1, 1, kTick, kCleared)                                              \
  X(tool_placed, "tool/placed", tool.placed, 1, 1, kAfter, kKept)                                       \
  X(tool_pose, "tool/pose", tool.pose, 1, 1, kTick, kKept)                                              \
  X(tool_target, "tool/target", tool.target, 1, 1, kAfter, kKept)                                       \
  X(report, "report", report, 1, 1, kTick, kKept)                                                       \
  X(guard_ledger, "guard", guard.ledger, 1, 2, kTick, kRestarted)                                       \
  X(implicit_warm_start, "implicit_dv", implicit_warm_start, 1, 2, kTick, kKept)

// What the world derives from the state: remade by the next pass once the
// force cache is invalidated (after a rollback, set_state or a load), so
// neither the snapshot nor a checkpoint keeps it.
#define TOFU_WORLD_DERIVED(X) \
  X(spring_force)             \
  X(block_elastic)            \
  X(force_cache)

// What tofu_world_create makes once from the mesh and the def.
#define TOFU_WORLD_CONSTANT(X)          \
  X(masses)                             \
  X(damping)                            \
  X(gather.rows)                        \
  X(gather.overflow_offset)             \
  X(gather.overflow_split)              \
  X(gather.overflow)                    \
  X(exponential.decay)                  \
  X(exponential.velocity_to_position)   \
  X(exponential.force_to_velocity)      \
  X(exponential.force_to_position)      \
  X(exponential.first_spring)           \
  X(exponential.reach)                  \
  X(damping_decay)                      \
  X(substep_over_mass)                  \
  X(cut_length_squared)

// The solid model's SolidState (sim/solid.h), TOFU_MODEL_SOLID only: none
// of it is state. Its element forces, intact flags, residual springs and
// the tets' Gram matrices derive from the positions, velocities and
// spring_alive (the tick remakes them when the force cache is not current,
// the Gram matrices at every tick's first substep); the rest is made at creation.
#define TOFU_SOLID_DERIVED(X) \
  X(force)                    \
  X(gram)                     \
  X(intact)                   \
  X(residual)                 \
  X(is_residual)              \
  X(chunks)                   \
  X(chunk_sums)               \
  X(volume)
#define TOFU_SOLID_CONSTANT(X) \
  X(rest_shape)                \
  X(rest_volume)               \
  X(spring_tet_offset)         \
  X(spring_tets)               \
  X(stretch_limit2)            \
  X(crush_limit2)

namespace tofu {

// The type of a member of struct tofu_world, as the list names it.
#define TOFU_STATE_TYPE(member) std::decay_t<decltype(std::declval<tofu_world&>().member)>

// A copy of the whole state: the guard's snapshot (its kTick entries) and
// what the checkpoint reader reads into before it changes the world.
struct WorldState {
#define TOFU_STATE_MEMBER(id, path, member, width, since, tick, set) TOFU_STATE_TYPE(member) id{};
  TOFU_WORLD_STATE(TOFU_STATE_MEMBER)
#undef TOFU_STATE_MEMBER
};
#undef TOFU_STATE_TYPE

// Bytes a member holds outside sizeof(tofu_world) (its heap arrays).
template <class T>
size_t heap_bytes(const T&) {
  return 0;
}
template <class T, class A>
size_t heap_bytes(const std::vector<T, A>& v) {
  return v.capacity() * sizeof(T);
}
inline size_t heap_bytes(const ForceCache& c) { return c.memory_bytes(); }

// kCleared: what tofu_world_set_state releases.
inline void clear_state(std::vector<uint8_t>& hold) { std::fill(hold.begin(), hold.end(), uint8_t(kFree)); }
inline void clear_state(std::vector<Contact>& contacts) { contacts.clear(); }

// kGiven: the caller's array (checked finite), of the member's size.
template <class T, class A>
void set_given(std::vector<T, A>& member, const T* given) {
  if (given) std::memmove(member.data(), given, member.size() * sizeof(T));
}

}  // namespace tofu
