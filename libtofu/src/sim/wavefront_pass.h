// The spring pass and the exponential integrator's node pass as one sweep
// over the nodes (a wavefront), for the meshes whose springs come sorted by
// first end with the first end the lower node: every mesh made from tets
// (mesh/finish.cpp numbers them so), the lattice's among them.
//
// Node a's springs as first end are then one run of springs,
// [first_spring[a], first_spring[a + 1]), each joining a to a later node.
// Once the springs of nodes below c are made, every spring of a node below
// c is made (its first end is lower still), and no spring left to make
// reads a node below c (both its ends are c or later): those nodes can be
// advanced by eqs 3-4 at once, while their records are still in cache. The
// sweep goes so in chunks of nodes, eq 5 for a chunk's springs, then the
// chunk's nodes. Each record and each node's sum is made exactly as by the
// two passes one after the other, so the bits are the same
// (tests/check_simd.cmake: TOFU_SEPARATE_SPRING_PASS=1). It runs where a
// substep needs a full spring pass: every substep after a tick's first (the
// first mends the closing pass's forces), or a tick after the forces were
// invalidated; it pays where the records outgrow the caches (docs/performance.md).
//
// On threads each part of the nodes [first, last) first makes, in a run of
// its own, the springs that reach past its last node (those of the nodes
// from the first whose reach is last or more: reach[a] is the farthest
// second end of nodes 0..a), since the next part's nodes move in the
// second run; then sweeps its nodes making the rest.
#pragma once

#include "sim/world.h"

namespace tofu {

// first_spring and reach in w.exponential when the mesh's springs are so
// sorted (and, with the test hooks, TOFU_SEPARATE_SPRING_PASS is not set);
// else both stay empty and the two passes run one after the other.
void build_wavefront(tofu_world& w);

// The substep's eq 5 is left to the sweep: the sweep is built and the
// stored forces are not those of the positions (or are not to be carried).
bool wavefront_makes_spring_forces(const tofu_world& w);

// Eq 5 and the node pass for every node but the sliding contacts' share
// (integrate_exponential adds it after).
void run_wavefront(tofu_world& w);

}  // namespace tofu
