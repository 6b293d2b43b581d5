#include "bullet_peer.h"

#include <BulletSoftBody/btSoftBody.h>
#include <LinearMath/btScalar.h>

#include <cstdio>
#include <vector>

namespace tofu_bench {

struct BulletPeer::Impl {
  btSoftBodyWorldInfo info;  // no broadphase, no dispatcher: nothing to collide with
  std::unique_ptr<btSoftBody> body;
  btScalar dt = 0;
};

BulletPeer::BulletPeer(const tofu_mesh* mesh, const tofu_world* world) : impl_(new Impl) {
  tofu_mesh_info mi{};
  mi.struct_size = sizeof mi;
  tofu_mesh_get_info(mesh, &mi);
  tofu_world_def def{};
  def.struct_size = sizeof def;
  tofu_world_get_def(world, &def);
  impl_->dt = btScalar(def.time_step);
  impl_->info.m_gravity = btVector3(btScalar(def.gravity[0]), btScalar(def.gravity[1]), btScalar(def.gravity[2]));

  const double* x = tofu_mesh_rest_positions(mesh);
  const double* m = tofu_world_masses(world);
  std::vector<btVector3> pos(mi.node_count);
  std::vector<btScalar> mass(mi.node_count);
  for (size_t i = 0; i < mi.node_count; ++i) {
    pos[i] = btVector3(btScalar(x[3 * i]), btScalar(x[3 * i + 1]), btScalar(x[3 * i + 2]));
    mass[i] = btScalar(m[i]);
  }
  impl_->body.reset(new btSoftBody(&impl_->info, int(mi.node_count), pos.data(), mass.data()));
  btSoftBody& b = *impl_->body;
  // A soft material (links fully stiff would be kLST = 1); the cost per
  // iteration does not depend on it.
  btSoftBody::Material* mat = b.m_materials[0];
  mat->m_kLST = btScalar(0.5);
  const uint32_t* ends = tofu_mesh_springs(mesh);
  b.m_links.reserve(int(mi.spring_count));
  for (size_t e = 0; e < mi.spring_count; ++e) b.appendLink(int(ends[2 * e]), int(ends[2 * e + 1]), mat, false);
  // Cheapest settings.
  b.m_cfg.piterations = 1;
  b.m_cfg.viterations = 0;
  b.m_cfg.diterations = 0;
  b.m_cfg.citerations = 0;
  b.m_cfg.collisions = 0;
  b.m_cfg.kDP = btScalar(0.0);
  b.setSolver(btSoftBody::eSolverPresets::Positions);
}

BulletPeer::~BulletPeer() = default;

// What btSoftRigidDynamicsWorld does for a soft body each step, minus the
// rigid world and the collision pass: predict, solve, integrate.
void BulletPeer::step() {
  btSoftBody& b = *impl_->body;
  b.predictMotion(impl_->dt);
  b.solveConstraints();
  b.integrateMotion();
}

const char* BulletPeer::version() {
#if defined(BT_USE_DOUBLE_PRECISION)
  static char v[32];
  std::snprintf(v, sizeof v, "%d.%02d (double)", btGetVersion() / 100, btGetVersion() % 100);
#else
  static char v[32];
  std::snprintf(v, sizeof v, "%d.%02d (float)", btGetVersion() / 100, btGetVersion() % 100);
#endif
  return v;
}

}  // namespace tofu_bench
