# Included by the top-level CMakeLists.txt when TOFU_BUILD_FUZZ is ON, before
# the library: every target of this build (libtofu, the plugins, the fuzz
# targets) is compiled with libFuzzer's coverage and ASan + UBSan.
#
# Configure it in its own folder with clang (make fuzz does this):
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DTOFU_BUILD_FUZZ=ON
#
# libtofu.so and the plugins are shared objects linked with --no-undefined,
# so the sanitizer runtime is the shared one (-shared-libsan), found at run
# time through an rpath. The fuzz executables link libFuzzer's archive
# themselves (fuzz/CMakeLists.txt) instead of -fsanitize=fuzzer, which would
# put libstdc++ before the ASan runtime in the load order.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TOFU_BUILD_FUZZ needs clang: configure a fresh folder with "
                      "CC=clang CXX=clang++ (Debian: apt-get install clang libclang-rt-14-dev)")
endif()
execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-runtime-dir
                OUTPUT_VARIABLE TOFU_FUZZ_RUNTIME_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
set(TOFU_FUZZ_LIBFUZZER ${TOFU_FUZZ_RUNTIME_DIR}/libclang_rt.fuzzer-x86_64.a)
if(NOT EXISTS ${TOFU_FUZZ_LIBFUZZER})
  message(FATAL_ERROR "libFuzzer not found at ${TOFU_FUZZ_LIBFUZZER} (Debian: libclang-rt-14-dev)")
endif()
set(TOFU_FUZZ_SANITIZERS "address,undefined")
# Warnings are not errors in this build (clang warns about more than gcc),
# but a function that only calls itself is: clang drops such a call, and
# one in the fuzz-only code of io/h5_isolate.cpp went unseen that way.
add_compile_options(-fsanitize=fuzzer-no-link,${TOFU_FUZZ_SANITIZERS} -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g -Werror=infinite-recursion)
add_link_options(-fsanitize=${TOFU_FUZZ_SANITIZERS} -shared-libsan "LINKER:-rpath,${TOFU_FUZZ_RUNTIME_DIR}")
message(STATUS "fuzz build: ASan+UBSan+libFuzzer coverage everywhere; runtime ${TOFU_FUZZ_RUNTIME_DIR}")
