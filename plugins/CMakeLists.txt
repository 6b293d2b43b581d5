# Device plugins: shared libraries libtofu_device_<name>.so that libtofu
# opens at run time (see libtofu/include/tofu/tofu_plugin.h). They see only
# the public headers and never link libtofu. Built into
# ${CMAKE_BINARY_DIR}/plugins (tests point TOFU_PLUGIN_PATH there) and
# installed into <libdir>/tofu/plugins, where tofu_device_open looks last.
if(NOT nlohmann_json_FOUND)
  message(STATUS "device plugins skipped: nlohmann_json not found")
  return()
endif()

set(TOFU_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/plugins CACHE INTERNAL "where plugins are built")

# tofu_add_device_plugin(<name> SOURCES ... [OUTPUT_DIR dir] [NO_INSTALL])
function(tofu_add_device_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIR" "SOURCES" ${ARGN})
  if(NOT ARG_OUTPUT_DIR)
    set(ARG_OUTPUT_DIR ${TOFU_PLUGIN_BUILD_DIR})
  endif()
  set(target tofu_device_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES
    PREFIX "lib" OUTPUT_NAME tofu_device_${name} SUFFIX ".so"
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIR}
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  # Only the public headers, plus the plugins' shared JSON config helpers and
  # the strict JSON reader they share with scene files (header-only, public tofu.h only).
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/libtofu/include
                                               ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common
                                               ${PROJECT_SOURCE_DIR}/libtofu/src/core/json)
  target_link_libraries(${target} PRIVATE tofu_warnings)
  target_link_options(${target} PRIVATE "LINKER:--no-undefined")
  # The loader refuses a plugin writable by group or others: do not let a
  # permissive umask produce one.
  add_custom_command(TARGET ${target} POST_BUILD COMMAND chmod go-w $<TARGET_FILE:${target}>)
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tofu/plugins)
  endif()
endfunction()

add_subdirectory(simulated)
add_subdirectory(phantom)
