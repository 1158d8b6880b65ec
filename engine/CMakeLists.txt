# libcelkit: core types and I/O, the Vulkan compute layer, and the operators (CPU reference + GPU).

set(CELKIT_CORE_SOURCES
  src/core/image_io.cpp
  src/core/png_io.cpp
  src/core/exr_io.cpp
  src/core/pfm_io.cpp
  src/core/json_read.cpp
  src/core/scene.cpp
  src/core/scene_write.cpp
  src/core/output_group.cpp
  src/core/pixel_budget.cpp
)

set(CELKIT_GPU_SOURCES
  src/gpu/check.cpp
  src/gpu/context.cpp
  src/gpu/memory.cpp
  src/gpu/kernel.cpp
  src/gpu/recorder.cpp
  src/gpu/gpu_image.cpp
)

set(CELKIT_OPS_SOURCES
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

# Pipelines built from the operators (paint: LazyBrush, in progress).
set(CELKIT_PIPELINE_SOURCES
  src/paint/cut_graph.cpp
  src/paint/lazybrush.cpp
  src/paint/flat.cpp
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
  src/track/lattice.cpp
  src/track/registration_cpu.cpp
  src/track/registration_gpu.cpp
  src/track/registration_kernels.cpp
  src/track/transfer.cpp
  src/track/sequence.cpp
  src/track/chain.cpp
  src/track/cache.cpp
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
  src/compose/scribbles.cpp
  src/compose/composition.cpp
)

add_library(celkit STATIC ${CELKIT_CORE_SOURCES} ${CELKIT_GPU_SOURCES} ${CELKIT_OPS_SOURCES} ${CELKIT_PIPELINE_SOURCES})
# shaders/: the .glsl headers shared with C++ (laplace_modes.glsl).
target_include_directories(celkit PUBLIC include PRIVATE src ${PROJECT_SOURCE_DIR}/shaders)
# The animation cache's key covers the version (track/cache.cpp).
set_source_files_properties(src/track/cache.cpp PROPERTIES COMPILE_DEFINITIONS "CELKIT_VERSION_TEXT=\"${PROJECT_VERSION}\"")
target_link_libraries(celkit
  PUBLIC Vulkan::Vulkan
  PRIVATE celkit_shaders celkit_stb tinyexr::tinyexr PNG::PNG Eigen3::Eigen nlohmann_json::nlohmann_json
          celkit_boost_graph)

# The fast CPU filters' sweep loops (ops/separable_sweep.hpp) vectorise in every optimised build: GCC
# 12's -O2 cost model skips loops that need an epilogue (RelWithDebInfo), so those two files ask for the
# dynamic one. They are built once more for AVX2 + FMA, chosen at run time where the CPU has both; the
# rest of the library stays at the baseline ISA.
set(CELKIT_SWEEP_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>)
set_source_files_properties(src/ops/separable_sweep.cpp PROPERTIES COMPILE_OPTIONS "${CELKIT_SWEEP_OPTIONS}")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(celkit PRIVATE src/ops/separable_sweep_avx2.cpp)
  set_source_files_properties(src/ops/separable_sweep_avx2.cpp PROPERTIES COMPILE_OPTIONS
                              "-mavx2;-mfma;${CELKIT_SWEEP_OPTIONS}")
  set_source_files_properties(src/ops/separable_sweep.cpp PROPERTIES COMPILE_DEFINITIONS CELKIT_HAVE_AVX2_SWEEPS)
endif()

# Vectorization to SVG (Sketching Cartoons by Example, section 2.6).
target_sources(celkit PRIVATE
  src/vector/faces.cpp
  src/vector/boundary.cpp
  src/vector/fit.cpp
  src/vector/vectorize.cpp
  src/vector/svg.cpp
  src/vector/raster.cpp
  src/vector/quality.cpp
)
