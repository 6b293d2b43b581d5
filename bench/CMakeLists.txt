# Benchmarks (Google Benchmark); bench/run_all.sh (or `make bench`)
# runs them all and prints the table. See docs/performance.md.
add_library(tofu_bench_common STATIC scenes.cpp reference_loop.cpp floor_kernel.cpp)
# The benchmarks hold their handles in bindings/cpp/tofu.hpp's RAII owners.
target_link_libraries(tofu_bench_common PUBLIC tofu::tofu tofu::cpp PRIVATE tofu_warnings)

add_executable(tofu_bench bench_tick.cpp)
target_link_libraries(tofu_bench PRIVATE tofu_bench_common benchmark::benchmark tofu_warnings)

# The peer: Bullet's soft bodies (Debian: libbullet-dev), double precision if
# the float64 build is there (as libtofu is), else the float one.
set(TOFU_BENCH_BULLET "")
if(PkgConfig_FOUND)
  pkg_check_modules(BULLET64 QUIET IMPORTED_TARGET bullet-float64)
  if(BULLET64_FOUND)
    set(TOFU_BENCH_BULLET PkgConfig::BULLET64)
  else()
    pkg_check_modules(BULLET QUIET IMPORTED_TARGET bullet)
    if(BULLET_FOUND)
      set(TOFU_BENCH_BULLET PkgConfig::BULLET)
    endif()
  endif()
endif()
if(TOFU_BENCH_BULLET)
  message(STATUS "bench: peer Bullet soft bodies found (${TOFU_BENCH_BULLET})")
  add_library(tofu_bench_bullet STATIC bullet_peer.cpp)
  # Bullet's headers are third-party: no -Werror on them.
  target_link_libraries(tofu_bench_bullet PUBLIC tofu::tofu ${TOFU_BENCH_BULLET})
  target_link_libraries(tofu_bench PRIVATE tofu_bench_bullet)
  target_compile_definitions(tofu_bench PRIVATE TOFU_BENCH_HAVE_BULLET=1)
else()
  message(STATUS "bench: Bullet not found (apt install libbullet-dev): the peer comparison is skipped")
endif()
add_feature_info(TOFU_BENCH_BULLET TOFU_BENCH_BULLET "bench peer: Bullet soft bodies (libbullet-dev)")

# The largest box that holds 1 kHz with one substep.
add_executable(tofu_bench_capacity capacity.cpp)
target_link_libraries(tofu_bench_capacity PRIVATE tofu_bench_common tofu_warnings)

# Two builds of libtofu timed against each other in one process
# (docs/performance.md, "Comparing two builds").
add_executable(tofu_bench_ab ab_builds.cpp)
target_link_libraries(tofu_bench_ab PRIVATE ${CMAKE_DL_LIBS} tofu_warnings)
target_include_directories(tofu_bench_ab PRIVATE ${PROJECT_SOURCE_DIR}/libtofu/include)

# Peak resident memory of the 1M-spring box.
add_executable(tofu_peak_memory peak_memory.cpp)
target_link_libraries(tofu_peak_memory PRIVATE tofu_bench_common tofu_warnings)

# Error against run time of the four integrators (docs/accuracy.md): bench/accuracy/run.sh.
add_subdirectory(accuracy)

# The real-time runner's timing on the cube press (achieved rate, jitter,
# overruns): the targets the test suite does not assert.
if(TARGET tofu_device_simulated)
  add_executable(tofu_bench_runner bench_runner.cpp)
  target_link_libraries(tofu_bench_runner PRIVATE tofu_bench_common benchmark::benchmark Threads::Threads tofu_warnings)
  target_compile_definitions(tofu_bench_runner PRIVATE TOFU_BENCH_PLUGIN_DIR="${TOFU_PLUGIN_BUILD_DIR}")
  add_dependencies(tofu_bench_runner tofu_device_simulated)
endif()

# The fidelity table of docs/material.md: the paper's model and the solid
# model side by side on the press and the material checks (physics, not speed).
add_executable(tofu_fidelity fidelity.cpp)
target_link_libraries(tofu_fidelity PRIVATE tofu::tofu tofu::cpp tofu_warnings)
