# The public headers from plain C99 (-pedantic, no extensions): what a C
# caller of the ABI sees. The only C tests: the rest are C++ (tofu.hpp).
function(tofu_c99_test target source)
  add_executable(${target} ${source})
  set_target_properties(${target} PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror -pedantic)
  target_link_libraries(${target} PRIVATE tofu::tofu m)
endfunction()

# tofu.h: defaults, a press, bad input, the field sizes.
tofu_c99_test(tofu_c99_test test_c_api.c)
add_test(NAME c99_api COMMAND tofu_c99_test)

# tofu_device.h with the simulated plugin.
if(TARGET tofu_device_simulated)
  tofu_c99_test(tofu_device_c99_test c99_device.c)
  add_dependencies(tofu_device_c99_test tofu_device_simulated)
  add_test(NAME device_c99_api COMMAND tofu_device_c99_test)
  set_tests_properties(device_c99_api PROPERTIES ENVIRONMENT "TOFU_PLUGIN_PATH=${TOFU_PLUGIN_BUILD_DIR}")
endif()

# tofu_io.h, tofu_render.h and tofu_scene.h.
tofu_c99_test(tofu_scene_c99 c99_headers.c)
add_test(NAME scene_headers_c99 COMMAND tofu_scene_c99)

# The AVX2 and scalar paths of the tick give the same bits, and so do the
# carried and the fresh spring forces, and the one sweep and the separate
# spring and node passes: all switched by test hooks.
if(TOFU_TEST_HOOKS)
  add_executable(tofu_state_hash state_hash.c)
  target_link_libraries(tofu_state_hash PRIVATE tofu::tofu)
  add_test(NAME simd_matches_scalar
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:tofu_state_hash> -P ${PROJECT_SOURCE_DIR}/tests/check_simd.cmake)
  add_test(NAME simd_matches_scalar_substeps
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:tofu_state_hash> -DMODEL=substeps
            -P ${PROJECT_SOURCE_DIR}/tests/check_simd.cmake)
  add_test(NAME simd_matches_scalar_solid
    COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:tofu_state_hash> -DMODEL=solid
            -P ${PROJECT_SOURCE_DIR}/tests/check_simd.cmake)
else()
  message(STATUS "simd_matches_scalar skipped: TOFU_TEST_HOOKS is off")
endif()
