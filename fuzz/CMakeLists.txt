# libFuzzer targets for every reader of outside data (see
# docs/reliability.md). Only with TOFU_BUILD_FUZZ=ON, in a clang build of its
# own (fuzz/sanitizers.cmake instruments the library and plugins too):
#   make fuzz        each target for a fixed number of runs (CI)
#   make fuzz-long   each target for FUZZ_TIME seconds (600)
# fuzz/run.sh runs them: seeds from tests/data, examples/scenes,
# tests/bad_inputs, fuzz/seeds and tofu_fuzz_make_seeds.
function(tofu_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEFINES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE tofu::cpp ${TOFU_FUZZ_LIBFUZZER} ${CMAKE_DL_LIBS})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bin)
endfunction()

tofu_add_fuzzer(fuzz_obj SOURCES fuzz_mesh_file.cpp DEFINES TOFU_FUZZ_EXT=".obj")
tofu_add_fuzzer(fuzz_stl SOURCES fuzz_mesh_file.cpp DEFINES TOFU_FUZZ_EXT=".stl")
tofu_add_fuzzer(fuzz_mesh_from_tets SOURCES fuzz_mesh_from_tets.cpp)
tofu_add_fuzzer(fuzz_scene SOURCES fuzz_scene.cpp)
if(TARGET tofu_device_simulated)
  tofu_add_fuzzer(fuzz_device_config SOURCES fuzz_device_config.cpp
                  DEFINES TOFU_FUZZ_PLUGIN_DIR="${TOFU_PLUGIN_BUILD_DIR}")
  add_dependencies(fuzz_device_config tofu_device_simulated)
endif()
if(TOFU_HAVE_HDF5)
  tofu_add_fuzzer(fuzz_checkpoint SOURCES fuzz_checkpoint.cpp)
  tofu_add_fuzzer(fuzz_recording SOURCES fuzz_recording.cpp)
  # The seed checkpoints and recording (a plain program, no libFuzzer main).
  add_executable(tofu_fuzz_make_seeds make_seeds.cpp)
  target_link_libraries(tofu_fuzz_make_seeds PRIVATE tofu::cpp)
  set_target_properties(tofu_fuzz_make_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/bin)
endif()
if(NOT TOFU_HAVE_SCENE)
  message(STATUS "fuzz_scene: the scene part is not built, the target only sees TOFU_E_UNSUPPORTED")
endif()
