# tofu::cpp: the header-only C++17 wrapper over tofu::tofu.
add_library(tofu_cpp INTERFACE)
add_library(tofu::cpp ALIAS tofu_cpp)
target_include_directories(tofu_cpp INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tofu>)
target_compile_features(tofu_cpp INTERFACE cxx_std_17)
target_link_libraries(tofu_cpp INTERFACE tofu::tofu)
install(FILES tofu.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tofu)
