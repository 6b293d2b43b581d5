# tofu-run: runs a scene file (or the embedded paper cube press) and prints
# a summary. Public headers only.
add_executable(tofu-run main.c)
target_link_libraries(tofu-run PRIVATE tofu::tofu m)
target_compile_options(tofu-run PRIVATE -Wall -Wextra $<$<BOOL:${TOFU_WARNINGS_AS_ERRORS}>:-Werror>)
install(TARGETS tofu-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
