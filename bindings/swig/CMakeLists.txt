# The C# binding: SWIG generates Tofu.Native from tofu.i and the native glue
# library libtofu_csharp.so; mcs (Mono) compiles it with Tofu.cs into the
# managed assembly Tofu.dll. Skipped, with a line in the feature summary,
# when swig or Mono is not found.
find_package(SWIG 4.0 COMPONENTS csharp)
find_program(TOFU_MCS mcs)
find_program(TOFU_MONO mono)
set(TOFU_HAVE_SWIG OFF)
if(SWIG_FOUND AND SWIG_csharp_FOUND AND TOFU_MCS AND TOFU_MONO)
  set(TOFU_HAVE_SWIG ON)
endif()
add_feature_info(TOFU_WITH_SWIG TOFU_HAVE_SWIG "C# binding (SWIG + Mono: swig, mono-mcs, mono-runtime)")
if(NOT TOFU_HAVE_SWIG)
  message(STATUS "C# binding skipped: needs swig 4, mcs and mono")
  return()
endif()

if(POLICY CMP0122)
  cmake_policy(SET CMP0122 NEW)  # lib<name>.so for the glue library
endif()
include(UseSWIG)
set(TOFU_CS_DIR ${CMAKE_BINARY_DIR}/csharp)  # the assembly, its glue library, the test programs
set(TOFU_CS_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_property(SOURCE tofu.i PROPERTY INCLUDE_DIRECTORIES ${PROJECT_SOURCE_DIR}/libtofu/include)
set_property(SOURCE tofu.i PROPERTY COMPILE_OPTIONS -namespace Tofu.Native -dllimport tofu_csharp)
# SWIG reads the public headers: a change to them regenerates the wrapper.
set(TOFU_PUBLIC_HEADERS)
foreach(h tofu tofu_device tofu_export tofu_io tofu_plugin tofu_render tofu_scene)
  list(APPEND TOFU_PUBLIC_HEADERS ${PROJECT_SOURCE_DIR}/libtofu/include/tofu/${h}.h)
endforeach()
set_property(SOURCE tofu.i PROPERTY DEPENDS ${TOFU_PUBLIC_HEADERS})
swig_add_library(tofu_csharp TYPE MODULE LANGUAGE csharp SOURCES tofu.i
  OUTPUT_DIR ${TOFU_CS_SOURCES} OUTFILE_DIR ${CMAKE_CURRENT_BINARY_DIR}/wrap)
target_link_libraries(tofu_csharp PRIVATE tofu::tofu)
set_target_properties(tofu_csharp PROPERTIES PREFIX "lib" OUTPUT_NAME tofu_csharp
  LIBRARY_OUTPUT_DIRECTORY ${TOFU_CS_DIR} C_VISIBILITY_PRESET default)
# Installed in <libdir>/tofu/csharp, it finds libtofu two folders up.
set_target_properties(tofu_csharp PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
install(TARGETS tofu_csharp LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tofu/csharp)

# The assembly: everything SWIG wrote plus the idiomatic layer. SWIG's file
# list depends on the interface, so mcs takes the folder.
add_custom_command(OUTPUT ${TOFU_CS_DIR}/Tofu.dll
  COMMAND ${TOFU_MCS} -nologo -warn:0 -target:library -out:${TOFU_CS_DIR}/Tofu.dll
          -recurse:${TOFU_CS_SOURCES}/*.cs ${CMAKE_CURRENT_SOURCE_DIR}/Tofu.cs
  DEPENDS tofu_csharp ${CMAKE_CURRENT_SOURCE_DIR}/Tofu.cs ${CMAKE_CURRENT_SOURCE_DIR}/tofu.i
  COMMENT "Compiling the C# assembly Tofu.dll")
add_custom_target(tofu_csharp_assembly ALL DEPENDS ${TOFU_CS_DIR}/Tofu.dll)
install(FILES ${TOFU_CS_DIR}/Tofu.dll DESTINATION ${CMAKE_INSTALL_LIBDIR}/tofu/csharp)

# Tests: docs/csharp.md's example (the cube press) and the binding's own checks,
# compiled with mcs and run with mono.
if(TOFU_BUILD_TESTS)
  include(${PROJECT_SOURCE_DIR}/bindings/extract_code_block.cmake)
  tofu_extract_code_block(${PROJECT_SOURCE_DIR}/docs/csharp.md csharp ${TOFU_CS_DIR}/DocExample.cs)
  set(programs DocExample ${TOFU_CS_DIR}/DocExample.cs
               TofuTests ${PROJECT_SOURCE_DIR}/tests/csharp/TofuTests.cs)
  set(env "LD_LIBRARY_PATH=${TOFU_CS_DIR}")
  if(DEFINED TOFU_PLUGIN_BUILD_DIR)
    list(APPEND env "TOFU_PLUGIN_PATH=${TOFU_PLUGIN_BUILD_DIR}")
  endif()
  while(programs)
    list(POP_FRONT programs name source)
    add_custom_command(OUTPUT ${TOFU_CS_DIR}/${name}.exe
      COMMAND ${TOFU_MCS} -nologo -out:${TOFU_CS_DIR}/${name}.exe -r:${TOFU_CS_DIR}/Tofu.dll ${source}
      DEPENDS ${source} ${TOFU_CS_DIR}/Tofu.dll
      COMMENT "Compiling the C# test ${name}.exe")
    add_custom_target(tofu_csharp_${name} ALL DEPENDS ${TOFU_CS_DIR}/${name}.exe)
    add_test(NAME csharp_${name} COMMAND ${TOFU_MONO} ${TOFU_CS_DIR}/${name}.exe
             WORKING_DIRECTORY ${TOFU_CS_DIR})
    set_tests_properties(csharp_${name} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300)
  endwhile()
endif()
