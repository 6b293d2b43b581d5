# Each example is a stand-alone program using only the public headers.
foreach(name haptic_loop paper_cube_press paper_meshes)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE tofu::tofu m)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
endforeach()
