// The exponential integrator's node pass (exponential_nodes.h) with each
// node's sum in one register, for CPUs with AVX2. Compiled with -mavx2
// (libtofu/CMakeLists.txt); called only when the CPU has AVX2
// (integrate_exponential.cpp).
#include "sim/exponential_nodes.h"

#if defined(__AVX2__)
namespace tofu {

void integrate_nodes_avx2(tofu_world& w, size_t first, size_t last) { integrate_nodes<Wide4>(w, first, last); }

}  // namespace tofu
#endif
