// The solid model's element pass four tets at a time, for CPUs with AVX2
// (sim/solid_pass_wide.h). This unit alone is compiled with -mavx2 -mfma
// (libtofu/CMakeLists.txt); it runs only when the CPU has both.
#include "sim/solid.h"

#if defined(__AVX2__) && defined(__FMA__)
#include "sim/solid_pass_wide.h"

namespace tofu {
size_t solid_pass_avx2(SolidPass& p, size_t first, size_t last) { return solid_pass_wide<Wide4>(p, first, last); }
size_t solid_volumes_avx2(const uint32_t* corners, const double* x, size_t first, size_t last, double* volume) {
  return solid_volumes_wide<Wide4>(corners, x, first, last, volume);
}
size_t solid_tets_avx2(const SolidPass& p, const uint32_t* list, size_t count, double* forces) {
  return solid_tets_wide<Wide4>(p, list, count, forces);
}

}  // namespace tofu
#endif
