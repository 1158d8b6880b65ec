// The window's swapchain and its frame drawing (presenter.hpp).
#include "presenter.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_vulkan.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>

#include "celkit/gpu/check.hpp"

namespace celkit::viewer {

namespace {

constexpr std::size_t kInFlight = 2;
constexpr VkClearColorValue kBackground{{0.16f, 0.16f, 0.17f, 1.0f}};

void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to, VkAccessFlags src_access,
                   VkAccessFlags dst_access, VkPipelineStageFlags src_stage, VkPipelineStageFlags dst_stage)
{
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.oldLayout = from;
    b.newLayout = to;
    b.srcAccessMask = src_access;
    b.dstAccessMask = dst_access;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

}  // namespace

Presenter::Presenter(gpu::Context& context, GLFWwindow* window) : context_(context), window_(window)
{
    VkPhysicalDevice pd = context_.physical_device();
    std::uint32_t count = 0;
    CELKIT_VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, context_.surface(), &count, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(count);
    CELKIT_VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, context_.surface(), &count, formats.data()));
    // UNORM, so the frame's bytes reach the screen as the PNG writer stores them.
    auto it = std::find_if(formats.begin(), formats.end(), [](const VkSurfaceFormatKHR& f) {
        return (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) &&
               f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    });
    if (it == formats.end()) throw gpu::VulkanUnavailable("the window offers no 8-bit UNORM swapchain format");
    format_ = *it;

    VkAttachmentDescription color{};
    color.format = format_.format;
    color.samples = VK_SAMPLE_COUNT_1_BIT;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;  // over the cleared background and the blitted frame
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    color.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &ref;
    VkSubpassDependency dep{};
    dep.srcSubpass = VK_SUBPASS_EXTERNAL;
    dep.dstSubpass = 0;
    dep.srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dep.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rp.attachmentCount = 1;
    rp.pAttachments = &color;
    rp.subpassCount = 1;
    rp.pSubpasses = &subpass;
    rp.dependencyCount = 1;
    rp.pDependencies = &dep;
    CELKIT_VK_CHECK(vkCreateRenderPass(context_.device(), &rp, nullptr, &render_pass_));

    VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool.queueFamilyIndex = context_.queue_family();
    CELKIT_VK_CHECK(vkCreateCommandPool(context_.device(), &pool, nullptr, &pool_));
    slots_.resize(kInFlight);
    for (Slot& s : slots_) {
        VkCommandBufferAllocateInfo a{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        a.commandPool = pool_;
        a.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        a.commandBufferCount = 1;
        CELKIT_VK_CHECK(vkAllocateCommandBuffers(context_.device(), &a, &s.cmd));
        VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        CELKIT_VK_CHECK(vkCreateSemaphore(context_.device(), &si, nullptr, &s.acquired));
        VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        CELKIT_VK_CHECK(vkCreateFence(context_.device(), &fi, nullptr, &s.done));
    }
    create_swapchain();
}

Presenter::~Presenter()
{
    try {
        context_.wait_idle();
    } catch (const Error&) {  // a lost device: destroy anyway
    }
    destroy_swapchain();
    if (swapchain_) vkDestroySwapchainKHR(context_.device(), swapchain_, nullptr);
    for (Slot& s : slots_) {
        vkDestroySemaphore(context_.device(), s.acquired, nullptr);
        vkDestroyFence(context_.device(), s.done, nullptr);
    }
    if (pool_) vkDestroyCommandPool(context_.device(), pool_, nullptr);
    if (render_pass_) vkDestroyRenderPass(context_.device(), render_pass_, nullptr);
}

void Presenter::destroy_swapchain()
{
    VkDevice d = context_.device();
    for (VkFramebuffer f : framebuffers_) vkDestroyFramebuffer(d, f, nullptr);
    for (VkImageView v : views_) vkDestroyImageView(d, v, nullptr);
    for (VkSemaphore s : rendered_) vkDestroySemaphore(d, s, nullptr);
    framebuffers_.clear();
    views_.clear();
    rendered_.clear();
    images_.clear();
}

void Presenter::create_swapchain()
{
    VkDevice d = context_.device();
    VkSurfaceCapabilitiesKHR caps{};
    CELKIT_VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(context_.physical_device(), context_.surface(), &caps));
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    extent_ = caps.currentExtent.width != UINT32_MAX
                  ? caps.currentExtent
                  : VkExtent2D{std::clamp(static_cast<std::uint32_t>(fw), caps.minImageExtent.width, caps.maxImageExtent.width),
                               std::clamp(static_cast<std::uint32_t>(fh), caps.minImageExtent.height, caps.maxImageExtent.height)};
    destroy_swapchain();
    if (extent_.width == 0 || extent_.height == 0) return;  // minimised: no swapchain until it comes back
    const VkImageUsageFlags usage =
        VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    if ((caps.supportedUsageFlags & usage) != usage)
        throw gpu::VulkanUnavailable("the window's swapchain cannot be a transfer source and destination");
    min_image_count_ = std::max(2u, caps.minImageCount);
    std::uint32_t count = min_image_count_ + 1;
    if (caps.maxImageCount != 0) count = std::min(count, caps.maxImageCount);
    VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = context_.surface();
    info.minImageCount = count;
    info.imageFormat = format_.format;
    info.imageColorSpace = format_.colorSpace;
    info.imageExtent = extent_;
    info.imageArrayLayers = 1;
    info.imageUsage = usage;
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = caps.currentTransform;
    info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    info.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always available; paces the loop to the display
    info.clipped = VK_TRUE;
    VkSwapchainKHR old = swapchain_;
    info.oldSwapchain = old;
    CELKIT_VK_CHECK(vkCreateSwapchainKHR(d, &info, nullptr, &swapchain_));
    if (old) vkDestroySwapchainKHR(d, old, nullptr);
    CELKIT_VK_CHECK(vkGetSwapchainImagesKHR(d, swapchain_, &count, nullptr));
    images_.resize(count);
    CELKIT_VK_CHECK(vkGetSwapchainImagesKHR(d, swapchain_, &count, images_.data()));
    for (VkImage image : images_) {
        VkImageViewCreateInfo v{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        v.image = image;
        v.viewType = VK_IMAGE_VIEW_TYPE_2D;
        v.format = format_.format;
        v.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        CELKIT_VK_CHECK(vkCreateImageView(d, &v, nullptr, &views_.emplace_back()));
        VkFramebufferCreateInfo f{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        f.renderPass = render_pass_;
        f.attachmentCount = 1;
        f.pAttachments = &views_.back();
        f.width = extent_.width;
        f.height = extent_.height;
        f.layers = 1;
        CELKIT_VK_CHECK(vkCreateFramebuffer(d, &f, nullptr, &framebuffers_.emplace_back()));
        VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        CELKIT_VK_CHECK(vkCreateSemaphore(d, &si, nullptr, &rendered_.emplace_back()));
    }
}

bool Presenter::draw(const gpu::Image2D* image, std::shared_ptr<const void> keep, const View& view, ImDrawData* ui,
                     ImageF* capture)
{
    VkDevice d = context_.device();
    if (stale_) {
        context_.wait_idle();
        create_swapchain();
        stale_ = false;
        ImGui_ImplVulkan_SetMinImageCount(min_image_count_);
    }
    if (images_.empty()) return false;
    Slot& slot = slots_[slot_];
    CELKIT_VK_CHECK(vkWaitForFences(d, 1, &slot.done, VK_TRUE, UINT64_MAX));
    std::uint32_t index = 0;
    const VkResult acquired = vkAcquireNextImageKHR(d, swapchain_, UINT64_MAX, slot.acquired, VK_NULL_HANDLE, &index);
    if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
        stale_ = true;
        return false;
    }
    if (acquired != VK_SUBOPTIMAL_KHR) CELKIT_VK_CHECK(acquired);
    CELKIT_VK_CHECK(vkResetFences(d, 1, &slot.done));

    VkCommandBuffer cmd = slot.cmd;
    CELKIT_VK_CHECK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    CELKIT_VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    VkImage target = images_[index];
    image_barrier(cmd, target, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
                  VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &kBackground, 1, &range);
    if (image) {
        // The frame was written by a compute pass of an earlier submit on this queue.
        image_barrier(cmd, image->handle(), VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL, VK_ACCESS_SHADER_WRITE_BIT,
                      VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
        image_barrier(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                      VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                      VK_PIPELINE_STAGE_TRANSFER_BIT);
        // The visible part: window rectangle [x0, x1) x [y0, y1) and the image rectangle it shows.
        const float iw = static_cast<float>(image->width()), ih = static_cast<float>(image->height());
        const float x0 = std::max(0.0f, view.offset_x), y0 = std::max(0.0f, view.offset_y);
        const float x1 = std::min(static_cast<float>(extent_.width), view.offset_x + iw * view.zoom);
        const float y1 = std::min(static_cast<float>(extent_.height), view.offset_y + ih * view.zoom);
        if (x1 - x0 >= 1.0f && y1 - y0 >= 1.0f) {
            VkImageBlit blit{};
            blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            blit.dstSubresource = blit.srcSubresource;
            auto src = [&](float w, float o, float limit) {
                return static_cast<std::int32_t>(std::clamp(std::round((w - o) / view.zoom), 0.0f, limit));
            };
            blit.srcOffsets[0] = {src(x0, view.offset_x, iw), src(y0, view.offset_y, ih), 0};
            blit.srcOffsets[1] = {src(x1, view.offset_x, iw), src(y1, view.offset_y, ih), 1};
            blit.dstOffsets[0] = {static_cast<std::int32_t>(std::round(x0)), static_cast<std::int32_t>(std::round(y0)), 0};
            blit.dstOffsets[1] = {static_cast<std::int32_t>(std::round(x1)), static_cast<std::int32_t>(std::round(y1)), 1};
            vkCmdBlitImage(cmd, image->handle(), VK_IMAGE_LAYOUT_GENERAL, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                           &blit, VK_FILTER_NEAREST);
        }
    }
    VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rp.renderPass = render_pass_;
    rp.framebuffer = framebuffers_[index];
    rp.renderArea.extent = extent_;
    vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
    if (ui) ImGui_ImplVulkan_RenderDrawData(ui, cmd);
    vkCmdEndRenderPass(cmd);

    std::unique_ptr<gpu::Buffer> readback;
    if (capture) {
        readback = std::make_unique<gpu::Buffer>(context_, VkDeviceSize{extent_.width} * extent_.height * 4,
                                                 VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::MemoryUsage::readback);
        image_barrier(cmd, target, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                      VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT,
                      VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {extent_.width, extent_.height, 1};
        vkCmdCopyImageToBuffer(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback->handle(), 1, &region);
        image_barrier(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                      VK_ACCESS_TRANSFER_READ_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT);
        VkMemoryBarrier host{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        host.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &host, 0, nullptr, 0,
                             nullptr);
    }
    CELKIT_VK_CHECK(vkEndCommandBuffer(cmd));

    const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.waitSemaphoreCount = 1;
    submit.pWaitSemaphores = &slot.acquired;
    submit.pWaitDstStageMask = &wait_stage;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    submit.signalSemaphoreCount = 1;
    submit.pSignalSemaphores = &rendered_[index];
    VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    present.waitSemaphoreCount = 1;
    present.pWaitSemaphores = &rendered_[index];
    present.swapchainCount = 1;
    present.pSwapchains = &swapchain_;
    present.pImageIndices = &index;
    VkResult presented;
    {
        std::lock_guard lock(context_.queue_mutex());
        CELKIT_VK_CHECK(vkQueueSubmit(context_.queue(), 1, &submit, slot.done));
        presented = vkQueuePresentKHR(context_.queue(), &present);
    }
    if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR) stale_ = true;
    else CELKIT_VK_CHECK(presented);
    slot.keep = std::move(keep);
    slot_ = (slot_ + 1) % slots_.size();

    if (capture) {
        CELKIT_VK_CHECK(vkWaitForFences(d, 1, &slot.done, VK_TRUE, UINT64_MAX));
        readback->invalidate();
        const auto* bytes = reinterpret_cast<const std::uint8_t*>(readback->mapped());
        const bool bgra = format_.format == VK_FORMAT_B8G8R8A8_UNORM;
        *capture = ImageF(static_cast<int>(extent_.width), static_cast<int>(extent_.height), 4);
        const std::size_t n = capture->plane_size();
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < 4; ++c) {
                const int s = bgra && c < 3 ? 2 - c : c;
                capture->plane(c)[i] = static_cast<float>(bytes[i * 4 + static_cast<std::size_t>(s)]) / 255.0f;
            }
    }
    return true;
}

VkCommandBuffer Presenter::begin_once()
{
    VkCommandBufferAllocateInfo a{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    a.commandPool = pool_;
    a.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    a.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    CELKIT_VK_CHECK(vkAllocateCommandBuffers(context_.device(), &a, &cmd));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    CELKIT_VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    return cmd;
}

void Presenter::end_once(VkCommandBuffer cmd)
{
    CELKIT_VK_CHECK(vkEndCommandBuffer(cmd));
    context_.submit(cmd, VK_NULL_HANDLE, /*wait=*/true);
    vkFreeCommandBuffers(context_.device(), pool_, 1, &cmd);
}

}  // namespace celkit::viewer
