// Block sub-allocator and RAII buffers/images (see memory.hpp). First-fit over a coalesced free list per
// block is enough here: celkit allocates a few large images per frame, not thousands of tiny objects.
#include "celkit/gpu/memory.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "celkit/gpu/context.hpp"

namespace celkit::gpu {

namespace {

VkDeviceSize align_up(VkDeviceSize v, VkDeviceSize a) { return (v + a - 1) / a * a; }

}  // namespace

Allocator::Allocator(Context& context) : device_(context.device())
{
    vkGetPhysicalDeviceMemoryProperties(context.physical_device(), &properties_);
    VkPhysicalDeviceProperties props{};
    vkGetPhysicalDeviceProperties(context.physical_device(), &props);
    // Buffers and optimal-tiling images share blocks, so every sub-allocation honours the granularity.
    granularity_ = std::max<VkDeviceSize>(1, props.limits.bufferImageGranularity);
    atom_size_ = std::max<VkDeviceSize>(1, props.limits.nonCoherentAtomSize);
}

Allocator::~Allocator()
{
    for (Block& b : blocks_)
        if (b.memory) vkFreeMemory(device_, b.memory, nullptr);
}

std::uint32_t Allocator::choose_type(std::uint32_t type_bits, MemoryUsage usage) const
{
    using F = VkMemoryPropertyFlags;
    std::vector<std::pair<F, F>> wishes;  // (required, preferred) in order
    switch (usage) {
        case MemoryUsage::device_local:
            wishes = {{VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0}, {0, 0}};
            break;
        case MemoryUsage::upload:
            wishes = {{VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, 0},
                      {VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT, 0}};
            break;
        case MemoryUsage::readback:
            wishes = {{VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT, 0},
                      {VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT, 0}};
            break;
    }
    for (const auto& [required, preferred] : wishes)
        for (std::uint32_t i = 0; i < properties_.memoryTypeCount; ++i)
            if ((type_bits & (1u << i)) && (properties_.memoryTypes[i].propertyFlags & required) == required) return i;
    throw Error("no Vulkan memory type fits the request");
}

Allocation Allocator::allocate(const VkMemoryRequirements& req, MemoryUsage usage)
{
    const std::uint32_t type = choose_type(req.memoryTypeBits, usage);
    const VkDeviceSize alignment = std::max(req.alignment, granularity_);
    const VkDeviceSize size = align_up(req.size, granularity_);
    const VkMemoryPropertyFlags flags = properties_.memoryTypes[type].propertyFlags;
    const bool host_visible = (flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) != 0;

    std::lock_guard lock(mutex_);
    auto carve = [&](std::uint32_t bi) -> Allocation {
        Block& b = blocks_[bi];
        for (auto it = b.free_ranges.begin(); it != b.free_ranges.end(); ++it) {
            const VkDeviceSize start = align_up(it->first, alignment);
            const VkDeviceSize end = it->first + it->second;
            if (start + size > end) continue;
            const VkDeviceSize range_start = it->first;
            b.free_ranges.erase(it);
            if (start > range_start) b.free_ranges[range_start] = start - range_start;
            if (end > start + size) b.free_ranges[start + size] = end - (start + size);
            if (b.live++ == 0) empty_bytes_ -= b.size;
            ++allocations_;
            return {b.memory, start, size, b.mapped ? b.mapped + start : nullptr,
                    (flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) != 0, type, bi};
        }
        return {};
    };
    for (std::uint32_t bi = 0; bi < blocks_.size(); ++bi)
        if (blocks_[bi].memory && blocks_[bi].memory_type == type)
            if (Allocation a = carve(bi)) return a;

    Block block;
    block.size = std::max(kBlockSize, align_up(size, kBlockSize));
    block.memory_type = type;
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = block.size;
    info.memoryTypeIndex = type;
    VkResult r = vkAllocateMemory(device_, &info, nullptr, &block.memory);
    if (r != VK_SUCCESS && block.size > size) {  // a big block may not fit: retry with an exact one
        block.size = size;
        info.allocationSize = size;
        r = vkAllocateMemory(device_, &info, nullptr, &block.memory);
    }
    CELKIT_VK_CHECK(r);
    if (host_visible) {
        void* p = nullptr;
        const VkResult m = vkMapMemory(device_, block.memory, 0, VK_WHOLE_SIZE, 0, &p);
        if (m != VK_SUCCESS) {
            vkFreeMemory(device_, block.memory, nullptr);
            CELKIT_VK_CHECK(m);
        }
        block.mapped = static_cast<std::byte*>(p);
    }
    block.free_ranges[0] = block.size;
    empty_bytes_ += block.size;  // carve() below takes it out again
    std::uint32_t bi = 0;
    while (bi < blocks_.size() && blocks_[bi].memory) ++bi;  // reuse a released slot
    if (bi == blocks_.size()) blocks_.push_back(std::move(block));
    else blocks_[bi] = std::move(block);
    return carve(bi);
}

void Allocator::free(const Allocation& a)
{
    if (!a) return;
    std::lock_guard lock(mutex_);
    Block& b = blocks_[a.block];
    auto [it, inserted] = b.free_ranges.emplace(a.offset, a.size);
    if (it != b.free_ranges.begin()) {  // merge with the range before
        auto prev = std::prev(it);
        if (prev->first + prev->second == it->first) {
            prev->second += it->second;
            b.free_ranges.erase(it);
            it = prev;
        }
    }
    auto next = std::next(it);
    if (next != b.free_ranges.end() && it->first + it->second == next->first) {
        it->second += next->second;
        b.free_ranges.erase(next);
    }
    --allocations_;
    if (--b.live == 0) {  // keep it for the next frame, within kKeepEmpty
        if (empty_bytes_ + b.size <= kKeepEmpty) {
            empty_bytes_ += b.size;
        } else {
            vkFreeMemory(device_, b.memory, nullptr);
            b = Block{};
        }
    }
}

void Allocator::release_empty()
{
    std::lock_guard lock(mutex_);
    for (Block& b : blocks_)
        if (b.memory && b.live == 0) {
            vkFreeMemory(device_, b.memory, nullptr);
            empty_bytes_ -= b.size;
            b = Block{};
        }
}

VkMappedMemoryRange Allocator::atom_range(const Allocation& a, VkDeviceSize offset, VkDeviceSize size) const
{
    VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE};
    range.memory = a.memory;
    const VkDeviceSize begin = (a.offset + offset) / atom_size_ * atom_size_;
    const VkDeviceSize end = align_up(a.offset + offset + size, atom_size_);
    range.offset = begin;
    range.size = end - begin;
    return range;
}

void Allocator::flush(const Allocation& a, VkDeviceSize offset, VkDeviceSize size) const
{
    if (a.coherent || !a.mapped) return;
    const VkMappedMemoryRange range = atom_range(a, offset, size);
    CELKIT_VK_CHECK(vkFlushMappedMemoryRanges(device_, 1, &range));
}

void Allocator::invalidate(const Allocation& a, VkDeviceSize offset, VkDeviceSize size) const
{
    if (a.coherent || !a.mapped) return;
    const VkMappedMemoryRange range = atom_range(a, offset, size);
    CELKIT_VK_CHECK(vkInvalidateMappedMemoryRanges(device_, 1, &range));
}

std::size_t Allocator::block_count() const
{
    std::lock_guard lock(mutex_);
    return static_cast<std::size_t>(std::count_if(blocks_.begin(), blocks_.end(), [](const Block& b) { return b.memory != VK_NULL_HANDLE; }));
}

std::size_t Allocator::allocation_count() const
{
    std::lock_guard lock(mutex_);
    return allocations_;
}

Buffer storage_buffer(Context& context, VkDeviceSize bytes, VkBufferUsageFlags extra)
{
    return Buffer(context, std::max<VkDeviceSize>(bytes, 16),
                  VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT | extra,
                  MemoryUsage::device_local);
}

Buffer::Buffer(Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUsage memory)
    : allocator_(&context.allocator()), device_(context.device()), size_(size)
{
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = std::max<VkDeviceSize>(size, 4);
    info.usage = usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    CELKIT_VK_CHECK(vkCreateBuffer(device_, &info, nullptr, &buffer_));
    VkMemoryRequirements req{};
    vkGetBufferMemoryRequirements(device_, buffer_, &req);
    try {
        allocation_ = allocator_->allocate(req, memory);
        CELKIT_VK_CHECK(vkBindBufferMemory(device_, buffer_, allocation_.memory, allocation_.offset));
    } catch (...) {
        release();
        throw;
    }
}

Buffer::~Buffer() { release(); }

Buffer::Buffer(Buffer&& o) noexcept
    : allocator_(o.allocator_), device_(o.device_), buffer_(std::exchange(o.buffer_, VK_NULL_HANDLE)),
      size_(o.size_), allocation_(std::exchange(o.allocation_, Allocation{}))
{
}

Buffer& Buffer::operator=(Buffer&& o) noexcept
{
    if (this != &o) {
        release();
        allocator_ = o.allocator_;
        device_ = o.device_;
        buffer_ = std::exchange(o.buffer_, VK_NULL_HANDLE);
        size_ = o.size_;
        allocation_ = std::exchange(o.allocation_, Allocation{});
    }
    return *this;
}

void Buffer::release()
{
    if (buffer_) vkDestroyBuffer(device_, buffer_, nullptr);
    if (allocation_) allocator_->free(allocation_);
    buffer_ = VK_NULL_HANDLE;
    allocation_ = {};
}

void Buffer::flush() const { allocator_->flush(allocation_, 0, size_); }
void Buffer::invalidate() const { allocator_->invalidate(allocation_, 0, size_); }

Image2D::Image2D(Context& context, std::uint32_t width, std::uint32_t height, VkFormat format, std::uint32_t mip_levels)
    : allocator_(&context.allocator()), device_(context.device()), format_(format), width_(width), height_(height),
      mip_levels_(mip_levels)
{
    std::uint32_t full_chain = 1;
    while ((std::max(width, height) >> full_chain) > 0) ++full_chain;
    if (mip_levels < 1 || mip_levels > full_chain)
        throw InvalidArgument("image of " + std::to_string(width) + "x" + std::to_string(height) + " cannot have " +
                              std::to_string(mip_levels) + " mip levels (1 to " + std::to_string(full_chain) + ")");
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {width, height, 1};
    info.mipLevels = mip_levels;
    info.arrayLayers = 1;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                 VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    CELKIT_VK_CHECK(vkCreateImage(device_, &info, nullptr, &image_));
    try {
        VkMemoryRequirements req{};
        vkGetImageMemoryRequirements(device_, image_, &req);
        allocation_ = allocator_->allocate(req, MemoryUsage::device_local);
        CELKIT_VK_CHECK(vkBindImageMemory(device_, image_, allocation_.memory, allocation_.offset));
        VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        view.image = image_;
        view.viewType = VK_IMAGE_VIEW_TYPE_2D;
        view.format = format;
        view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, mip_levels, 0, 1};
        CELKIT_VK_CHECK(vkCreateImageView(device_, &view, nullptr, &view_));
    } catch (...) {
        release();
        throw;
    }
}

Image2D::~Image2D() { release(); }

Image2D::Image2D(Image2D&& o) noexcept
    : allocator_(o.allocator_), device_(o.device_), image_(std::exchange(o.image_, VK_NULL_HANDLE)),
      view_(std::exchange(o.view_, VK_NULL_HANDLE)), format_(o.format_), width_(o.width_), height_(o.height_),
      mip_levels_(o.mip_levels_), layout_(o.layout_), allocation_(std::exchange(o.allocation_, Allocation{}))
{
}

Image2D& Image2D::operator=(Image2D&& o) noexcept
{
    if (this != &o) {
        release();
        allocator_ = o.allocator_;
        device_ = o.device_;
        image_ = std::exchange(o.image_, VK_NULL_HANDLE);
        view_ = std::exchange(o.view_, VK_NULL_HANDLE);
        format_ = o.format_;
        width_ = o.width_;
        height_ = o.height_;
        mip_levels_ = o.mip_levels_;
        layout_ = o.layout_;
        allocation_ = std::exchange(o.allocation_, Allocation{});
    }
    return *this;
}

void Image2D::release()
{
    if (view_) vkDestroyImageView(device_, view_, nullptr);
    if (image_) vkDestroyImage(device_, image_, nullptr);
    if (allocation_) allocator_->free(allocation_);
    view_ = VK_NULL_HANDLE;
    image_ = VK_NULL_HANDLE;
    allocation_ = {};
}

Sampler::Sampler(Context& context, VkFilter filter) : Sampler(context, SamplerDesc{filter}) {}

Sampler::Sampler(Context& context, const SamplerDesc& desc) : device_(context.device())
{
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = desc.filter;
    info.minFilter = desc.filter;
    info.mipmapMode = desc.mipmap;
    info.addressModeU = info.addressModeV = info.addressModeW = desc.address;
    info.minLod = 0.0f;
    info.maxLod = desc.max_lod;
    CELKIT_VK_CHECK(vkCreateSampler(device_, &info, nullptr, &sampler_));
}

Sampler::~Sampler()
{
    if (sampler_) vkDestroySampler(device_, sampler_, nullptr);
}

Sampler::Sampler(Sampler&& o) noexcept : device_(o.device_), sampler_(std::exchange(o.sampler_, VK_NULL_HANDLE)) {}

Sampler& Sampler::operator=(Sampler&& o) noexcept
{
    if (this != &o) {
        if (sampler_) vkDestroySampler(device_, sampler_, nullptr);
        device_ = o.device_;
        sampler_ = std::exchange(o.sampler_, VK_NULL_HANDLE);
    }
    return *this;
}

}  // namespace celkit::gpu
