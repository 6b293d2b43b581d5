// The nodes' energies (node_energy.h) four nodes at a time, for CPUs with
// AVX2. Compiled with -mavx2 (libtofu/CMakeLists.txt); called only when the
// CPU has AVX2 (energy.cpp).
#include "sim/node_energy.h"

#if defined(__AVX2__)
namespace tofu {

size_t node_energies_avx2(NodeEnergies& p, size_t first, size_t last) { return node_energies<Wide4>(p, first, last); }

}  // namespace tofu
#endif
