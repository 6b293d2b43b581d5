// Writes the seed inputs that cannot live in the repository as text:
//   <dir>/checkpoint/*.h5  checkpoints of the small world (fuzz_world.h)
//   <dir>/recording/*.h5   a recording of it, three frames
//   <dir>/tets/*.bin       tofu_mesh_from_tets inputs (fuzz_mesh_from_tets.cpp)
// Usage: tofu_fuzz_make_seeds <dir>   (fuzz/run.sh calls it)
#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_world.h"
#include "tofu/tofu_io.h"

namespace {

int fail(const char* what) {
  std::fprintf(stderr, "make_seeds: %s: %s\n", what, tofu_last_error());
  return 1;
}

void write_tets(const std::string& path, const double* nodes, size_t n, const uint32_t* tets, size_t t) {
  std::vector<unsigned char> b = {uint8_t(n), uint8_t(n >> 8), uint8_t(t), uint8_t(t >> 8)};
  const unsigned char* p = reinterpret_cast<const unsigned char*>(nodes);
  b.insert(b.end(), p, p + 24 * n);
  p = reinterpret_cast<const unsigned char*>(tets);
  b.insert(b.end(), p, p + 16 * t);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f) {
    std::fwrite(b.data(), 1, b.size(), f);
    std::fclose(f);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <dir>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  for (const char* sub : {"", "/checkpoint", "/recording", "/tets"}) mkdir((dir + sub).c_str(), 0755);

  const tofu::Mesh mesh_owner = fuzz::make_small_mesh();
  const tofu_mesh* mesh = mesh_owner.get();
  if (!mesh) return fail("small mesh");
  tofu::World world = fuzz::make_small_world(mesh);
  tofu_world* w = world.get();
  if (!w) return fail("small world");
  if (tofu_world_save(w, (dir + "/checkpoint/fresh.h5").c_str()) != TOFU_OK) return fail("save fresh");

  tofu_recording_def rd = tofu_recording_def_default();
  rd.rate = 0;
  rd.write_xdmf = 0;
  tofu_recording* rec = nullptr;
  if (tofu_recording_create((dir + "/recording/small.h5").c_str(), w, &rd, &rec) != TOFU_OK)
    return fail("recording");
  // Press the stick in a little: contacts, a loaded network, maybe cuts.
  for (int frame = 0; frame < 3; ++frame) {
    for (int i = 0; i < 10; ++i) {
      const double p[3] = {0, 0.0101 - 0.0001 * (10 * frame + i), 0};
      tofu_world_set_tool_pose(w, p, nullptr);
      tofu_world_step(w, 1);
    }
    if (tofu_recording_add_frame(rec, w, 1, nullptr) != TOFU_OK) return fail("frame");
  }
  if (tofu_recording_close(rec) != TOFU_OK) return fail("close recording");
  if (tofu_world_save(w, (dir + "/checkpoint/pressed.h5").c_str()) != TOFU_OK) return fail("save pressed");
  world = tofu::World();  // before its mesh

  tofu_mesh_info info{};
  info.struct_size = sizeof info;
  tofu_mesh_get_info(mesh, &info);
  if (info.node_count < 65536 && info.tet_count < 65536)
    write_tets(dir + "/tets/small_cube.bin", tofu_mesh_rest_positions(mesh), info.node_count, tofu_mesh_tets(mesh),
               info.tet_count);
  // One tet, and a unit cube in five (positively oriented).
  const double one[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const uint32_t one_t[] = {0, 1, 2, 3};
  tofu_mesh* probe = nullptr;
  uint32_t one_tet[4] = {0, 1, 2, 3};
  if (tofu_mesh_from_tets(one, 4, one_t, 1, &probe) != TOFU_OK) std::swap(one_tet[1], one_tet[2]);
  tofu_mesh_destroy(probe);
  write_tets(dir + "/tets/one.bin", one, 4, one_tet, 1);
  const double cube[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1};
  uint32_t cube_t[20] = {0, 1, 2, 4, 1, 3, 2, 7, 1, 4, 5, 7, 2, 6, 4, 7, 1, 2, 4, 7};
  // Orient each tet as the library wants (a negative one is refused).
  for (int t = 0; t < 5; ++t) {
    uint32_t* q = cube_t + 4 * t;
    double nodes[12];
    for (int c = 0; c < 4; ++c) std::memcpy(nodes + 3 * c, cube + 3 * q[c], 24);
    const uint32_t local[4] = {0, 1, 2, 3};
    if (tofu_mesh_from_tets(nodes, 4, local, 1, &probe) != TOFU_OK) std::swap(q[1], q[2]);
    tofu_mesh_destroy(probe);
    probe = nullptr;
  }
  write_tets(dir + "/tets/cube5.bin", cube, 8, cube_t, 5);
  std::printf("make_seeds: seeds in %s\n", dir.c_str());
  return 0;
}
