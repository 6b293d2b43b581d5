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
add_feature_info(TOFU_WITH_JSON nlohmann_json_FOUND "JSON device configs and scene files (nlohmann-json)")

add_subdirectory(libtofu)
if(EXISTS ${PROJECT_SOURCE_DIR}/plugins/CMakeLists.txt)
  add_subdirectory(plugins)
endif()

if(TOFU_BUILD_EXAMPLES)
  add_subdirectory(examples)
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

feature_summary(WHAT ENABLED_FEATURES DISABLED_FEATURES PACKAGES_NOT_FOUND)
