// Device memory: a block sub-allocator (one vkAllocateMemory per 64 MiB block, not per object), RAII
// buffers and 2D images bound to sub-allocations, and explicit flush/invalidate for host access.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <span>
#include <vector>

namespace celkit::gpu {

class Context;

enum class MemoryUsage {
    device_local,  // GPU only (host-visible too on unified-memory devices, but never mapped by celkit)
    upload,        // host-visible, written by the CPU, read by the GPU (staging)
    readback,      // host-visible and preferably cached, written by the GPU, read by the CPU
};

struct Allocation {
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
    VkDeviceSize size = 0;
    std::byte* mapped = nullptr;  // non-null for host-visible memory (persistently mapped blocks)
    bool coherent = true;
    std::uint32_t memory_type = 0;
    std::uint32_t block = 0;
    explicit operator bool() const { return memory != VK_NULL_HANDLE; }
};

class Allocator {
public:
    static constexpr VkDeviceSize kBlockSize = VkDeviceSize{64} << 20;
    // Empty blocks kept for the next allocations, in bytes: a new frame's images and staging buffers
    // reuse memory instead of allocating (and, on a CPU device, page-faulting) it again; beyond this
    // an emptied block is given back.
    static constexpr VkDeviceSize kKeepEmpty = VkDeviceSize{256} << 20;

    explicit Allocator(Context& context);
    ~Allocator();
    Allocator(const Allocator&) = delete;
    Allocator& operator=(const Allocator&) = delete;

    Allocation allocate(const VkMemoryRequirements& requirements, MemoryUsage usage);
    void free(const Allocation& allocation);

    // Makes host writes visible to the device / device writes visible to the host (no-ops when coherent).
    void flush(const Allocation& allocation, VkDeviceSize offset, VkDeviceSize size) const;
    void invalidate(const Allocation& allocation, VkDeviceSize offset, VkDeviceSize size) const;

    std::size_t block_count() const;       // live vkAllocateMemory objects (the kept empty ones too)
    void release_empty();                  // gives every empty block back
    std::size_t allocation_count() const;  // live sub-allocations

private:
    struct Block {
        VkDeviceMemory memory = VK_NULL_HANDLE;
        VkDeviceSize size = 0;
        std::uint32_t memory_type = 0;
        std::byte* mapped = nullptr;
        std::map<VkDeviceSize, VkDeviceSize> free_ranges;  // offset -> size, coalesced
        std::size_t live = 0;
    };
    std::uint32_t choose_type(std::uint32_t type_bits, MemoryUsage usage) const;
    VkMappedMemoryRange atom_range(const Allocation& a, VkDeviceSize offset, VkDeviceSize size) const;

    VkDevice device_;
    VkPhysicalDeviceMemoryProperties properties_{};
    VkDeviceSize granularity_ = 1;
    VkDeviceSize atom_size_ = 1;
    mutable std::mutex mutex_;
    std::vector<Block> blocks_;
    std::size_t allocations_ = 0;
    VkDeviceSize empty_bytes_ = 0;  // in kept empty blocks
};

class Buffer {
public:
    Buffer() = default;
    Buffer(Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUsage memory);
    ~Buffer();
    Buffer(Buffer&& other) noexcept;
    Buffer& operator=(Buffer&& other) noexcept;

    VkBuffer handle() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    std::byte* mapped() const { return allocation_.mapped; }
    void flush() const;       // after CPU writes through mapped()
    void invalidate() const;  // before CPU reads through mapped()

private:
    void release();
    Allocator* allocator_ = nullptr;
    VkDevice device_ = VK_NULL_HANDLE;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    Allocation allocation_;
};

// The buffer every pass binds: device-local storage of at least `bytes` (16 at the least: Vulkan has no
// empty buffers), a copy source and destination (uploads, readbacks, fills), plus `extra` usage.
Buffer storage_buffer(Context& context, VkDeviceSize bytes, VkBufferUsageFlags extra = 0);

// A 2D image usable as storage image and sampled texture, always kept in VK_IMAGE_LAYOUT_GENERAL after
// its first use (the recorder performs the one UNDEFINED -> GENERAL transition, of all mip levels).
// With mip_levels > 1 (level k: max(1, width >> k) x max(1, height >> k)) the view covers every level:
// bind it as a sampled image only (storage-image descriptors need single-level views).
class Image2D {
public:
    Image2D() = default;
    Image2D(Context& context, std::uint32_t width, std::uint32_t height, VkFormat format, std::uint32_t mip_levels = 1);
    ~Image2D();
    Image2D(Image2D&& other) noexcept;
    Image2D& operator=(Image2D&& other) noexcept;

    VkImage handle() const { return image_; }
    VkImageView view() const { return view_; }
    VkFormat format() const { return format_; }
    std::uint32_t width() const { return width_; }
    std::uint32_t height() const { return height_; }
    std::uint32_t mip_levels() const { return mip_levels_; }
    VkImageLayout layout() const { return layout_; }
    void set_layout(VkImageLayout layout) { layout_ = layout; }

private:
    void release();
    Allocator* allocator_ = nullptr;
    VkDevice device_ = VK_NULL_HANDLE;
    VkImage image_ = VK_NULL_HANDLE;
    VkImageView view_ = VK_NULL_HANDLE;
    VkFormat format_ = VK_FORMAT_UNDEFINED;
    std::uint32_t width_ = 0, height_ = 0;
    std::uint32_t mip_levels_ = 1;
    VkImageLayout layout_ = VK_IMAGE_LAYOUT_UNDEFINED;
    Allocation allocation_;
};

// Sampler state; normalised coordinates always. The defaults are the clamp-to-edge, single-level
// sampler of Sampler(context, filter).
struct SamplerDesc {
    VkFilter filter = VK_FILTER_LINEAR;  // min and mag
    VkSamplerAddressMode address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;  // u, v and w
    VkSamplerMipmapMode mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    float max_lod = 0.0f;  // levels - 1 for a mipmapped texture; min lod 0, no bias

    // Repeat addressing, bilinear within a level and linear between levels (trilinear), all `levels`.
    static SamplerDesc repeat_trilinear(std::uint32_t levels)
    {
        return {VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_REPEAT, VK_SAMPLER_MIPMAP_MODE_LINEAR,
                static_cast<float>(levels > 0 ? levels - 1 : 0)};
    }
};

class Sampler {
public:
    Sampler(Context& context, VkFilter filter);  // clamp-to-edge, linear or nearest, level 0 only
    Sampler(Context& context, const SamplerDesc& desc);
    ~Sampler();
    Sampler(Sampler&& other) noexcept;
    Sampler& operator=(Sampler&& other) noexcept;
    Sampler(const Sampler&) = delete;
    Sampler& operator=(const Sampler&) = delete;
    VkSampler handle() const { return sampler_; }

private:
    VkDevice device_ = VK_NULL_HANDLE;
    VkSampler sampler_ = VK_NULL_HANDLE;
};

}  // namespace celkit::gpu
