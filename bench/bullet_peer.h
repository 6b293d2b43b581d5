// The peer in docs/performance.md: Bullet's classic soft body (btSoftBody) given the
// same nodes, masses and links as a libtofu world, stepped at the same tau
// with its cheapest settings: one position-solver iteration, no velocity,
// drift or cluster iterations, no collisions (m_cfg.collisions = 0, a
// btSoftBodyWorldInfo without broadphase or dispatcher, no rigid world).
// Built only when Bullet is found (TOFU_BENCH_HAVE_BULLET); the header
// keeps Bullet's types out so the rest of the bench does not need them.
#pragma once

#include <memory>

#include "tofu/tofu.h"

namespace tofu_bench {

class BulletPeer {
 public:
  BulletPeer(const tofu_mesh* mesh, const tofu_world* world);
  ~BulletPeer();
  void step();  // one step of tau: predictMotion, solveConstraints, integrateMotion
  static const char* version();  // "3.24 (double)" or "3.24 (float)"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tofu_bench
