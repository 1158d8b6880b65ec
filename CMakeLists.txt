cmake_minimum_required(VERSION 3.25)
project(celkit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The engine's static libraries go into the Python module (a shared object) and into consumers' own.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(CELKIT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CELKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CELKIT_FUZZ "Build the libFuzzer targets (clang; the engine instrumented, ASan + UBSan) instead of the CLI, viewer and tests" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(CelkitDependencies)
include(CelkitShaders)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # Vulkan structs are value-initialised from their sType: the remaining members are zero by design.
  -Wno-missing-field-initializers)
if(CELKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(CELKIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CELKIT_FUZZ needs clang (libFuzzer): use the fuzz preset (Debian package clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(shaders)
add_subdirectory(engine)
if(CELKIT_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(tools)
add_subdirectory(viewer)
add_subdirectory(python)
include(CelkitInstall)
if(CELKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
