// The spring pass's vector loop for CPUs with AVX2.
// This unit alone is compiled with -mavx2 (libtofu/CMakeLists.txt); it is
// called only when the CPU has AVX2 (spring_pass.cpp).
#include "sim/spring_kernel.h"

#if defined(__AVX2__)
namespace tofu {

size_t springs_avx2(Pass& p, size_t count, unsigned what) {
  switch (what) {
    case kPassForces: return springs_vector<false, false, true>(p, 0, count);
    case kPassEnergy: return springs_vector<false, true, false>(p, 0, count);
    case kPassEnergy | kPassForces: return springs_vector<false, true, true>(p, 0, count);
    case kPassCut: return springs_vector<true, false, false>(p, 0, count);
    case kPassCut | kPassForces: return springs_vector<true, false, true>(p, 0, count);
    case kPassCut | kPassEnergy: return springs_vector<true, true, false>(p, 0, count);
    case kPassCut | kPassEnergy | kPassForces: return springs_vector<true, true, true>(p, 0, count);
    default: return 0;
  }
}

}  // namespace tofu
#endif
