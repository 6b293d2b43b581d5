cmake_minimum_required(VERSION 3.20)
project(tofu VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Real-time destruction of soft, brittle objects with haptic feedback")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(FeatureSummary)

# --- options: every optional part is found or skipped ------------------------
option(TOFU_BUILD_TESTS "Build the test suite (ctest)" ON)
option(TOFU_BUILD_EXAMPLES "Build the examples" ON)
option(TOFU_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ON)
option(TOFU_WITH_CCD "Convex-hull tools through libccd" ON)
option(TOFU_WARNINGS_AS_ERRORS "Treat warnings in the project's own code as errors" ON)
option(TOFU_WITH_SWIG "C# binding through SWIG, tested with Mono (swig, mono-mcs)" ON)
option(TOFU_BUILD_FUZZ "libFuzzer targets (clang); instruments the whole build with ASan+UBSan (build-fuzz, make fuzz)" OFF)
option(TOFU_WITH_SCENE "JSON scene files and tofu-run (nlohmann-json)" ON)
option(TOFU_WITH_HDF5 "HDF5 recordings and checkpoints (libhdf5)" ON)
option(TOFU_WITH_OSMESA "Off-screen pictures (OSMesa + libpng)" ON)
# Switches that only tests flip (environment variables read by the library:
# the scalar loops, a fresh spring pass every tick, a crashing HDF5 check).
# The Makefile's builds turn them on; an install or a wheel leaves them out.
option(TOFU_TEST_HOOKS "Test-only switches in the library (docs/architecture.md)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings for our own targets (not for third-party code).
add_library(tofu_warnings INTERFACE)
target_compile_options(tofu_warnings INTERFACE -Wall -Wextra -Wshadow -Wno-unused-parameter
                       $<$<BOOL:${TOFU_WARNINGS_AS_ERRORS}>:-Werror>)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set_package_properties(Eigen3 PROPERTIES TYPE REQUIRED PURPOSE "linear algebra inside the library")
find_package(Threads REQUIRED)
find_package(PkgConfig)

if(TOFU_WITH_CCD AND PkgConfig_FOUND)
  pkg_check_modules(CCD IMPORTED_TARGET ccd)
endif()
set(TOFU_HAVE_CCD ${CCD_FOUND})
add_feature_info(TOFU_WITH_CCD TOFU_HAVE_CCD "convex-hull tools (libccd)")

find_package(nlohmann_json 3 QUIET)
set_package_properties(nlohmann_json PROPERTIES TYPE RECOMMENDED
  PURPOSE "JSON device configs, the device plugins and scene files")

# Optional parts above the core: scenes, HDF5 recordings, OSMesa pictures.
# A part not found is built as stubs that return TOFU_E_UNSUPPORTED.
set(TOFU_HAVE_SCENE OFF)
if(TOFU_WITH_SCENE AND nlohmann_json_FOUND)
  set(TOFU_HAVE_SCENE ON)
endif()
add_feature_info(TOFU_WITH_SCENE TOFU_HAVE_SCENE "scene files and tofu-run")
set(TOFU_HAVE_HDF5 OFF)
if(TOFU_WITH_HDF5)
  find_package(HDF5 COMPONENTS C QUIET)
  if(HDF5_FOUND)
    set(TOFU_HAVE_HDF5 ON)
  endif()
endif()
add_feature_info(TOFU_WITH_HDF5 TOFU_HAVE_HDF5 "HDF5 recordings and checkpoints (libhdf5)")
set(TOFU_HAVE_OSMESA OFF)
if(TOFU_WITH_OSMESA AND PkgConfig_FOUND)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  find_package(PNG QUIET)
  if(OSMESA_FOUND AND PNG_FOUND)
    set(TOFU_HAVE_OSMESA ON)
  endif()
endif()
add_feature_info(TOFU_WITH_OSMESA TOFU_HAVE_OSMESA "off-screen pictures (OSMesa + libpng)")
add_feature_info(TOFU_TEST_HOOKS TOFU_TEST_HOOKS "test-only switches in the library")

# The fuzz build instruments everything, the library included.
if(TOFU_BUILD_FUZZ)
  include(${PROJECT_SOURCE_DIR}/fuzz/sanitizers.cmake)
endif()
add_subdirectory(libtofu)
add_subdirectory(plugins)
add_subdirectory(bindings)

if(TOFU_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(TOFU_HAVE_SCENE)
  add_subdirectory(tools/tofu-run)
endif()
if(TOFU_BUILD_BENCH)
  find_package(benchmark QUIET)
  add_feature_info(TOFU_BUILD_BENCH benchmark_FOUND "benchmarks (Google Benchmark)")
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
if(TOFU_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TOFU_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

feature_summary(WHAT ENABLED_FEATURES DISABLED_FEATURES PACKAGES_NOT_FOUND)
