// The viewer's platform objects (window.hpp).
#include "window.hpp"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include <algorithm>
#include <cstdio>

#include "celkit/core/error.hpp"
#include "celkit/gpu/check.hpp"

namespace celkit::viewer {

Glfw::Glfw()
{
    glfwSetErrorCallback([](int, const char* message) { last_error() = message ? message : ""; });
    if (!glfwInit())
        throw Error("cannot open a window (" + last_error() + "); the viewer needs a display (tests run it under xvfb-run)");
}

Glfw::~Glfw() { glfwTerminate(); }

std::string& Glfw::last_error()
{
    static std::string e;
    return e;
}

Window::Window(int width, int height, const std::string& title)
{
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    handle = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!handle) throw Error("cannot create the window (" + Glfw::last_error() + ")");
}

Window::~Window() { glfwDestroyWindow(handle); }

DescriptorPool::DescriptorPool(VkDevice d) : device(d)
{
    const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16}};
    VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    info.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    info.maxSets = 16;
    info.poolSizeCount = 1;
    info.pPoolSizes = sizes;
    CELKIT_VK_CHECK(vkCreateDescriptorPool(device, &info, nullptr, &pool));
}

DescriptorPool::~DescriptorPool() { vkDestroyDescriptorPool(device, pool, nullptr); }

Ui::Ui(GLFWwindow* window, gpu::Context& context, Presenter& presenter, VkDescriptorPool pool)
{
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the user's directory
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(window, true);
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = context.instance();
    info.PhysicalDevice = context.physical_device();
    info.Device = context.device();
    info.QueueFamily = context.queue_family();
    info.Queue = context.queue();
    info.DescriptorPool = pool;
    info.MinImageCount = presenter.min_image_count();
    info.ImageCount = std::max(presenter.image_count(), presenter.min_image_count());
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = [](VkResult r) {
        if (r != VK_SUCCESS) std::fprintf(stderr, "celkit-viewer: Vulkan error %d in the UI\n", static_cast<int>(r));
    };
    ImGui_ImplVulkan_Init(&info, presenter.render_pass());
    presenter.run_once([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
}

Ui::~Ui()
{
    ImGui_ImplVulkan_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}

int validation_status(const gpu::Context& context, bool validation)
{
    if (!validation || context.validation_errors() == 0) return 0;
    std::fprintf(stderr, "celkit-viewer: error: %u Vulkan validation errors (last: %s)\n", context.validation_errors(),
                 context.last_validation_message().c_str());
    return 3;
}

gpu::ContextOptions window_context_options(const Window& window, bool validation)
{
    gpu::ContextOptions co;
    co.validation = validation;
    std::uint32_t count = 0;
    const char** required = glfwGetRequiredInstanceExtensions(&count);
    if (!required) throw gpu::VulkanUnavailable("GLFW finds no Vulkan window-system support (" + Glfw::last_error() + ")");
    co.instance_extensions.assign(required, required + count);
    GLFWwindow* handle = window.handle;
    co.create_surface = [handle](VkInstance instance) {
        VkSurfaceKHR surface = VK_NULL_HANDLE;
        if (glfwCreateWindowSurface(instance, handle, nullptr, &surface) != VK_SUCCESS) return VkSurfaceKHR{VK_NULL_HANDLE};
        return surface;
    };
    return co;
}

}  // namespace celkit::viewer
