// Records a frame's passes (dispatches, uploads, readbacks) into one command buffer, inserts a barrier
// only where a pass depends on an earlier one (read-after-write, write-after-write, write-after-read
// on the same buffer or image), submits once, waits on a fence and reports per-pass GPU times from
// timestamps when the device has them. flush() submits what is recorded and goes on recording in the
// same recorder (a solver that must read a scalar back mid-frame), so callers never hand recorders
// around. Every dispatch, submit and copy is counted in the context's traffic counters (traffic.hpp).
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <unordered_set>
#include <utility>
#include <vector>

#include "celkit/gpu/kernel.hpp"
#include "celkit/gpu/memory.hpp"

namespace celkit::gpu {

class Context;
class Kernel;
struct KernelDecl;

enum class Access { read, write, read_write };

// One descriptor of a dispatch, in binding order.
struct Binding {
    static Binding buffer(const Buffer& b, Access a, VkDeviceSize offset = 0, VkDeviceSize range = VK_WHOLE_SIZE)
    {
        return {&b, nullptr, nullptr, a, offset, range};
    }
    static Binding storage_image(Image2D& i, Access a) { return {nullptr, &i, nullptr, a, 0, 0}; }
    static Binding sampled_image(Image2D& i, const Sampler& s) { return {nullptr, &i, &s, Access::read, 0, 0}; }
    // The bytes the dispatch moves through this binding, for the traffic model, when it touches only
    // part of what is bound (default: the bound range, twice for read_write).
    Binding moving(VkDeviceSize bytes) const
    {
        Binding b = *this;
        b.traffic = bytes;
        return b;
    }

    const Buffer* buf;
    Image2D* image;
    const Sampler* sampler;
    Access access;
    VkDeviceSize offset;
    VkDeviceSize range;
    VkDeviceSize traffic = VK_WHOLE_SIZE;
};

struct PassTime {
    std::string name;
    double gpu_ms;            // from timestamps; negative when the device has none
    std::uint64_t bytes = 0;  // what a dispatch's bindings move (traffic.hpp); 0 for copies
};

class Recorder {
public:
    explicit Recorder(Context& context, std::uint32_t max_timed_passes = 256);
    ~Recorder();
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    Context& context() { return context_; }

    // A kernel with the push-constant struct it is declared with (kernel.hpp).
    template <typename Push>
    void dispatch(const TypedKernel<Push>& kernel, std::initializer_list<Binding> bindings,
                  const std::type_identity_t<Push>& push, std::array<std::uint32_t, 3> groups, const char* pass_name)
    {
        dispatch(kernel.decl, bindings, &push, sizeof(Push), groups, pass_name);
    }
    // An untyped declaration (push checked against its size at run time; a kernel without push
    // constants passes nullptr, 0).
    void dispatch(const KernelDecl& kernel, std::initializer_list<Binding> bindings, const void* push,
                  std::size_t push_size, std::array<std::uint32_t, 3> groups, const char* pass_name);

    // As dispatch(), with the workgroup counts read on the device from `args` at `offset` (a
    // VkDispatchIndirectCommand written by an earlier pass; zero counts skip the work). `args` needs
    // VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT.
    template <typename Push>
    void dispatch_indirect(const TypedKernel<Push>& kernel, std::initializer_list<Binding> bindings,
                           const std::type_identity_t<Push>& push, const Buffer& args, VkDeviceSize offset,
                           const char* pass_name)
    {
        dispatch_impl(kernel.decl, bindings, &push, sizeof(Push), {1, 1, 1}, &args, offset, pass_name);
    }

    // Host data -> buffer through a staging buffer owned by the recorder until submit().
    void upload(const Buffer& dst, std::span<const std::byte> data, VkDeviceSize dst_offset = 0);
    // Buffer -> host memory: `dst` is filled when submit() returns and must stay alive until then.
    void download(const Buffer& src, std::span<std::byte> dst, VkDeviceSize src_offset = 0);
    void fill(const Buffer& dst, std::uint32_t value);
    // Buffer -> buffer copy; not limited by maxStorageBufferRange (stitches banded results together).
    void copy(const Buffer& src, VkDeviceSize src_offset, const Buffer& dst, VkDeviceSize dst_offset,
              VkDeviceSize size);
    void copy_buffer_to_image(const Buffer& src, Image2D& dst);
    // Every mip level of `dst` in one copy: level k's tightly packed texels start at level_offsets[k]
    // (one offset per level, each a multiple of the texel size).
    void copy_buffer_to_image(const Buffer& src, Image2D& dst, std::span<const VkDeviceSize> level_offsets);
    void copy_image_to_buffer(Image2D& src, const Buffer& dst);

    // An object (scratch buffer, GPU image) kept alive until submit() has finished with it.
    template <typename T, typename... Args>
    T& transient(Args&&... args)
    {
        auto object = std::make_shared<T>(std::forward<Args>(args)...);
        T& ref = *object;
        transients_.push_back(std::move(object));
        return ref;
    }
    // A storage buffer holding `values`, uploaded in this recording (filter weights and the like).
    const Buffer& constants(std::span<const float> values);

    // Runs `done` once the next submit() or flush() has completed this recording's work and downloads
    // (in the order given): for work whose results the host reads only after the caller's submit.
    void after_submit(std::function<void()> done) { after_submit_.push_back(std::move(done)); }

    // Ends recording, submits once, waits, completes downloads; returns one entry per timed pass.
    std::vector<PassTime> submit();
    // submit(), then recording goes on in this recorder (transients stay alive until the final submit).
    std::vector<PassTime> flush();
    std::size_t submits() const { return submits_; }
    // Passes recorded since the last submit or flush: their index in what the next one returns.
    std::size_t passes_recorded() const { return timed_names_.size(); }
    std::size_t barrier_count() const { return barriers_; }

private:
    struct Use {
        const void* resource;
        Access access;
    };
    void destroy();
    void begin_recording();
    std::vector<PassTime> execute();
    void dispatch_impl(const KernelDecl& kernel, std::initializer_list<Binding> bindings, const void* push,
                       std::size_t push_size, std::array<std::uint32_t, 3> groups, const Buffer* indirect,
                       VkDeviceSize indirect_offset, const char* pass_name);
    void sync(std::initializer_list<Use> uses);
    void sync_uses(std::span<const Use> uses);
    void begin_pass();
    void end_pass(const char* name, std::uint64_t bytes = 0);
    void touch_image_layout(Image2D& image);
    VkDescriptorSet allocate_set(VkDescriptorSetLayout layout);

    Context& context_;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkCommandBuffer cmd_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
    VkQueryPool queries_ = VK_NULL_HANDLE;
    std::uint32_t max_queries_ = 0;
    std::uint32_t query_count_ = 0;
    std::vector<std::string> timed_names_;
    std::vector<std::uint64_t> timed_bytes_;
    std::vector<VkDescriptorPool> descriptor_pools_;
    std::uint32_t sets_in_pool_ = 0;
    std::vector<Buffer> staging_;
    std::vector<std::shared_ptr<void>> transients_;
    struct Readback {
        std::size_t staging;
        std::span<std::byte> dst;
    };
    std::vector<Readback> readbacks_;
    std::vector<std::function<void()>> after_submit_;
    std::unordered_set<const void*> written_;  // resources written since the last barrier
    std::unordered_set<const void*> read_;     // resources read since the last barrier
    std::size_t barriers_ = 0;
    std::size_t submits_ = 0;
    bool submitted_ = false;
    bool recording_ = false;
};

}  // namespace celkit::gpu
