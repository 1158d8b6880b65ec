# One GoogleTest binary; every test is its own ctest entry so ctest -j runs them in parallel.
include(GoogleTest)

add_executable(celkit_tests
  test_main.cpp
  test_image_io.cpp
  test_color_space.cpp
  test_segment_cache.cpp
  test_image_io_errors.cpp
  test_scene.cpp
  test_scene_limits.cpp
  test_scene_save_kill.cpp
  test_cache.cpp
  test_output_group.cpp
  test_pixel_budget.cpp
  test_cut_graph.cpp
  test_lazybrush.cpp
  test_paint_cli.cpp
  test_render_passes.cpp
  test_depth.cpp
  test_render_surface.cpp
  test_render_frame.cpp
  test_transfer.cpp
  test_animation.cpp
  test_gpu_core.cpp
  test_filter_kernels.cpp
  test_filters_cpu.cpp
  test_filters_conformance.cpp
  test_laplace_cpu.cpp
  test_laplace_cpu_methods.cpp
  test_laplace_conformance.cpp
  test_laplace_setup.cpp
  test_distance_cpu.cpp
  test_distance_conformance.cpp
  test_chain.cpp
  test_components.cpp
  test_texture_sample.cpp
  test_texture_sample_conformance.cpp
  test_pack_rgba8.cpp
  test_registration.cpp
  test_registration_conformance.cpp
  test_segment.cpp
  test_segment_conformance.cpp
  test_segment_cli.cpp
  test_extract.cpp
  test_strokes.cpp
  test_colour_split.cpp
  test_morph.cpp
  test_compose.cpp
  test_composer.cpp
  test_composition_file.cpp
  test_extract_window.cpp
)
# Test-only kernels (exercise GPU-layer features no operator uses yet).
celkit_add_shaders(celkit_test_shaders shaders/sample_image.comp)
# Eigen: dense reference solves in the Laplace tests.
# Unit tests of engine internals (e.g. paint/cut_graph.hpp) include them from engine/src.
target_include_directories(celkit_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/src ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(celkit_tests PRIVATE celkit celkit_test_shaders GTest::gtest Eigen3::Eigen nlohmann_json::nlohmann_json)
# End-to-end tests run the command line (and the viewer, when it is built).
add_dependencies(celkit_tests celkit_cli celkit_make_sample)
if(TARGET celkit_viewer)
  target_sources(celkit_tests PRIVATE test_viewer.cpp test_viewer_compose.cpp)
  add_dependencies(celkit_tests celkit_viewer)
  target_compile_definitions(celkit_tests PRIVATE CELKIT_VIEWER_PATH="$<TARGET_FILE:celkit_viewer>")
endif()
target_compile_definitions(celkit_tests PRIVATE CELKIT_CLI_PATH="$<TARGET_FILE:celkit_cli>"
                                               CELKIT_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
                                               CELKIT_MAKE_SAMPLE_PATH="$<TARGET_FILE:celkit_make_sample>")
# The SVG seam test renders celkit's SVG with librsvg (Debian librsvg2-bin, installed by tools/setup.sh).
find_program(CELKIT_RSVG_CONVERT rsvg-convert)
if(CELKIT_RSVG_CONVERT)
  target_compile_definitions(celkit_tests PRIVATE CELKIT_RSVG_CONVERT="${CELKIT_RSVG_CONVERT}")
else()
  message(STATUS "rsvg-convert not found: VectorCli.SvgRendersWithoutSeams is not built (Debian librsvg2-bin)")
endif()
# Test code mixes integer pixel coordinates into float formulas on purpose.
target_compile_options(celkit_tests PRIVATE -Wno-conversion -Wno-float-conversion)
gtest_discover_tests(celkit_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "CELKIT_TEST_VALIDATION=1")

add_test(NAME cli_end_to_end
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:celkit_cli> ${PROJECT_SOURCE_DIR}/assets)

# Vectorization (issue 10).
target_sources(celkit_tests PRIVATE test_vector.cpp test_vector_faces.cpp test_vector_raster.cpp test_vector_cli.cpp)

# --backend auto's policy (issue 19), a pure function of the device list compiled from tools/.
target_sources(celkit_tests PRIVATE test_backend_policy.cpp ${PROJECT_SOURCE_DIR}/tools/backend_policy.cpp)
target_include_directories(celkit_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools)

# The installed tree: a consumer project builds against a staged `cmake --install` (issue 23).
if(CELKIT_SANITIZE)
  set(CELKIT_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME install_and_consume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_and_consume PROPERTIES ENVIRONMENT "CELKIT_CONSUMER_FLAGS=${CELKIT_CONSUMER_FLAGS}")
add_test(NAME deb_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_BINARY_DIR})

# The farm stages on a single-node Slurm cluster started by the test (issue 25). Registered whether or
# not Slurm is installed: without it the test fails, saying so, rather than passing silently.
add_test(NAME farm_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm_slurm_test.sh $<TARGET_FILE:celkit_cli>
                                 ${PROJECT_SOURCE_DIR}/assets ${PROJECT_SOURCE_DIR})
set_tests_properties(farm_slurm PROPERTIES TIMEOUT 900)

# The Python module (python/, issue 23) against scipy and the command line.
if(CELKIT_PYTHON_BUILT)
  add_test(NAME python_module COMMAND ${CELKIT_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_celkit.py)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:celkit_python>;CELKIT_CLI=$<TARGET_FILE:celkit_cli>;CELKIT_ASSETS=${PROJECT_SOURCE_DIR}/assets")
endif()
