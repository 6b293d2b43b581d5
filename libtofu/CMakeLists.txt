# libtofu.so: one folder per layer, each using only those before it:
# core -> mesh -> sim -> (device, io, render) -> scene.
set(TOFU_CORE_SOURCES src/core/error.cpp src/core/version.cpp)
set(TOFU_MESH_SOURCES
  src/mesh/finish.cpp
  src/mesh/lattice.cpp
  src/mesh/mesh_api.cpp
  src/mesh/mesh_io.cpp
  src/mesh/relax.cpp
  src/mesh/shape.cpp
  src/mesh/triangle_surface.cpp)
set(TOFU_SIM_SOURCES
  src/sim/contact.cpp
  src/sim/energy.cpp
  src/sim/energy_avx2.cpp
  src/sim/guard.cpp
  src/sim/integrate_exponential.cpp
  src/sim/integrate_exponential_avx2.cpp
  src/sim/integrate_implicit.cpp
  src/sim/integrate_symplectic.cpp
  src/sim/integrate_xpbd.cpp
  src/sim/integrators.cpp
  src/sim/reaction.cpp
  src/sim/solid.cpp
  src/sim/solid_patch.cpp
  src/sim/solid_avx2.cpp
  src/sim/solid_avx512.cpp
  src/sim/spring_pass.cpp
  src/sim/spring_pass_avx2.cpp
  src/sim/stable_time_step.cpp
  src/sim/tick.cpp
  src/sim/tool_convex_hull.cpp
  src/sim/tool_shape.cpp
  src/sim/visible_surface.cpp
  src/sim/warm_up.cpp
  src/sim/wavefront_pass.cpp
  src/sim/worker_pool.cpp
  src/sim/world_api.cpp)
set(TOFU_DEVICE_SOURCES
  src/device/device.cpp
  src/device/device_list.cpp
  src/device/plugin_loader.cpp
  src/device/runner.cpp)
# The optional parts: the real sources when found, else stubs returning
# TOFU_E_UNSUPPORTED (src/unsupported/). Defaults are built either way.
if(TOFU_HAVE_HDF5)
  set(TOFU_IO_SOURCES
    src/io/checkpoint.cpp
    src/io/def_attributes.cpp
    src/io/defaults.cpp
    src/io/h5_image.cpp
    src/io/h5_isolate.cpp
    src/io/recording.cpp)
else()
  set(TOFU_IO_SOURCES src/io/defaults.cpp src/unsupported/io.cpp)
endif()
if(TOFU_HAVE_OSMESA)
  set(TOFU_RENDER_SOURCES src/render/defaults.cpp src/render/png.cpp src/render/renderer.cpp)
else()
  set(TOFU_RENDER_SOURCES src/render/defaults.cpp src/unsupported/render.cpp)
endif()
if(TOFU_HAVE_SCENE)
  set(TOFU_SCENE_SOURCES src/scene/scene_parse.cpp src/scene/scene_run.cpp)
  if(TOFU_HAVE_GIF)  # the movie's writer, else a stub that says what to install
    list(APPEND TOFU_SCENE_SOURCES src/scene/gif.cpp)
  else()
    list(APPEND TOFU_SCENE_SOURCES src/unsupported/gif.cpp)
  endif()
else()
  set(TOFU_SCENE_SOURCES src/unsupported/scene.cpp)
endif()

add_library(tofu SHARED ${TOFU_CORE_SOURCES} ${TOFU_MESH_SOURCES} ${TOFU_SIM_SOURCES}
                        ${TOFU_DEVICE_SOURCES} ${TOFU_IO_SOURCES} ${TOFU_RENDER_SOURCES}
                        ${TOFU_SCENE_SOURCES})
add_library(tofu::tofu ALIAS tofu)
set_target_properties(tofu PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  C_VISIBILITY_PRESET hidden
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(tofu PRIVATE TOFU_BUILDING_LIBRARY)
# sqrt without errno lets the hot loops vectorize; results are unchanged.
# No fused multiply-add behind the code's back: GCC would contract the
# vector intrinsics (plain vector arithmetic inside) where the target has FMA,
# and the scalar loops differently, and the SIMD and scalar paths must agree.
target_compile_options(tofu PRIVATE -fno-math-errno -ffp-contract=off)
# One layout of every struct in every unit: Eigen aligns its fixed-size types
# (the pose's quaternion) to 32 B where a unit is built with -mavx2, to 16 B
# elsewhere, which would move tofu_world's members between the vector units
# and the rest (sim/pose.h checks it).
target_compile_definitions(tofu PRIVATE EIGEN_MAX_STATIC_ALIGN_BYTES=16)
# The vector loops (the spring pass, the exponential node pass, the solid's elements) have units of
# their own, the only ones built with -mavx2 (-mavx512f); the library calls them when the CPU has
# AVX2 (AVX-512F) (sim/simd.h).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(src/sim/spring_pass_avx2.cpp src/sim/integrate_exponential_avx2.cpp src/sim/energy_avx2.cpp
                              PROPERTIES COMPILE_OPTIONS "-mavx2")
  # The solid's law fuses its multiply-adds (sim/solid_law.h): AVX2 with FMA.
  set_source_files_properties(src/sim/solid_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  # GCC 12 warns inside its own _mm512_insertf64x4 (the undefined upper half it starts from).
  set_source_files_properties(src/sim/solid_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-Wno-maybe-uninitialized")
endif()
target_include_directories(tofu
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
          ${PROJECT_SOURCE_DIR}/bindings/cpp)  # tofu.hpp's RAII owners: scene/ holds the public ABI's handles in them
target_link_libraries(tofu PRIVATE Eigen3::Eigen Threads::Threads tofu_warnings ${CMAKE_DL_LIBS})
# Keep the C++ runtime's and Eigen's symbols out of the ABI.
target_link_options(tofu PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:--no-undefined"
                    "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/tofu.map")
set_property(TARGET tofu APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tofu.map)
if(nlohmann_json_FOUND)
  target_link_libraries(tofu PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(tofu PRIVATE TOFU_HAVE_JSON=1)
endif()
if(TOFU_TEST_HOOKS)
  target_compile_definitions(tofu PRIVATE TOFU_TEST_HOOKS=1)
endif()
# The fuzz build's coverage counters cross into the HDF5 check's child
# process and back (io/h5_isolate.cpp).
if(TOFU_BUILD_FUZZ)
  target_compile_definitions(tofu PRIVATE TOFU_FUZZ_BUILD=1)
endif()
# Plugins are found beside the loaded library (<libdir>/tofu/plugins, where
# plugins/ installs them), then in this build's plugins/ when the library is
# the build's own, then along TOFU_PLUGIN_PATH (device/plugin_loader.cpp).
target_compile_definitions(tofu PRIVATE
  TOFU_PLUGIN_SUBDIR="tofu/plugins"
  TOFU_BUILD_LIBRARY_DIR="$<TARGET_FILE_DIR:tofu>"
  TOFU_BUILD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
if(TOFU_HAVE_HDF5)
  target_link_libraries(tofu PRIVATE HDF5::HDF5)
  target_compile_definitions(tofu PRIVATE TOFU_HAVE_HDF5=1)
endif()
if(TOFU_HAVE_OSMESA)
  target_link_libraries(tofu PRIVATE PkgConfig::OSMESA PNG::PNG)
  target_compile_definitions(tofu PRIVATE TOFU_HAVE_OSMESA=1)
endif()
if(TOFU_HAVE_SCENE AND TOFU_HAVE_GIF)
  target_link_libraries(tofu PRIVATE GIF::GIF)
endif()
if(TOFU_HAVE_CCD)
  target_link_libraries(tofu PRIVATE PkgConfig::CCD)
  target_compile_definitions(tofu PRIVATE TOFU_HAVE_CCD=1)
endif()

# --- install: headers, library, CMake package, pkg-config --------------------
install(TARGETS tofu EXPORT tofuTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/tofu DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT tofuTargets NAMESPACE tofu:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tofu)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/tofuConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tofuConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tofu)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tofuConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tofuConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/tofuConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tofu)
# A relocatable .pc: the prefix is found from where the file sits.
file(RELATIVE_PATH TOFU_PC_PREFIX_FROM_PCDIR /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
configure_file(${PROJECT_SOURCE_DIR}/cmake/tofu.pc.in ${CMAKE_CURRENT_BINARY_DIR}/tofu.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tofu.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
