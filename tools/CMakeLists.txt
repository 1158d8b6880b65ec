# The `celkit` command line.
add_executable(celkit_cli celkit.cpp backend_choice.cpp cmd_devices.cpp cmd_filter.cpp cmd_diffuse.cpp cmd_bench.cpp
  bench_laplace.cpp cmd_distance.cpp bench_distance.cpp)
set_target_properties(celkit_cli PROPERTIES OUTPUT_NAME celkit)
target_link_libraries(celkit_cli PRIVATE celkit CLI11::CLI11)

# Optional: OpenCV's distance transform as a yardstick in `celkit bench distance` (not required).
find_package(OpenCV QUIET COMPONENTS core imgproc)
if(OpenCV_FOUND)
  target_compile_definitions(celkit_cli PRIVATE CELKIT_HAVE_OPENCV)
  target_include_directories(celkit_cli SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(celkit_cli PRIVATE ${OpenCV_LIBS})
endif()
