# Scenes and tofu-run: parsing, the scene loop (on_tick, the caller's world),
# the ABI's growth rules. Each test asks the library whether its part is built
# (TOFU_E_UNSUPPORTED) and checks the stub's sentence when it is not.
add_executable(tofu_scene_tests test_abi_growth.cpp test_scene.cpp test_scene_loop.cpp)
target_link_libraries(tofu_scene_tests PRIVATE tofu::cpp GTest::gtest_main tofu_warnings)
target_compile_definitions(tofu_scene_tests PRIVATE
  TOFU_TEST_SCENES_DIR="${PROJECT_SOURCE_DIR}/examples/scenes"
  TOFU_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  TOFU_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(TARGET tofu_device_simulated)
  add_dependencies(tofu_scene_tests tofu_device_simulated)
  target_compile_definitions(tofu_scene_tests PRIVATE
    TOFU_TEST_SIMULATED_PLUGIN="$<TARGET_FILE:tofu_device_simulated>")
endif()
if(TARGET tofu_device_echo)  # tests/device's echo plugin
  add_dependencies(tofu_scene_tests tofu_device_echo)
  target_compile_definitions(tofu_scene_tests PRIVATE TOFU_TEST_ECHO_PLUGIN="$<TARGET_FILE:tofu_device_echo>")
endif()
if(TOFU_HAVE_HDF5)
  target_compile_definitions(tofu_scene_tests PRIVATE TOFU_TEST_HAVE_HDF5=1)
endif()
if(TOFU_HAVE_OSMESA)
  target_compile_definitions(tofu_scene_tests PRIVATE TOFU_TEST_HAVE_OSMESA=1)
endif()
if(TOFU_HAVE_SCENE)
  target_compile_definitions(tofu_scene_tests PRIVATE TOFU_TEST_HAVE_SCENE=1)
endif()
gtest_discover_tests(tofu_scene_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# tofu-run end to end.
if(TARGET tofu-run)
  add_test(NAME tofu_run_help COMMAND tofu-run --help)
  add_test(NAME tofu_run_bad_scene COMMAND tofu-run ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_radius.json)
  set_tests_properties(tofu_run_bad_scene PROPERTIES WILL_FAIL TRUE)
  # Options, --set, CSV floats (pandas from the project venv when it is
  # there), full disk, refusals at parse, non-regular scene files, Ctrl-C.
  add_test(NAME tofu_run_cli
    COMMAND sh -c "py=${PROJECT_BINARY_DIR}/venv/bin/python; test -x \"$py\" || py=python3; exec \"$py\" \"$@\""
            sh ${CMAKE_CURRENT_SOURCE_DIR}/test_tofu_run_cli.py $<TARGET_FILE:tofu-run> ${CMAKE_CURRENT_BINARY_DIR}/work-cli)
  set_tests_properties(tofu_run_cli PROPERTIES TIMEOUT 600)
endif()

