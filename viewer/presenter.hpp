// The window's swapchain on the engine's device and queue: each drawn frame clears the window, blits
// the shown RGBA8 frame image (nearest filtering, zoom and pan), draws the Dear ImGui layer over it in a
// render pass and presents; everything stays on the GPU. Recreated on resize (a minimised window draws
// nothing); a drawn frame can be captured (the swapchain image read back) for --screenshot.
#pragma once

#include <vulkan/vulkan.h>

#include <memory>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/gpu/context.hpp"
#include "celkit/gpu/memory.hpp"

struct GLFWwindow;
struct ImDrawData;

namespace celkit::viewer {

// Where the frame image lands: window pixel = offset + image pixel * zoom.
struct View {
    float zoom = 1.0f;
    float offset_x = 0.0f, offset_y = 0.0f;
};

class Presenter {
public:
    Presenter(gpu::Context& context, GLFWwindow* window);
    ~Presenter();
    Presenter(const Presenter&) = delete;
    Presenter& operator=(const Presenter&) = delete;

    VkRenderPass render_pass() const { return render_pass_; }
    std::uint32_t image_count() const { return static_cast<std::uint32_t>(images_.size()); }
    std::uint32_t min_image_count() const { return min_image_count_; }
    VkExtent2D extent() const { return extent_; }

    // Draws one frame: `image` (R8G8B8A8_UNORM in GENERAL layout, may be null) through `view`, then
    // `ui`; `keep` (the image's owner) is held until the GPU is done with the frame. Returns false when
    // nothing was drawn (minimised, or the swapchain was just recreated). With `capture`, the drawn
    // image is also read back into it (RGBA, 4 channels in [0, 1]).
    bool draw(const gpu::Image2D* image, std::shared_ptr<const void> keep, const View& view, ImDrawData* ui,
              ImageF* capture = nullptr);
    // Call when the window's framebuffer size changed.
    void resized() { stale_ = true; }
    // Runs `record` in a one-off command buffer on the queue and waits (font upload).
    template <typename F>
    void run_once(F&& record)
    {
        VkCommandBuffer cmd = begin_once();
        record(cmd);
        end_once(cmd);
    }

private:
    struct Slot {  // per frame in flight
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        VkSemaphore acquired = VK_NULL_HANDLE;
        VkFence done = VK_NULL_HANDLE;
        std::shared_ptr<const void> keep;  // what the frame in flight reads
    };
    void create_swapchain();
    void destroy_swapchain();
    VkCommandBuffer begin_once();
    void end_once(VkCommandBuffer cmd);

    gpu::Context& context_;
    GLFWwindow* window_;
    VkSurfaceFormatKHR format_{};
    VkRenderPass render_pass_ = VK_NULL_HANDLE;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    VkExtent2D extent_{};
    std::uint32_t min_image_count_ = 2;
    std::vector<VkImage> images_;
    std::vector<VkImageView> views_;
    std::vector<VkFramebuffer> framebuffers_;
    std::vector<VkSemaphore> rendered_;  // per swapchain image: signalled when its drawing is done
    std::vector<Slot> slots_;
    std::size_t slot_ = 0;
    bool stale_ = false;
};

}  // namespace celkit::viewer
