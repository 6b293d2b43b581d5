// The solid model's element pass eight tets at a time, for CPUs with
// AVX-512F (sim/solid_pass_wide.h). This unit alone is compiled with
// -mavx512f (libtofu/CMakeLists.txt); it runs only when the CPU has it.
#include "sim/solid.h"

#if defined(__AVX512F__)
#include "sim/solid_pass_wide.h"

namespace tofu {
size_t solid_pass_avx512(SolidPass& p, size_t first, size_t last) {
  return gathers_fast() ? solid_pass_wide<Wide8, true>(p, first, last) : solid_pass_wide<Wide8>(p, first, last);
}
size_t solid_volumes_avx512(const uint32_t* corners, const double* x, size_t first, size_t last, double* volume) {
  return gathers_fast() ? solid_volumes_wide<Wide8, true>(corners, x, first, last, volume)
                        : solid_volumes_wide<Wide8>(corners, x, first, last, volume);
}
size_t solid_tets_avx512(const SolidPass& p, const uint32_t* list, size_t count, double* forces) {
  return solid_tets_wide<Wide8>(p, list, count, forces);
}

}  // namespace tofu
#endif
