// The spring pass's vector loop for CPUs with AVX2.
// This unit alone is compiled with -mavx2 (libtofu/CMakeLists.txt); it is
// called only when the CPU has AVX2 (spring_pass.cpp).
#include "sim/spring_kernel.h"

#if defined(__AVX2__)
namespace tofu {

size_t springs_avx2(Pass& p, size_t first, size_t last, unsigned what) {
  switch (what) {
    case kPassForces: return springs_vector<false, false, true>(p, first, last);
    case kPassEnergy: return springs_vector<false, true, false>(p, first, last);
    case kPassEnergy | kPassForces: return springs_vector<false, true, true>(p, first, last);
    case kPassCut: return springs_vector<true, false, false>(p, first, last);
    case kPassCut | kPassForces: return springs_vector<true, false, true>(p, first, last);
    case kPassCut | kPassEnergy: return springs_vector<true, true, false>(p, first, last);
    case kPassCut | kPassEnergy | kPassForces: return springs_vector<true, true, true>(p, first, last);
    default: return 0;
  }
}

}  // namespace tofu
#endif
