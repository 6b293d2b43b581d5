// The spring pass's loop (spring_kernel.h) four springs at a time, for
// CPUs with AVX2. Compiled with -mavx2 (libtofu/CMakeLists.txt); called only
// when the CPU has AVX2 (spring_pass.cpp).
#include "sim/spring_kernel.h"

#if defined(__AVX2__)
namespace tofu {

size_t springs_avx2(Pass& p, size_t first, size_t last, unsigned what) {
  switch (what) {
    case kPassForces: return springs<Wide4, false, false, true>(p, first, last);
    case kPassEnergy: return springs<Wide4, false, true, false>(p, first, last);
    case kPassEnergy | kPassForces: return springs<Wide4, false, true, true>(p, first, last);
    case kPassCut: return springs<Wide4, true, false, false>(p, first, last);
    case kPassCut | kPassForces: return springs<Wide4, true, false, true>(p, first, last);
    case kPassCut | kPassEnergy: return springs<Wide4, true, true, false>(p, first, last);
    case kPassCut | kPassEnergy | kPassForces: return springs<Wide4, true, true, true>(p, first, last);
    default: return 0;
  }
}

}  // namespace tofu
#endif
