# The bad input catalogue: catalogue.tsv lists one malformed
# input per class and the status and message it must produce; one ctest
# test per row (gtest_discover_tests), each run in a child process.
add_executable(tofu_bad_inputs_test test_bad_inputs.cpp)
target_link_libraries(tofu_bad_inputs_test PRIVATE tofu::tofu GTest::gtest_main tofu_warnings)
target_compile_definitions(tofu_bad_inputs_test PRIVATE
  TOFU_BAD_INPUTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  TOFU_BAD_INPUTS_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
if(TOFU_HAVE_HDF5)
  # To make the malformed checkpoints and recordings from valid ones.
  target_link_libraries(tofu_bad_inputs_test PRIVATE HDF5::HDF5)
  target_compile_definitions(tofu_bad_inputs_test PRIVATE TOFU_TEST_HAVE_HDF5=1)
endif()
set(TOFU_BAD_INPUTS_ENV "TOFU_PLUGIN_PATH=${TOFU_PLUGIN_BUILD_DIR}")
if(TARGET tofu_device_simulated)
  add_dependencies(tofu_bad_inputs_test tofu_device_simulated)
endif()
# PRE_TEST: the rows are read when ctest runs, so an edited catalogue needs no rebuild.
gtest_discover_tests(tofu_bad_inputs_test DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST TEST_PREFIX "BadInputs."
  PROPERTIES TIMEOUT 300 ENVIRONMENT "${TOFU_BAD_INPUTS_ENV}")
