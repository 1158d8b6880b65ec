# libcelkit, one static library per layer, each linking only the layers below it (README, Layout):
#   core (images, I/O, scene files) <- gpu (Vulkan context, memory, kernels, recorder) <- ops (the
#   operators, CPU + GPU) <- the pipelines: paint, render, segment <- vector <- compose, and track (on
#   paint and render). Vulkan is PUBLIC from gpu up only: core and its users do not see it.
# `celkit` is all of them, for the applications. check_layers.cmake fails the build on an #include
# that reaches up or across (e.g. core including gpu, render including segment).

add_library(celkit_core STATIC
  src/core/image_io.cpp
  src/core/color_space.cpp
  src/core/hash.cpp
  src/core/png_io.cpp
  src/core/exr_io.cpp
  src/core/pfm_io.cpp
  src/core/json_read.cpp
  src/core/json_write.cpp
  src/core/scene.cpp
  src/core/scene_write.cpp
  src/core/output_group.cpp
  src/core/pixel_budget.cpp
)
add_library(celkit_gpu STATIC
  src/gpu/check.cpp
  src/gpu/context.cpp
  src/gpu/memory.cpp
  src/gpu/kernel.cpp
  src/gpu/recorder.cpp
  src/gpu/gpu_image.cpp
)
add_library(celkit_ops STATIC
  src/ops/backend.cpp
  src/ops/pack_rgba8_cpu.cpp
  src/ops/pack_rgba8_gpu.cpp
  src/ops/morph_cpu.cpp
  src/ops/morph_gpu.cpp
  src/ops/filter_kernels.cpp
  src/ops/filter_gpu.cpp
  src/ops/separable_cpu.cpp
  src/ops/separable_fast.cpp
  src/ops/separable_sweep.cpp
  src/ops/gaussian_blur_cpu.cpp
  src/ops/gaussian_blur_gpu.cpp
  src/ops/log_filter_cpu.cpp
  src/ops/log_filter_gpu.cpp
  src/ops/laplace_problem.cpp
  src/ops/laplace_cpu.cpp
  src/ops/laplace_kernels.cpp
  src/ops/laplace_multigrid.cpp
  src/ops/laplace_gpu_solve.cpp
  src/ops/laplace_gpu_pcg.cpp
  src/ops/laplace_gpu.cpp
  src/ops/distance_cpu.cpp
  src/ops/distance_gpu.cpp
  src/ops/texture_sample_cpu.cpp
  src/ops/texture_sample_gpu.cpp
)
add_library(celkit_paint STATIC
  src/paint/cut_graph.cpp
  src/paint/lazybrush.cpp
  src/paint/flat.cpp
)
add_library(celkit_render STATIC
  src/render/depth.cpp
  src/render/normals.cpp
  src/render/rounding.cpp
  src/render/gradient.cpp
  src/render/composite_cpu.cpp
  src/render/composite_gpu.cpp
  src/render/surface_gpu.cpp
  src/render/frame.cpp
  src/render/frame_cpu.cpp
  src/render/frame_gpu.cpp
  src/render/problems_gpu.cpp
)
add_library(celkit_segment STATIC
  src/segment/sigma_fit.cpp
  src/segment/outline_inputs_cpu.cpp
  src/segment/outline_inputs_gpu.cpp
  src/segment/outline_fill.cpp
  src/segment/regions.cpp
  src/segment/colour_split.cpp
  src/segment/colour.cpp
  src/segment/classify.cpp
  src/segment/segment.cpp
  src/segment/select.cpp
  src/segment/cut.cpp
  src/segment/extract.cpp
  src/segment/cache.cpp
)
add_library(celkit_vector STATIC
  src/vector/faces.cpp
  src/vector/boundary.cpp
  src/vector/fit.cpp
  src/vector/vectorize.cpp
  src/vector/svg.cpp
  src/vector/raster.cpp
  src/vector/quality.cpp
)
add_library(celkit_compose STATIC
  src/compose/scribbles.cpp
  src/compose/composition.cpp
  src/compose/composition_write.cpp
  src/compose/composer.cpp
)
add_library(celkit_track STATIC
  src/track/lattice.cpp
  src/track/registration_cpu.cpp
  src/track/registration_gpu.cpp
  src/track/registration_kernels.cpp
  src/track/transfer.cpp
  src/track/sequence.cpp
  src/track/chain.cpp
  src/track/cache.cpp
)

set(CELKIT_LAYERS core gpu ops paint render segment vector compose track)
foreach(layer IN LISTS CELKIT_LAYERS)
  # engine/src for the private headers of each area ("core/json_read.hpp"); shaders/ for the .glsl
  # headers shared with C++ (laplace_modes.glsl).
  target_include_directories(celkit_${layer}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE src ${PROJECT_SOURCE_DIR}/shaders)
endforeach()
# The embedded SPIR-V is a build-time input only: an installed consumer never sees celkit_shaders.
set(CELKIT_SPIRV $<BUILD_INTERFACE:celkit_shaders>)
target_link_libraries(celkit_core PRIVATE celkit_stb tinyexr::tinyexr PNG::PNG nlohmann_json::nlohmann_json)
target_link_libraries(celkit_gpu PUBLIC celkit_core Vulkan::Vulkan)
target_link_libraries(celkit_ops PUBLIC celkit_gpu PRIVATE ${CELKIT_SPIRV} Eigen3::Eigen)
target_link_libraries(celkit_paint PUBLIC celkit_ops PRIVATE celkit_boost_graph)
target_link_libraries(celkit_render PUBLIC celkit_ops PRIVATE ${CELKIT_SPIRV})
# Threads: extraction's two distance fields run side by side on the CPU.
find_package(Threads REQUIRED)
target_link_libraries(celkit_segment PUBLIC celkit_ops Threads::Threads PRIVATE ${CELKIT_SPIRV} nlohmann_json::nlohmann_json)
target_link_libraries(celkit_vector PUBLIC celkit_segment)
target_link_libraries(celkit_compose PUBLIC celkit_vector PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(celkit_track PUBLIC celkit_paint celkit_render PRIVATE ${CELKIT_SPIRV} Eigen3::Eigen
                      nlohmann_json::nlohmann_json)
# The animation cache's key covers the version (track/cache.cpp).
set_source_files_properties(src/track/cache.cpp src/segment/cache.cpp PROPERTIES COMPILE_DEFINITIONS "CELKIT_VERSION_TEXT=\"${PROJECT_VERSION}\"")

add_library(celkit INTERFACE)
target_link_libraries(celkit INTERFACE celkit_compose celkit_track)

# The fast CPU filters' sweep loops (ops/separable_sweep.hpp) vectorise in every optimised build: GCC
# 12's -O2 cost model skips loops that need an epilogue (RelWithDebInfo), so those two files ask for the
# dynamic one. They are built once more for AVX2 + FMA, chosen at run time where the CPU has both; the
# rest of the library stays at the baseline ISA.
set(CELKIT_SWEEP_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>)
set_source_files_properties(src/ops/separable_sweep.cpp PROPERTIES COMPILE_OPTIONS "${CELKIT_SWEEP_OPTIONS}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(celkit_ops PRIVATE src/ops/separable_sweep_avx2.cpp)
  set_source_files_properties(src/ops/separable_sweep_avx2.cpp PROPERTIES COMPILE_OPTIONS
                              "-mavx2;-mfma;${CELKIT_SWEEP_OPTIONS}")
  set_source_files_properties(src/ops/separable_sweep.cpp PROPERTIES COMPILE_DEFINITIONS CELKIT_HAVE_AVX2_SWEEPS)
endif()


# The layering, checked on every build that changes an engine file (README, Layout).
file(GLOB_RECURSE CELKIT_ENGINE_FILES CONFIGURE_DEPENDS src/*.cpp src/*.hpp include/*.hpp)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR} -DSTAMP=${CMAKE_CURRENT_BINARY_DIR}/layers.stamp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake ${CELKIT_ENGINE_FILES}
  COMMENT "checking the engine's layering"
  VERBATIM)
add_custom_target(celkit_layers DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/layers.stamp)
add_dependencies(celkit_core celkit_layers)
