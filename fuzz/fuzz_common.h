// Shared by the libFuzzer targets: a private scratch folder for the inputs
// that must be files, and the invariants every call of the C ABI keeps
// whatever its input (a violated one aborts, so libFuzzer reports it).
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>

#include "tofu.hpp"
#include "tofu/tofu.h"

namespace fuzz {

[[noreturn]] inline void violated(const char* what, const char* detail = "") {
  std::fprintf(stderr, "fuzz invariant violated: %s %s\n", what, detail);
  std::abort();
}
#define FUZZ_CHECK(cond, detail) \
  do {                           \
    if (!(cond)) ::fuzz::violated(#cond, detail); \
  } while (0)

// A folder of this process (several targets and -jobs may run side by side),
// removed at exit with the files written into it. Both live on the heap
// for the whole process: the exit handler runs after static destructors.
inline std::set<std::string>& scratch_files() {
  static auto* files = new std::set<std::string>;
  return *files;
}
inline const std::string& scratch_dir() {
  static const std::string* dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    auto* templ = new std::string(std::string(tmp && *tmp ? tmp : "/tmp") + "/tofu-fuzz-XXXXXX");
    if (!mkdtemp(&(*templ)[0])) violated("mkdtemp failed", templ->c_str());
    std::atexit([] {
      for (const std::string& f : scratch_files()) std::remove(f.c_str());
      rmdir(scratch_dir().c_str());
    });
    return templ;
  }();
  return *dir;
}

// Writes the input to <scratch>/<name> and returns the path.
inline std::string write_input(const char* name, const uint8_t* data, size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  scratch_files().insert(path);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) violated("cannot write the input file", path.c_str());
  if (size && std::fwrite(data, 1, size, f) != size) violated("short write", path.c_str());
  std::fclose(f);
  return path;
}

// Every status is one of the enum's, every failure has a sentence.
inline void check_status(tofu_status s) {
  FUZZ_CHECK(s <= 0 && s >= TOFU_E_STATE, "status out of the enum");
  FUZZ_CHECK(std::strlen(tofu_status_string(s)) > 0, "no status name");
  if (s != TOFU_OK) {
    const char* e = tofu_last_error();
    FUZZ_CHECK(e != nullptr && std::strlen(e) > 0, tofu_status_string(s));
  }
}

inline bool finite_n(const double* v, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// The report of a world that ticked (or refused to): never a NaN force.
inline void check_report(const tofu_world* w) {
  tofu_step_report r{};
  r.struct_size = sizeof r;
  tofu_status s = tofu_world_get_report(w, &r);
  FUZZ_CHECK(s == TOFU_OK, "get_report failed");
  FUZZ_CHECK(finite_n(r.tool_force, 3), "non-finite tool_force");
  FUZZ_CHECK(finite_n(r.tool_force_filtered, 3), "non-finite tool_force_filtered");
  const size_t n = tofu_world_node_count(w);
  FUZZ_CHECK(finite_n(tofu_world_positions(w), 3 * n), "non-finite positions after a tick");
  FUZZ_CHECK(finite_n(tofu_world_velocities(w), 3 * n), "non-finite velocities after a tick");
}

// Looks at every array a mesh hands out (ASan checks they are as long as
// the info says) and that its indices are in range.
inline void check_mesh(const tofu_mesh* m) {
  tofu_mesh_info info{};
  info.struct_size = sizeof info;
  FUZZ_CHECK(tofu_mesh_get_info(m, &info) == TOFU_OK, "get_info failed");
  FUZZ_CHECK(info.node_count > 0 && info.spring_count > 0, "an empty mesh was accepted");
  FUZZ_CHECK(finite_n(tofu_mesh_rest_positions(m), 3 * info.node_count), "non-finite rest positions");
  const uint32_t* springs = tofu_mesh_springs(m);
  for (size_t i = 0; i < 2 * info.spring_count; ++i) FUZZ_CHECK(springs[i] < info.node_count, "spring index");
  const double* l0 = tofu_mesh_rest_lengths(m);
  for (size_t i = 0; i < info.spring_count; ++i) FUZZ_CHECK(l0[i] > 0 && std::isfinite(l0[i]), "rest length");
  if (info.tet_count) {
    const uint32_t* tets = tofu_mesh_tets(m);
    for (size_t i = 0; i < 4 * info.tet_count; ++i) FUZZ_CHECK(tets[i] < info.node_count, "tet index");
    const uint32_t* ts = tofu_mesh_tet_springs(m);
    for (size_t i = 0; i < 6 * info.tet_count; ++i) FUZZ_CHECK(ts[i] < info.spring_count, "tet spring index");
  }
  const uint8_t* flags = tofu_mesh_surface_flags(m);
  size_t surface = 0;
  for (size_t i = 0; i < info.node_count; ++i) surface += flags[i] != 0;
  FUZZ_CHECK(surface == info.surface_node_count, "surface count");
}

// A few ticks of a world on the mesh, gravity only: whatever the mesh, a
// tick either succeeds with finite state or is refused with a status.
inline void tick_world(const tofu_mesh* m, uint32_t ticks) {
  tofu_world_def d = tofu_world_def_paper();
  tofu_world* w = nullptr;
  const tofu_status s = tofu_world_create(m, &d, &w);
  check_status(s);
  if (s != TOFU_OK) return;
  const tofu::World owner(w);
  for (uint32_t i = 0; i < ticks; ++i) {
    const tofu_status t = tofu_world_step(w, 1);
    check_status(t);
    check_report(w);
    if (t != TOFU_OK) break;
  }
}

}  // namespace fuzz
