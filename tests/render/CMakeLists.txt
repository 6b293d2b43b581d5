# OSMesa pictures: the visible surface, the tool, the ground, PNG. The tests
# ask the library whether OSMesa is built (TOFU_E_UNSUPPORTED) and check the
# stub's sentence when it is not.
add_executable(tofu_render_tests test_render.cpp)
target_link_libraries(tofu_render_tests PRIVATE tofu::cpp GTest::gtest_main tofu_warnings)
target_compile_definitions(tofu_render_tests PRIVATE TOFU_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
if(TOFU_HAVE_OSMESA)
  target_compile_definitions(tofu_render_tests PRIVATE TOFU_TEST_HAVE_OSMESA=1)
endif()
gtest_discover_tests(tofu_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
