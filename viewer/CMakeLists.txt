# celkit-viewer: a GLFW window presenting through a Vulkan swapchain on the engine's device, with a Dear
# ImGui timeline (Debian's libimgui-dev ships the library with its GLFW and Vulkan backends).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CELKIT_GLFW IMPORTED_TARGET glfw3)
pkg_check_modules(CELKIT_IMGUI IMPORTED_TARGET imgui)
if(NOT CELKIT_GLFW_FOUND OR NOT CELKIT_IMGUI_FOUND)
  message(WARNING "celkit-viewer is not built: it needs libglfw3-dev and libimgui-dev (tools/setup.sh installs them)")
  return()
endif()
# The policy table of --backend auto (tools/backend_policy.cpp) decides where the frames' solves run.
add_executable(celkit_viewer main.cpp app.cpp actions.cpp bench.cpp frame_worker.cpp input.cpp panels.cpp presenter.cpp
               script.cpp window.cpp compose_actions.cpp compose_app.cpp compose_bench.cpp compose_editor.cpp compose_script.cpp compose_ui.cpp
               compose_worker.cpp ${PROJECT_SOURCE_DIR}/tools/backend_policy.cpp)
target_include_directories(celkit_viewer PRIVATE ${PROJECT_SOURCE_DIR}/tools)
set_target_properties(celkit_viewer PROPERTIES OUTPUT_NAME celkit-viewer)
target_link_libraries(celkit_viewer PRIVATE celkit CLI11::CLI11 PkgConfig::CELKIT_GLFW PkgConfig::CELKIT_IMGUI)
# Dear ImGui's and GLFW's headers are not -Wconversion clean.
target_include_directories(celkit_viewer SYSTEM PRIVATE ${CELKIT_IMGUI_INCLUDE_DIRS} ${CELKIT_GLFW_INCLUDE_DIRS})
target_compile_definitions(celkit_viewer PRIVATE CELKIT_VERSION_TEXT="${PROJECT_VERSION}" CELKIT_SAMPLE_SCENE="${PROJECT_SOURCE_DIR}/assets/samples/character/scene.json")
