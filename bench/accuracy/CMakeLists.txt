# Error against run time of the four integrators: bench/accuracy/run.sh
# runs tofu_accuracy and plot.py, writing docs/accuracy.md and its figures.
add_executable(tofu_accuracy accuracy.cpp)
target_link_libraries(tofu_accuracy PRIVATE tofu::tofu tofu_warnings)
