# Every dependency comes from a Debian package; a missing one stops configuration with the package name
# to install (tools/setup.sh installs them all).

macro(celkit_require found package)
  if(NOT ${found})
    message(FATAL_ERROR "celkit: missing dependency - install the Debian package '${package}' "
                        "(or run tools/setup.sh, which installs every dependency)")
  endif()
endmacro()

find_package(Vulkan QUIET)
celkit_require(Vulkan_FOUND libvulkan-dev)

find_program(GLSLANG_VALIDATOR glslangValidator)
celkit_require(GLSLANG_VALIDATOR glslang-tools)

find_package(Eigen3 3.3 QUIET NO_MODULE)
celkit_require(Eigen3_FOUND libeigen3-dev)

find_package(glm QUIET)
celkit_require(glm_FOUND libglm-dev)

find_package(nlohmann_json 3 QUIET)
celkit_require(nlohmann_json_FOUND nlohmann-json3-dev)

find_package(CLI11 QUIET)
celkit_require(CLI11_FOUND libcli11-dev)

find_package(tinyexr QUIET)
celkit_require(tinyexr_FOUND libtinyexr-dev)

# Boost.Graph's max-flow (header-only) for LazyBrush painting.
find_path(BOOST_GRAPH_INCLUDE_DIR boost/graph/boykov_kolmogorov_max_flow.hpp)
if(BOOST_GRAPH_INCLUDE_DIR)
  set(BOOST_GRAPH_FOUND TRUE)
else()
  set(BOOST_GRAPH_FOUND FALSE)
endif()
celkit_require(BOOST_GRAPH_FOUND libboost-graph-dev)
add_library(celkit_boost_graph INTERFACE)
target_include_directories(celkit_boost_graph SYSTEM INTERFACE ${BOOST_GRAPH_INCLUDE_DIR})

find_package(PNG QUIET)
celkit_require(PNG_FOUND libpng-dev)

find_path(STB_INCLUDE_DIR stb/stb_image.h)
find_library(STB_LIBRARY stb)
if(NOT STB_INCLUDE_DIR OR NOT STB_LIBRARY)
  set(STB_FOUND FALSE)
else()
  set(STB_FOUND TRUE)
endif()
celkit_require(STB_FOUND libstb-dev)
add_library(celkit_stb INTERFACE)
target_include_directories(celkit_stb SYSTEM INTERFACE ${STB_INCLUDE_DIR})
target_link_libraries(celkit_stb INTERFACE ${STB_LIBRARY})

if(CELKIT_BUILD_TESTS)
  find_package(GTest QUIET)
  celkit_require(GTest_FOUND libgtest-dev)
  # The tests run every GPU check under the Khronos validation layer.
  find_file(CELKIT_VALIDATION_LAYER_JSON VkLayer_khronos_validation.json
            PATHS /usr/share/vulkan/explicit_layer.d /usr/local/share/vulkan/explicit_layer.d)
  if(NOT CELKIT_VALIDATION_LAYER_JSON)
    message(FATAL_ERROR "celkit: missing dependency - install the Debian package 'vulkan-validationlayers' "
                        "(the tests run under the Vulkan validation layer)")
  endif()
endif()
