// tofu_mesh_from_tets on arrays made of the input's bytes:
//   uint16 node_count, uint16 tet_count (little-endian), then node_count*3
//   doubles, then tet_count*4 uint32 indices.
// Counts larger than the bytes that follow are cut down to what is there,
// so every input is a call. On success the mesh's arrays are checked and a
// world on it ticks a few times under gravity.
#include <algorithm>
#include <vector>

#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  size_t nodes = size_t(data[0]) | size_t(data[1]) << 8;
  size_t tets = size_t(data[2]) | size_t(data[3]) << 8;
  data += 4;
  size -= 4;
  nodes = std::min(nodes, size / 24);
  std::vector<double> xyz(3 * nodes);
  if (nodes) std::memcpy(xyz.data(), data, 24 * nodes);
  data += 24 * nodes;
  size -= 24 * nodes;
  tets = std::min(tets, size / 16);
  std::vector<uint32_t> idx(4 * tets);
  if (tets) std::memcpy(idx.data(), data, 16 * tets);

  tofu_mesh* mesh = nullptr;
  // Empty vectors give NULL pointers: the NULL checks are fuzzed too.
  const tofu_status s = tofu_mesh_from_tets(nodes ? xyz.data() : nullptr, nodes, tets ? idx.data() : nullptr,
                                            tets, &mesh);
  fuzz::check_status(s);
  if (s != TOFU_OK) {
    FUZZ_CHECK(mesh == nullptr, "a failed call returned a mesh");
    return 0;
  }
  const tofu::Mesh owner(mesh);
  fuzz::check_mesh(mesh);
  fuzz::tick_world(mesh, 3);
  return 0;
}
