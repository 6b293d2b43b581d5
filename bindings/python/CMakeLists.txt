# The Python extension libtofu._core, built by scikit-build-core (see
# pyproject.toml). It builds libtofu from the repository sources and installs
# libtofu.so next to the extension (found through an $ORIGIN rpath), plus the
# simulated device plugin in libtofu/tofu/plugins, where libtofu looks for
# plugins beside itself (docs/devices.md): no TOFU_PLUGIN_PATH needed.
cmake_minimum_required(VERSION 3.20)
project(libtofu_python LANGUAGES C CXX)

set(TOFU_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. CACHE PATH "the libtofu repository")
set(TOFU_BUILD_TESTS OFF)
set(TOFU_BUILD_EXAMPLES OFF)
set(TOFU_BUILD_BENCH OFF)
set(TOFU_WITH_SWIG OFF)
# scikit-build-core configures with a new temporary CMAKE_INSTALL_PREFIX each
# time; the library compiles its install folder in (TOFU_INSTALL_PLUGIN_DIR),
# so without a fixed prefix every pip run would rebuild it all. The wheel is
# still installed by `cmake --install --prefix`.
set(CMAKE_INSTALL_PREFIX /usr/local)
add_subdirectory(${TOFU_SOURCE_ROOT} libtofu EXCLUDE_FROM_ALL)
# Inside the wheel the library is one plain file, libtofu.so (a wheel cannot
# hold the libtofu.so.0 -> libtofu.so.0.2.0 symlinks): no SONAME versioning
# for this private copy.
set_property(TARGET tofu PROPERTY VERSION)
set_property(TARGET tofu PROPERTY SOVERSION)

set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(_core MODULE src/module.cpp src/common.cpp src/mesh.cpp src/world.cpp src/scene.cpp
                    src/device.cpp src/io.cpp)
target_link_libraries(_core PRIVATE tofu::tofu)
target_compile_features(_core PRIVATE cxx_std_17)
set_target_properties(_core PROPERTIES INSTALL_RPATH "$ORIGIN" BUILD_WITH_INSTALL_RPATH OFF)
# DT_RPATH, not DT_RUNPATH: the package's own libtofu.so is searched before
# LD_LIBRARY_PATH, so another libtofu on that path (an install prefix) never
# stands in for it.
target_link_options(_core PRIVATE "LINKER:--disable-new-dtags")

install(TARGETS _core LIBRARY DESTINATION libtofu COMPONENT python)
install(TARGETS tofu LIBRARY DESTINATION libtofu COMPONENT python)
if(TARGET tofu_device_simulated)
  add_dependencies(_core tofu_device_simulated)
  install(TARGETS tofu_device_simulated LIBRARY DESTINATION libtofu/tofu/plugins COMPONENT python)
endif()
