# The stability matrix (every integrator on extreme cases):
# tests/stability/make_table.sh runs it with TOFU_STABILITY_TABLE set and
# writes docs/stability.md.
add_executable(tofu_stability_tests stability_matrix.cpp)
target_link_libraries(tofu_stability_tests PRIVATE tofu::cpp GTest::gtest_main tofu_warnings)
gtest_discover_tests(tofu_stability_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS stability)
