// One command buffer per frame with dependency-driven barriers and per-pass timestamps (see recorder.hpp).
#include "celkit/gpu/recorder.hpp"

#include <algorithm>
#include <cstring>
#include <mutex>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/kernel.hpp"

namespace celkit::gpu {

namespace {

constexpr std::uint32_t kSetsPerPool = 64;

bool writes(Access a)
{
    return a != Access::read;
}
bool reads(Access a)
{
    return a != Access::write;
}

}  // namespace

Recorder::Recorder(Context& context, std::uint32_t max_timed_passes) : context_(context)
{
    VkDevice device = context.device();
    try {
        VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pool.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
        pool.queueFamilyIndex = context.queue_family();
        CELKIT_VK_CHECK(vkCreateCommandPool(device, &pool, nullptr, &pool_));
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = pool_;
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        CELKIT_VK_CHECK(vkAllocateCommandBuffers(device, &alloc, &cmd_));
        VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        CELKIT_VK_CHECK(vkCreateFence(device, &fence, nullptr, &fence_));
        if (context.caps().timestamps && max_timed_passes > 0) {
            max_queries_ = max_timed_passes + 1;
            VkQueryPoolCreateInfo q{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
            q.queryType = VK_QUERY_TYPE_TIMESTAMP;
            q.queryCount = max_queries_;
            CELKIT_VK_CHECK(vkCreateQueryPool(device, &q, nullptr, &queries_));
        }
        begin_recording();
    } catch (...) {
        destroy();
        throw;
    }
}

void Recorder::begin_recording()
{
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    CELKIT_VK_CHECK(vkBeginCommandBuffer(cmd_, &begin));
    if (queries_) vkCmdResetQueryPool(cmd_, queries_, 0, max_queries_);
    query_count_ = 0;
    timed_names_.clear();
    timed_bytes_.clear();
    recording_ = true;
}

Recorder::~Recorder()
{
    destroy();
}

void Recorder::destroy()
{
    VkDevice device = context_.device();
    // A command buffer still recording is freed with its pool (ending it would validate bindings that may
    // be gone when an exception unwinds the recording).
    recording_ = false;
    for (VkDescriptorPool p : descriptor_pools_) vkDestroyDescriptorPool(device, p, nullptr);
    descriptor_pools_.clear();
    if (queries_) vkDestroyQueryPool(device, queries_, nullptr);
    if (fence_) vkDestroyFence(device, fence_, nullptr);
    if (pool_) vkDestroyCommandPool(device, pool_, nullptr);
    queries_ = VK_NULL_HANDLE;
    fence_ = VK_NULL_HANDLE;
    pool_ = VK_NULL_HANDLE;
    cmd_ = VK_NULL_HANDLE;
}

void Recorder::touch_image_layout(Image2D& image)
{
    if (image.layout() == VK_IMAGE_LAYOUT_GENERAL) return;
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = 0;
    b.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                      VK_ACCESS_TRANSFER_WRITE_BIT;
    b.oldLayout = image.layout();
    b.newLayout = VK_IMAGE_LAYOUT_GENERAL;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image.handle();
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, image.mip_levels(), 0, 1};
    vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
                         VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                         nullptr, 1, &b);
    image.set_layout(VK_IMAGE_LAYOUT_GENERAL);
}

// One global memory barrier when any use depends on an earlier, not yet synchronised access; a global
// barrier is as cheap as a buffer barrier on current drivers and covers every resource at once.
void Recorder::sync(std::initializer_list<Use> uses)
{
    sync_uses({uses.begin(), uses.size()});
}

void Recorder::sync_uses(std::span<const Use> uses)
{
    bool needed = false;
    for (const Use& u : uses)
        needed = needed || written_.count(u.resource) || (writes(u.access) && read_.count(u.resource));
    if (needed) {
        VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                           VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
        const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
        vkCmdPipelineBarrier(cmd_, stages, stages | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, 0, 1, &mb, 0, nullptr, 0,
                             nullptr);
        written_.clear();
        read_.clear();
        ++barriers_;
    }
    for (const Use& u : uses) {
        if (writes(u.access)) written_.insert(u.resource);
        if (reads(u.access)) read_.insert(u.resource);
    }
}

void Recorder::begin_pass()
{
    if (queries_ && query_count_ == 0) {
        vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 0);
        query_count_ = 1;
    }
}

void Recorder::end_pass(const char* name, std::uint64_t bytes)
{
    if (!queries_) {
        timed_names_.emplace_back(name);
        timed_bytes_.push_back(bytes);
    } else if (query_count_ < max_queries_) {
        vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, query_count_++);
        timed_names_.emplace_back(name);
        timed_bytes_.push_back(bytes);
    }
}

VkDescriptorSet Recorder::allocate_set(VkDescriptorSetLayout layout)
{
    VkDevice device = context_.device();
    if (descriptor_pools_.empty() || sets_in_pool_ == kSetsPerPool) {
        const std::array<VkDescriptorPoolSize, 3> sizes{
            {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kSetsPerPool * 8},
             {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, kSetsPerPool * 4},
             {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kSetsPerPool * 4}}};
        VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        info.maxSets = kSetsPerPool;
        info.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
        info.pPoolSizes = sizes.data();
        VkDescriptorPool pool = VK_NULL_HANDLE;
        CELKIT_VK_CHECK(vkCreateDescriptorPool(device, &info, nullptr, &pool));
        descriptor_pools_.push_back(pool);
        sets_in_pool_ = 0;
    }
    VkDescriptorSetAllocateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    info.descriptorPool = descriptor_pools_.back();
    info.descriptorSetCount = 1;
    info.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    CELKIT_VK_CHECK(vkAllocateDescriptorSets(device, &info, &set));
    ++sets_in_pool_;
    return set;
}

void Recorder::dispatch(const KernelDecl& decl, std::initializer_list<Binding> bindings, const void* push,
                        std::size_t push_size, std::array<std::uint32_t, 3> groups, const char* pass_name)
{
    dispatch_impl(decl, bindings, push, push_size, groups, nullptr, 0, pass_name);
}

namespace {

VkDeviceSize texel_bytes(VkFormat format)
{
    switch (format) {
        case VK_FORMAT_R32G32B32A32_SFLOAT:
            return 16;
        case VK_FORMAT_R32G32_SFLOAT:
        case VK_FORMAT_R16G16B16A16_SFLOAT:
            return 8;
        case VK_FORMAT_R8_UNORM:
            return 1;
        default:
            return 4;  // R32F, RGBA8 and the like
    }
}

}  // namespace

void Recorder::dispatch_impl(const KernelDecl& decl, std::initializer_list<Binding> bindings, const void* push,
                             std::size_t push_size, std::array<std::uint32_t, 3> groups, const Buffer* indirect,
                             VkDeviceSize indirect_offset, const char* pass_name)
{
    if (submitted_) throw Error("recorder: dispatch after submit");
    if (bindings.size() != decl.bindings.size())
        throw Error(std::string("kernel ") + decl.name + ": " + std::to_string(bindings.size()) + " bindings given, " +
                    std::to_string(decl.bindings.size()) + " declared");
    if (push_size != decl.push_constant_size)
        throw Error(std::string("kernel ") + decl.name + ": push-constant size mismatch");
    for (std::uint32_t i = 0; i < 3; ++i)
        if (groups[i] > context_.caps().max_workgroup_count[i])
            throw Error(std::string("kernel ") + decl.name + ": dispatch exceeds the device's workgroup count");
    if (groups[0] == 0 || groups[1] == 0 || groups[2] == 0) return;

    const Kernel& kernel = context_.kernel(decl);
    std::vector<Use> uses;
    uses.reserve(bindings.size() + 1);
    std::uint64_t bytes_read = 0, bytes_written = 0;
    std::vector<VkDescriptorBufferInfo> buffer_infos(bindings.size());
    std::vector<VkDescriptorImageInfo> image_infos(bindings.size());
    std::vector<VkWriteDescriptorSet> descriptor_writes;
    const VkDescriptorSet set = allocate_set(kernel.set_layout());
    std::uint32_t i = 0;
    for (const Binding& b : bindings) {
        VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        w.dstSet = set;
        w.dstBinding = i;
        w.descriptorCount = 1;
        const BindingKind kind = decl.bindings[i];
        if (kind == BindingKind::storage_buffer) {
            if (!b.buf)
                throw Error(std::string("kernel ") + decl.name + ": binding " + std::to_string(i) + " needs a buffer");
            const VkDeviceSize span = b.range == VK_WHOLE_SIZE ? b.buf->size() - b.offset : b.range;
            if (span > context_.caps().max_storage_buffer_range)
                throw Error(std::string("kernel ") + decl.name + ": binding " + std::to_string(i) + " spans " +
                            std::to_string(span) + " bytes, over the device's maxStorageBufferRange of " +
                            std::to_string(context_.caps().max_storage_buffer_range));
            buffer_infos[i] = {b.buf->handle(), b.offset, b.range};
            const VkDeviceSize moved = b.traffic == VK_WHOLE_SIZE ? span : b.traffic;
            if (reads(b.access)) bytes_read += moved;
            if (writes(b.access)) bytes_written += moved;
            w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            w.pBufferInfo = &buffer_infos[i];
            uses.push_back({b.buf->handle(), b.access});
        } else {
            if (!b.image)
                throw Error(std::string("kernel ") + decl.name + ": binding " + std::to_string(i) + " needs an image");
            const bool sampled = kind == BindingKind::sampled_image;
            if (sampled && !b.sampler)
                throw Error(std::string("kernel ") + decl.name + ": sampled binding needs a sampler");
            touch_image_layout(*b.image);
            image_infos[i] = {sampled ? b.sampler->handle() : VK_NULL_HANDLE, b.image->view(), VK_IMAGE_LAYOUT_GENERAL};
            const VkDeviceSize moved = b.traffic == VK_WHOLE_SIZE ? VkDeviceSize{b.image->width()} * b.image->height() *
                                                                        texel_bytes(b.image->format())
                                                                  : b.traffic;
            if (reads(b.access)) bytes_read += moved;
            if (writes(b.access)) bytes_written += moved;
            w.descriptorType = sampled ? VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER : VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
            w.pImageInfo = &image_infos[i];
            uses.push_back({b.image->handle(), b.access});
        }
        descriptor_writes.push_back(w);
        ++i;
    }
    vkUpdateDescriptorSets(context_.device(), static_cast<std::uint32_t>(descriptor_writes.size()),
                           descriptor_writes.data(), 0, nullptr);

    if (indirect) uses.push_back({indirect->handle(), Access::read});
    sync_uses(uses);

    begin_pass();
    vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, kernel.pipeline());
    vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, kernel.layout(), 0, 1, &set, 0, nullptr);
    if (push_size)
        vkCmdPushConstants(cmd_, kernel.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, static_cast<std::uint32_t>(push_size),
                           push);
    if (indirect)
        vkCmdDispatchIndirect(cmd_, indirect->handle(), indirect_offset);
    else
        vkCmdDispatch(cmd_, groups[0], groups[1], groups[2]);
    end_pass(pass_name, bytes_read + bytes_written);
    context_.traffic().add_dispatch(bytes_read, bytes_written);
}

void Recorder::upload(const Buffer& dst, std::span<const std::byte> data, VkDeviceSize dst_offset)
{
    if (submitted_) throw Error("recorder: upload after submit");
    if (data.empty()) return;
    if (dst_offset + data.size() > dst.size()) throw Error("recorder: upload past the end of the buffer");
    Buffer& staging =
        staging_.emplace_back(context_, data.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::upload);
    std::memcpy(staging.mapped(), data.data(), data.size());
    staging.flush();
    sync({{dst.handle(), Access::write}});
    begin_pass();
    const VkBufferCopy region{0, dst_offset, data.size()};
    vkCmdCopyBuffer(cmd_, staging.handle(), dst.handle(), 1, &region);
    end_pass("upload");
    context_.traffic().add_upload(data.size());
}

void Recorder::download(const Buffer& src, std::span<std::byte> dst, VkDeviceSize src_offset)
{
    if (submitted_) throw Error("recorder: download after submit");
    if (dst.empty()) return;
    if (src_offset + dst.size() > src.size()) throw Error("recorder: download past the end of the buffer");
    Buffer& staging =
        staging_.emplace_back(context_, dst.size(), VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::readback);
    sync({{src.handle(), Access::read}});
    begin_pass();
    const VkBufferCopy region{src_offset, 0, dst.size()};
    vkCmdCopyBuffer(cmd_, src.handle(), staging.handle(), 1, &region);
    end_pass("download");
    readbacks_.push_back({staging_.size() - 1, dst});
    context_.traffic().add_download(dst.size());
}

void Recorder::fill(const Buffer& dst, std::uint32_t value)
{
    sync({{dst.handle(), Access::write}});
    begin_pass();
    vkCmdFillBuffer(cmd_, dst.handle(), 0, VK_WHOLE_SIZE, value);
    end_pass("fill");
}

void Recorder::copy(const Buffer& src, VkDeviceSize src_offset, const Buffer& dst, VkDeviceSize dst_offset,
                    VkDeviceSize size)
{
    if (src_offset + size > src.size() || dst_offset + size > dst.size()) throw Error("recorder: copy out of bounds");
    sync({{src.handle(), Access::read}, {dst.handle(), Access::write}});
    begin_pass();
    const VkBufferCopy region{src_offset, dst_offset, size};
    vkCmdCopyBuffer(cmd_, src.handle(), dst.handle(), 1, &region);
    end_pass("copy");
}

void Recorder::copy_buffer_to_image(const Buffer& src, Image2D& dst)
{
    touch_image_layout(dst);
    sync({{src.handle(), Access::read}, {dst.handle(), Access::write}});
    begin_pass();
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {dst.width(), dst.height(), 1};
    vkCmdCopyBufferToImage(cmd_, src.handle(), dst.handle(), VK_IMAGE_LAYOUT_GENERAL, 1, &region);
    end_pass("buffer_to_image");
}

void Recorder::copy_buffer_to_image(const Buffer& src, Image2D& dst, std::span<const VkDeviceSize> level_offsets)
{
    if (level_offsets.size() != dst.mip_levels())
        throw Error("recorder: " + std::to_string(level_offsets.size()) + " level offsets for an image of " +
                    std::to_string(dst.mip_levels()) + " mip levels");
    touch_image_layout(dst);
    sync({{src.handle(), Access::read}, {dst.handle(), Access::write}});
    begin_pass();
    std::vector<VkBufferImageCopy> regions(level_offsets.size());
    for (std::uint32_t k = 0; k < regions.size(); ++k) {
        regions[k].bufferOffset = level_offsets[k];
        regions[k].imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, k, 0, 1};
        regions[k].imageExtent = {std::max(1u, dst.width() >> k), std::max(1u, dst.height() >> k), 1};
    }
    vkCmdCopyBufferToImage(cmd_, src.handle(), dst.handle(), VK_IMAGE_LAYOUT_GENERAL,
                           static_cast<std::uint32_t>(regions.size()), regions.data());
    end_pass("buffer_to_image");
}

void Recorder::copy_image_to_buffer(Image2D& src, const Buffer& dst)
{
    touch_image_layout(src);
    sync({{src.handle(), Access::read}, {dst.handle(), Access::write}});
    begin_pass();
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {src.width(), src.height(), 1};
    vkCmdCopyImageToBuffer(cmd_, src.handle(), VK_IMAGE_LAYOUT_GENERAL, dst.handle(), 1, &region);
    end_pass("image_to_buffer");
}

const Buffer& Recorder::constants(std::span<const float> values)
{
    const Buffer& buffer = transient<Buffer>(context_, values.size_bytes(),
                                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                             MemoryUsage::device_local);
    upload(buffer, std::as_bytes(values));
    return buffer;
}

std::vector<PassTime> Recorder::submit()
{
    if (submitted_) throw Error("recorder: submitted twice");
    submitted_ = true;
    std::vector<PassTime> times = execute();
    transients_.clear();
    return times;
}

std::vector<PassTime> Recorder::flush()
{
    if (submitted_) throw Error("recorder: flush after submit");
    std::vector<PassTime> times = execute();
    CELKIT_VK_CHECK(vkResetFences(context_.device(), 1, &fence_));
    CELKIT_VK_CHECK(vkResetCommandPool(context_.device(), pool_, 0));
    for (VkDescriptorPool p : descriptor_pools_) CELKIT_VK_CHECK(vkResetDescriptorPool(context_.device(), p, 0));
    if (!descriptor_pools_.empty()) {  // reuse the first pool, drop the others
        for (std::size_t k = 1; k < descriptor_pools_.size(); ++k)
            vkDestroyDescriptorPool(context_.device(), descriptor_pools_[k], nullptr);
        descriptor_pools_.resize(1);
    }
    sets_in_pool_ = 0;
    written_.clear();
    read_.clear();
    begin_recording();
    return times;
}

std::vector<PassTime> Recorder::execute()
{
    if (!readbacks_.empty()) {  // make the staging copies visible to the host after the fence
        VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                             nullptr);
    }
    recording_ = false;
    CELKIT_VK_CHECK(vkEndCommandBuffer(cmd_));
    context_.submit(cmd_, fence_);
    ++submits_;
    context_.traffic().add_submit();
    CELKIT_VK_CHECK(vkWaitForFences(context_.device(), 1, &fence_, VK_TRUE, UINT64_MAX));

    for (const Readback& r : readbacks_) {
        const Buffer& staging = staging_[r.staging];
        staging.invalidate();
        std::memcpy(r.dst.data(), staging.mapped(), r.dst.size());
    }
    readbacks_.clear();
    staging_.clear();
    const std::vector<std::function<void()>> done = std::move(after_submit_);
    after_submit_.clear();
    for (const auto& f : done) f();

    std::vector<PassTime> times;
    if (queries_ && query_count_ > 1) {
        std::vector<std::uint64_t> ticks(query_count_);
        CELKIT_VK_CHECK(vkGetQueryPoolResults(context_.device(), queries_, 0, query_count_,
                                              ticks.size() * sizeof(std::uint64_t), ticks.data(), sizeof(std::uint64_t),
                                              VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        const std::uint32_t bits = context_.caps().timestamp_valid_bits;
        const std::uint64_t mask = bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
        const double ns = context_.caps().timestamp_period_ns;
        for (std::uint32_t i = 1; i < query_count_; ++i) {
            const std::uint64_t dt = ((ticks[i] & mask) - (ticks[i - 1] & mask)) & mask;  // wrap-safe
            times.push_back({timed_names_[i - 1], static_cast<double>(dt) * ns * 1e-6, timed_bytes_[i - 1]});
        }
    } else {
        for (std::size_t i = 0; i < timed_names_.size(); ++i) times.push_back({timed_names_[i], -1.0, timed_bytes_[i]});
    }
    return times;
}

}  // namespace celkit::gpu
