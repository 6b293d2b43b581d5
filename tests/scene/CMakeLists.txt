# Scenes, tofu-run, HDF5 recordings and checkpoints, OSMesa pictures.
# Each test asks the library whether its part is built (TOFU_E_UNSUPPORTED)
# and checks the stub's sentence when it is not.
add_executable(tofu_scene_tests test_abi_growth.cpp test_hdf5_isolation.cpp test_io.cpp test_recording_damage.cpp
  test_render.cpp test_scene.cpp test_scene_loop.cpp)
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
  # To write deliberately malformed files.
  target_link_libraries(tofu_scene_tests PRIVATE HDF5::HDF5)
  target_compile_definitions(tofu_scene_tests PRIVATE TOFU_TEST_HAVE_HDF5=1)
endif()
if(TOFU_HAVE_OSMESA)
  target_compile_definitions(tofu_scene_tests PRIVATE TOFU_TEST_HAVE_OSMESA=1)
endif()
if(TOFU_HAVE_SCENE)
  target_compile_definitions(tofu_scene_tests PRIVATE TOFU_TEST_HAVE_SCENE=1)
endif()
if(TOFU_TEST_HOOKS)  # the library's TOFU_HDF5_CHECK_FAULT
  target_compile_definitions(tofu_scene_tests PRIVATE TOFU_TEST_HAVE_HOOKS=1)
endif()
gtest_discover_tests(tofu_scene_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# tofu-run end to end, and the recording read back with h5py.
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
  # The recording in VTK's XDMF reader and meshio (both in the project venv,
  # `make python`): no error line, per-frame cell and point data, the tool.
  if(TOFU_HAVE_HDF5)
    add_test(NAME recording_viewers
      COMMAND ${PROJECT_BINARY_DIR}/venv/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/test_recording_viewers.py
              $<TARGET_FILE:tofu-run> ${CMAKE_CURRENT_BINARY_DIR}/work-viewers)
    set_tests_properties(recording_viewers PROPERTIES TIMEOUT 600)
  endif()
  if(TOFU_HAVE_HDF5)
    set(TOFU_H5PY_PYTHON "")
    foreach(candidate /usr/bin/python3 python3)
      if(NOT TOFU_H5PY_PYTHON)
        execute_process(COMMAND ${candidate} -c "import h5py, numpy" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
        if(rc EQUAL 0)
          set(TOFU_H5PY_PYTHON ${candidate})
        endif()
      endif()
    endforeach()
    if(TOFU_H5PY_PYTHON)
      add_test(NAME recording_h5py
        COMMAND ${TOFU_H5PY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_recording_h5py.py
                $<TARGET_FILE:tofu-run> ${CMAKE_CURRENT_BINARY_DIR}/work-h5py)
      set_tests_properties(recording_h5py PROPERTIES TIMEOUT 300)
    else()
      message(STATUS "recording_h5py test skipped: no python3 with h5py and numpy (python3-h5py)")
    endif()
  endif()
endif()

# The three headers from plain C99.
add_executable(tofu_scene_c99 c99_headers.c)
set_target_properties(tofu_scene_c99 PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_compile_options(tofu_scene_c99 PRIVATE -Wall -Wextra -Werror -pedantic)
target_link_libraries(tofu_scene_c99 PRIVATE tofu::tofu)
add_test(NAME scene_headers_c99 COMMAND tofu_scene_c99)
