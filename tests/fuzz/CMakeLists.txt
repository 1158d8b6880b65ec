# libFuzzer targets (the `fuzz` preset: clang, -fsanitize=fuzzer,address,undefined; tools/fuzz.sh runs
# them). The engine is built with -fsanitize=fuzzer-no-link (root CMakeLists.txt) so its code is
# instrumented for coverage; each target links the fuzzer's main.
function(celkit_fuzz_target name source format)
  add_executable(${name} ${source})
  target_compile_definitions(${name} PRIVATE CELKIT_FUZZ_FORMAT=${format})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE celkit)
endfunction()

celkit_fuzz_target(fuzz_scene fuzz_json.cpp 1)
celkit_fuzz_target(fuzz_composition fuzz_json.cpp 2)
celkit_fuzz_target(fuzz_selection fuzz_json.cpp 3)
celkit_fuzz_target(fuzz_png fuzz_image.cpp 0)
celkit_fuzz_target(fuzz_jpeg fuzz_image.cpp 1)
celkit_fuzz_target(fuzz_exr fuzz_image.cpp 2)
celkit_fuzz_target(fuzz_pfm fuzz_image.cpp 3)
celkit_fuzz_target(fuzz_render fuzz_render.cpp 0)
celkit_fuzz_target(fuzz_segcache fuzz_segcache.cpp 0)

add_executable(celkit-fuzz-seeds make_seeds.cpp)
target_link_libraries(celkit-fuzz-seeds PRIVATE celkit)
