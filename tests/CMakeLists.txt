find_package(GTest REQUIRED)
include(GoogleTest)

# C++ unit tests against the public C API, in one GoogleTest binary (one
# concept per file).
add_executable(tofu_unit_tests
  unit/test_integrators.cpp
  unit/test_mesh_bad_input.cpp
  unit/test_mesh_build.cpp
  unit/test_mesh_files.cpp
  unit/test_mesh_import.cpp
  unit/test_solid_material.cpp
  unit/test_solid_press.cpp
  unit/test_solid_reuse.cpp
  unit/test_world_bad_input.cpp
  unit/test_world_cancel.cpp
  unit/test_world_cutting.cpp
  unit/test_world_determinism.cpp
  unit/test_world_equilibrium.cpp
  unit/test_world_features.cpp
  unit/test_world_fragments.cpp
  unit/test_world_free_node.cpp
  unit/test_world_guard.cpp
  unit/test_world_host_tasks.cpp
  unit/test_world_press.cpp
  unit/test_world_profile.cpp
  unit/test_world_spring_pair.cpp
  unit/test_world_surface.cpp
  unit/test_world_tool.cpp)
target_link_libraries(tofu_unit_tests PRIVATE tofu::cpp GTest::gtest_main Eigen3::Eigen tofu_warnings)
target_compile_definitions(tofu_unit_tests PRIVATE TOFU_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(TOFU_TEST_HOOKS)  # the library's TOFU_FRESH_SPRING_FORCES
  set_source_files_properties(unit/test_solid_reuse.cpp PROPERTIES COMPILE_DEFINITIONS TOFU_TEST_HAVE_HOOKS=1)
endif()
gtest_discover_tests(tofu_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# A tick allocates nothing: its own program, whose global operator new
# counts the library's allocations.
add_executable(tofu_steady_tick_tests unit/test_steady_tick.cpp)
target_link_libraries(tofu_steady_tick_tests PRIVATE tofu::cpp GTest::gtest_main tofu_warnings)
gtest_discover_tests(tofu_steady_tick_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The capacity sweep's own logic, never its timings: at an unreachable rate
# it goes on two boxes past the first miss and reports that none held; at
# rate 0 every box holds; the solid model is swept by --model solid.
if(TARGET tofu_bench_capacity)
  add_test(NAME bench_capacity_goes_past_misses COMMAND tofu_bench_capacity --rate 1e12 --max 0.06)
  set_tests_properties(bench_capacity_goes_past_misses PROPERTIES PASS_REGULAR_EXPRESSION
    "\"largest_springs\": 0, [^\n]*\"boxes_below\": 3, \"threads\": 1, \"model\": \"paper\"")
  add_test(NAME bench_capacity_every_box_holds COMMAND tofu_bench_capacity --rate 0 --max 0.03)
  set_tests_properties(bench_capacity_every_box_holds PROPERTIES PASS_REGULAR_EXPRESSION
    "\"largest_springs\": [1-9][0-9]*, [^\n]*\"fell_below\": false, \"boxes_below\": 0")
  add_test(NAME bench_capacity_solid_model COMMAND tofu_bench_capacity --model solid --rate 1e12 --past 0 --max 0.03)
  set_tests_properties(bench_capacity_solid_model PROPERTIES PASS_REGULAR_EXPRESSION
    "\"model\": \"solid\", \"substeps\": [1-9][0-9]*, \"holds\": false}[^\n]*\n[^\n]*\"boxes_below\": 1, \"threads\": 1, \"model\": \"solid\"")
endif()

# Only tofu_* symbols leave libtofu.so.
add_test(NAME exported_symbols
  COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:tofu> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)

# An outside consumer builds against the installed package, both ways.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)

# The install tree from a scratch prefix: relocation and the docs' examples.
add_subdirectory(install)

add_subdirectory(device)
# The bindings' tests: the C++ header; the C# one lives in bindings/swig.
add_subdirectory(cpp)

# Scenes and tofu-run; recordings and checkpoints; pictures.
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(render)

# The public headers from plain C99.
add_subdirectory(c99)

# The bad input catalogue: one malformed input per class.
add_subdirectory(bad_inputs)

# The stability matrix: every integrator on extreme cases; docs/stability.md.
add_subdirectory(stability)
