# The `celkit` command line.
add_executable(celkit_cli celkit.cpp backend_choice.cpp backend_policy.cpp cmd_devices.cpp cmd_filter.cpp cmd_diffuse.cpp cmd_bench.cpp bench_filters.cpp
  bench_laplace.cpp cmd_distance.cpp cmd_paint.cpp cmd_render.cpp bench_paint.cpp bench_distance.cpp bench_render.cpp
  bench_animation.cpp cmd_segment.cpp bench_segment.cpp bench_compose.cpp
  segment_choice.cpp cmd_extract.cpp cmd_compose.cpp
  cmd_vectorize.cpp bench_vectorize.cpp bench_model.cpp progress.cpp
  chain_choice.cpp frame_range.cpp frame_records.cpp cmd_chain.cpp cmd_farm.cpp farm_slurm.cpp)
set_target_properties(celkit_cli PROPERTIES OUTPUT_NAME celkit)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the farm manifest
target_link_libraries(celkit_cli PRIVATE celkit celkit_shaders CLI11::CLI11 OpenSSL::Crypto)
# `celkit render` without a scene renders the bundled sample of this source tree.
target_compile_definitions(celkit_cli PRIVATE CELKIT_VERSION_TEXT="${PROJECT_VERSION}" CELKIT_SAMPLE_SCENE="${PROJECT_SOURCE_DIR}/assets/samples/character/scene.json"
  CELKIT_SAMPLE_CARTOON="${PROJECT_SOURCE_DIR}/assets/clipart/beethoveo_ganson.png")

# Optional: OpenCV as a yardstick in `celkit bench distance` and `celkit bench filters` (not required). The
# CMake package comes with Debian's libopencv-dev; libopencv-imgproc-dev alone ships headers and
# libraries only, so look for those too.
find_package(OpenCV QUIET COMPONENTS core imgproc)
if(NOT OpenCV_FOUND)
  find_path(CELKIT_OPENCV_INCLUDE opencv2/imgproc.hpp PATH_SUFFIXES opencv4)
  find_library(CELKIT_OPENCV_CORE opencv_core)
  find_library(CELKIT_OPENCV_IMGPROC opencv_imgproc)
  if(CELKIT_OPENCV_INCLUDE AND CELKIT_OPENCV_CORE AND CELKIT_OPENCV_IMGPROC)
    set(OpenCV_FOUND TRUE)
    set(OpenCV_INCLUDE_DIRS ${CELKIT_OPENCV_INCLUDE})
    set(OpenCV_LIBS ${CELKIT_OPENCV_IMGPROC} ${CELKIT_OPENCV_CORE})
  endif()
endif()
if(OpenCV_FOUND)
  message(STATUS "celkit: OpenCV found, `bench distance` and `bench filters` compare with it")
  target_compile_definitions(celkit_cli PRIVATE CELKIT_HAVE_OPENCV)
  target_include_directories(celkit_cli SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(celkit_cli PRIVATE ${OpenCV_LIBS})
endif()

# The bundled character sample (assets/samples/character): `celkit-make-sample [OUT_DIR]`.
add_executable(celkit_make_sample make_sample.cpp sample_character.cpp sample_raster.cpp sample_scene.cpp sample_textures.cpp)
set_target_properties(celkit_make_sample PROPERTIES OUTPUT_NAME celkit-make-sample)
target_link_libraries(celkit_make_sample PRIVATE celkit CLI11::CLI11)

# Optional: potrace as a yardstick in `celkit bench vectorize` (benchmark only; Debian libpotrace-dev).
find_path(CELKIT_POTRACE_INCLUDE potracelib.h)
find_library(CELKIT_POTRACE_LIBRARY potrace)
if(CELKIT_POTRACE_INCLUDE AND CELKIT_POTRACE_LIBRARY)
  message(STATUS "celkit: potrace found, `bench vectorize` compares with it")
  target_compile_definitions(celkit_cli PRIVATE CELKIT_HAVE_POTRACE)
  target_include_directories(celkit_cli SYSTEM PRIVATE ${CELKIT_POTRACE_INCLUDE})
  target_link_libraries(celkit_cli PRIVATE ${CELKIT_POTRACE_LIBRARY})
endif()
