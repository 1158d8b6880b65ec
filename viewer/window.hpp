// The viewer's platform objects, each RAII for the window's lifetime: GLFW, the window, the UI's
// descriptor pool and Dear ImGui with its GLFW and Vulkan backends (window.cpp).
#pragma once

#include <vulkan/vulkan.h>  // before GLFW, which then declares glfwCreateWindowSurface
#include <GLFW/glfw3.h>

#include <string>

#include "celkit/gpu/context.hpp"
#include "presenter.hpp"

namespace celkit::viewer {

// GLFW's lifetime and its error messages (the last one goes into the exception of a failed call).
struct Glfw {
    Glfw();
    ~Glfw();
    static std::string& last_error();
};

struct Window {
    GLFWwindow* handle = nullptr;
    Window(int width, int height, const std::string& title);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;
};

struct DescriptorPool {
    VkDevice device;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    explicit DescriptorPool(VkDevice d);
    ~DescriptorPool();
    DescriptorPool(const DescriptorPool&) = delete;
    DescriptorPool& operator=(const DescriptorPool&) = delete;
};

// Dear ImGui with its GLFW and Vulkan backends, for the window's lifetime.
struct Ui {
    Ui(GLFWwindow* window, gpu::Context& context, Presenter& presenter, VkDescriptorPool pool);
    ~Ui();
    Ui(const Ui&) = delete;
    Ui& operator=(const Ui&) = delete;
};

// The viewer's exit status after its window closed: 3 (with the count and the last message on stderr)
// when validation is on and reported errors, else 0.
int validation_status(const gpu::Context& context, bool validation);

// A Vulkan context presenting to `window` (its surface made by GLFW), validation as asked.
gpu::ContextOptions window_context_options(const Window& window, bool validation);

}  // namespace celkit::viewer
