# The AVX-512 and AVX2 kernels and the scalar loops must give the same bits
# (on a CPU without AVX-512 the first two runs take the same path), the
# AVX-512 pass's corners loaded by gathers or by loads too, and so must
# a tick that starts from the forces the last one left (patched where bodies
# moved nodes) and one that computes them afresh, and the spring and node
# passes run as one sweep (sim/wavefront_pass.h) or one after the other.
# MODEL (optional): "solid" for the solid model's element pass, "substeps"
# for the paper's model at 3 substeps a tick.
execute_process(COMMAND ${PROGRAM} ${MODEL} OUTPUT_VARIABLE simd RESULT_VARIABLE rc1)
execute_process(COMMAND ${CMAKE_COMMAND} -E env TOFU_NO_SIMD=1 ${PROGRAM} ${MODEL} OUTPUT_VARIABLE scalar RESULT_VARIABLE rc2)
execute_process(COMMAND ${CMAKE_COMMAND} -E env TOFU_FRESH_SPRING_FORCES=1 ${PROGRAM} ${MODEL} OUTPUT_VARIABLE fresh RESULT_VARIABLE rc3)
execute_process(COMMAND ${CMAKE_COMMAND} -E env TOFU_NO_AVX512=1 ${PROGRAM} ${MODEL} OUTPUT_VARIABLE avx2 RESULT_VARIABLE rc4)
execute_process(COMMAND ${CMAKE_COMMAND} -E env TOFU_SEPARATE_SPRING_PASS=1 ${PROGRAM} ${MODEL}
                OUTPUT_VARIABLE separate RESULT_VARIABLE rc5)
execute_process(COMMAND ${CMAKE_COMMAND} -E env TOFU_NO_GATHERS=1 ${PROGRAM} ${MODEL} OUTPUT_VARIABLE loads RESULT_VARIABLE rc6)
if(NOT rc1 EQUAL 0 OR NOT rc2 EQUAL 0 OR NOT rc3 EQUAL 0 OR NOT rc4 EQUAL 0 OR NOT rc5 EQUAL 0 OR NOT rc6 EQUAL 0)
  message(FATAL_ERROR "state_hash failed")
endif()
if(NOT simd STREQUAL scalar)
  message(FATAL_ERROR "SIMD and scalar paths differ: ${simd} vs ${scalar}")
endif()
if(NOT simd STREQUAL avx2)
  message(FATAL_ERROR "AVX-512 and AVX2 paths differ: ${simd} vs ${avx2}")
endif()
if(NOT simd STREQUAL loads)
  message(FATAL_ERROR "AVX-512 corners by gathers and by loads differ: ${simd} vs ${loads}")
endif()
if(NOT simd STREQUAL fresh)
  message(FATAL_ERROR "carried and fresh spring forces differ: ${simd} vs ${fresh}")
endif()
if(NOT simd STREQUAL separate)
  message(FATAL_ERROR "one sweep and separate spring and node passes differ: ${simd} vs ${separate}")
endif()
message(STATUS "SIMD, scalar, gathers or loads, fresh forces and separate passes: ${simd}")
