# The `celkit` command line.
add_executable(celkit_cli celkit.cpp backend_choice.cpp cmd_devices.cpp cmd_filter.cpp cmd_diffuse.cpp cmd_bench.cpp bench_laplace.cpp)
set_target_properties(celkit_cli PROPERTIES OUTPUT_NAME celkit)
target_link_libraries(celkit_cli PRIVATE celkit CLI11::CLI11)
