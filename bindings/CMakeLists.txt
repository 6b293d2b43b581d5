# Bindings built with the library: the header-only C++ wrapper (an
# interface target, installed as <include>/tofu/tofu.hpp) and, with
# TOFU_WITH_SWIG, the C# assembly. The Python package is built by pip
# (bindings/python/pyproject.toml), not from here.
if(TOFU_BUILD_TESTS)
  enable_testing()  # this folder comes before the top level's tests/
endif()
add_subdirectory(cpp)
if(TOFU_WITH_SWIG)
  add_subdirectory(swig)
endif()
