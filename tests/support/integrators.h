// The four integrators and their names, for tests that run every one
// (tests/unit/test_integrators.cpp, tests/stability/stability_matrix.cpp).
#pragma once

#include "tofu/tofu.h"

namespace tofu_test {

inline constexpr tofu_integrator kAllIntegrators[] = {TOFU_INTEGRATOR_EXPONENTIAL, TOFU_INTEGRATOR_SYMPLECTIC_EULER,
                                                      TOFU_INTEGRATOR_IMPLICIT_EULER, TOFU_INTEGRATOR_XPBD};

inline const char* integrator_name(tofu_integrator i) {
  switch (i) {
    case TOFU_INTEGRATOR_EXPONENTIAL: return "exponential";
    case TOFU_INTEGRATOR_SYMPLECTIC_EULER: return "symplectic Euler";
    case TOFU_INTEGRATOR_IMPLICIT_EULER: return "implicit Euler";
    case TOFU_INTEGRATOR_XPBD: return "XPBD";
  }
  return "?";
}

}  // namespace tofu_test
