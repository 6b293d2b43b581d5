# HDF5 recordings and checkpoints: writing, reading back, damaged files, the
# isolated check. Each test asks the library whether HDF5 is built
# (TOFU_E_UNSUPPORTED) and checks the stub's sentence when it is not.
add_executable(tofu_io_tests test_hdf5_isolation.cpp test_io.cpp test_recording_damage.cpp)
target_link_libraries(tofu_io_tests PRIVATE tofu::cpp GTest::gtest_main tofu_warnings)
target_compile_definitions(tofu_io_tests PRIVATE
  TOFU_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  TOFU_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(TOFU_HAVE_HDF5)
  # To write deliberately malformed files.
  target_link_libraries(tofu_io_tests PRIVATE HDF5::HDF5)
  target_compile_definitions(tofu_io_tests PRIVATE TOFU_TEST_HAVE_HDF5=1)
endif()
if(TOFU_TEST_HOOKS)  # the library's TOFU_HDF5_CHECK_FAULT
  target_compile_definitions(tofu_io_tests PRIVATE TOFU_TEST_HAVE_HOOKS=1)
endif()
gtest_discover_tests(tofu_io_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# A recording that tofu-run wrote, read back by other readers.
if(TARGET tofu-run)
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
