# Device layer tests: loader, host safety, the simulated and phantom
# plugins, the runner. Needs the plugins (nlohmann_json).
if(NOT TARGET tofu_device_simulated)
  message(STATUS "device tests skipped: the plugins are not built")
  return()
endif()

# Test plugins, each a variant of plugin_variants.cpp, in their own folder.
set(TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
set(variants echo nosymbol badabi small large)
set(variant_number 1)
foreach(v IN LISTS variants)
  tofu_add_device_plugin(${v} SOURCES plugin_variants.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR} NO_INSTALL)
  target_compile_definitions(tofu_device_${v} PRIVATE TEST_PLUGIN_VARIANT=${variant_number})
  target_link_libraries(tofu_device_${v} PRIVATE nlohmann_json::nlohmann_json)
  math(EXPR variant_number "${variant_number} + 1")
endforeach()

# The fake OpenHaptics runtime: a libHD.so of its own folder.
add_library(fake_hd SHARED fake_hd.cpp)
set_target_properties(fake_hd PROPERTIES OUTPUT_NAME HD
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fakehd)
target_link_libraries(fake_hd PRIVATE Threads::Threads tofu_warnings)

add_executable(tofu_device_tests test_abi.cpp test_loader.cpp test_phantom.cpp test_runner.cpp
                                 test_runner_ramp.cpp test_safety.cpp test_simulated.cpp)
target_link_libraries(tofu_device_tests PRIVATE tofu::tofu GTest::gtest_main Threads::Threads
                      tofu_warnings ${CMAKE_DL_LIBS})
set(TOFU_TEST_PLUGIN_PATH "${TOFU_PLUGIN_BUILD_DIR}:${TEST_PLUGIN_DIR}")
target_compile_definitions(tofu_device_tests PRIVATE
  TOFU_TEST_PLUGIN_PATH="${TOFU_TEST_PLUGIN_PATH}"
  TOFU_TEST_PLUGIN_DIR="${TEST_PLUGIN_DIR}"
  TOFU_TEST_FAKE_HD="$<TARGET_FILE:fake_hd>"
  TOFU_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
add_dependencies(tofu_device_tests tofu_device_simulated tofu_device_phantom fake_hd)
foreach(v IN LISTS variants)
  add_dependencies(tofu_device_tests tofu_device_${v})
endforeach()
# No device test asserts on a duration, a rate or a jitter, so the runner's
# tests run beside the others; its timing is measured by bench/bench_runner.cpp.
gtest_discover_tests(tofu_device_tests DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 120 ENVIRONMENT "TOFU_PLUGIN_PATH=${TOFU_TEST_PLUGIN_PATH}")

