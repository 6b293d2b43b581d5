# Each examples/*.c is a stand-alone program using only the public headers.
file(GLOB TOFU_EXAMPLES CONFIGURE_DEPENDS *.c)
foreach(src IN LISTS TOFU_EXAMPLES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tofu::tofu m)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
endforeach()
