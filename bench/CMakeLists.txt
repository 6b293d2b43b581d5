# Benchmarks (Google Benchmark): `make bench` prints the table.
add_executable(tofu_bench bench_tick.cpp)
target_link_libraries(tofu_bench PRIVATE tofu::tofu benchmark::benchmark tofu_warnings)
