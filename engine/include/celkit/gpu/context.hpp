// The Vulkan context: instance, validation layer and its error-counting messenger, physical-device
// choice (discrete > integrated > virtual > CPU, overridable by CELKIT_DEVICE), one compute queue, and
// the record of device capabilities and quirks that code paths read.
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <functional>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "celkit/gpu/check.hpp"
#include "celkit/gpu/traffic.hpp"

namespace celkit::gpu {

class Allocator;
class Kernel;
struct KernelDecl;

// How the device runs compute where that changes the best kernel shape, named once (as Granite's and
// ncnn's quirks records) instead of each operator testing the device type.
struct DeviceQuirks {
    // Every storage-buffer and shared-memory access runs as a loop over the SIMD lanes with a bounds
    // check per component (llvmpipe, Mesa 22), while arithmetic is vectorised: kernels should touch
    // memory as few times as they can and give each invocation long runs of work.
    bool per_lane_memory = false;
    // Rows per invocation of the filters' streaming column passes (ops/filter_gpu.hpp): 64 with
    // per-lane memory (each sample read about once: 1.5x faster than 16 there), 16 on a GPU (its
    // caches absorb the window's re-reads; it wants the invocations).
    std::uint32_t stream_column_rows = 16;
    // Rows per workgroup of the Laplace solver's pipe kernels (ops/laplace_multigrid.hpp): the halo
    // rows against parallelism; on a CPU device each workgroup is a thread's task, so fewer, taller.
    std::uint32_t pipe_rows = 32;
};

// Everything code paths may branch on, read once at device creation.
struct DeviceCaps {
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    std::uint32_t api_version = 0;
    std::uint32_t vendor_id = 0;
    std::uint32_t subgroup_size = 1;
    std::uint32_t max_shared_memory = 0;          // bytes per workgroup
    std::uint32_t max_workgroup_size[3] = {1, 1, 1};
    std::uint32_t max_workgroup_invocations = 1;
    std::uint32_t max_workgroup_count[3] = {1, 1, 1};
    std::uint32_t max_storage_buffer_range = 0;
    VkDeviceSize min_storage_buffer_offset_alignment = 1;
    bool timestamps = false;                      // compute-queue timestamps usable
    float timestamp_period_ns = 0.0f;             // ns per tick
    std::uint32_t timestamp_valid_bits = 0;
    bool storage_image_r32f = false;              // optimal-tiling STORAGE_IMAGE for R32_SFLOAT
    bool storage_image_rgba32f = false;
    bool storage_image_rgba8 = false;
    bool sampled_linear_rgba32f = false;          // linear filtering of sampled RGBA32F
    bool shader_float64 = false;                  // fp64 arithmetic in shaders (mixed-precision solves)
    bool subgroup_arithmetic = false;             // subgroupAdd & co. in compute shaders
    bool subgroup_shuffle_relative = false;       // subgroupShuffleUp/Down in compute shaders
    bool unified_memory = false;                  // device-local memory is host-visible (CPU drivers, iGPUs)
    DeviceQuirks quirks;
};

struct DeviceInfo {
    std::uint32_t index = 0;
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    bool has_compute = false;
};

const char* device_type_name(VkPhysicalDeviceType type);

struct ContextOptions {
    bool validation = false;      // enable VK_LAYER_KHRONOS_validation (required if true)
    std::string device_override;  // index or name substring; empty: the CELKIT_DEVICE environment variable
    // Presentation (the viewer): the instance extensions the window system needs and a function that
    // creates the window's surface on the new instance. The context then owns the surface, takes a queue
    // family that computes, draws and presents to it (one queue for everything, so compute results reach
    // the screen without a copy between queues) and enables VK_KHR_swapchain.
    std::vector<std::string> instance_extensions;
    std::function<VkSurfaceKHR(VkInstance)> create_surface;
};

class Context {
public:
    explicit Context(const ContextOptions& options = {});
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physical_device() const { return physical_device_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    // Held around every use of the queue (submits, presents): the viewer computes frames on a worker
    // thread while its UI thread draws.
    std::mutex& queue_mutex() const { return queue_mutex_; }
    // Submits one command buffer (no semaphores) under the queue mutex; with wait, also waits for the
    // queue to drain.
    void submit(VkCommandBuffer cmd, VkFence fence, bool wait = false) const;
    VkSurfaceKHR surface() const { return surface_; }  // VK_NULL_HANDLE without presentation
    std::uint32_t queue_family() const { return queue_family_; }
    std::uint32_t device_index() const { return device_index_; }
    const DeviceCaps& caps() const { return caps_; }
    Allocator& allocator() { return *allocator_; }
    // Dispatches, submits and bytes recorded on this context (gpu/traffic.hpp).
    TrafficCounters& traffic() { return traffic_; }

    const std::vector<DeviceInfo>& devices() const { return devices_; }
    bool validation_enabled() const { return validation_; }
    // Validation-layer errors reported since creation (warnings are not counted).
    std::uint32_t validation_errors() const { return validation_errors_.load(); }
    std::string last_validation_message() const;

    void wait_idle() const;

    // The pipeline of a declared kernel, built on first use and cached for the context's lifetime
    // (pipeline compilation costs milliseconds, far more than a dispatch).
    const Kernel& kernel(const KernelDecl& decl);

private:
    static VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                         VkDebugUtilsMessageTypeFlagsEXT types,
                                                         const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                         void* user);
    void destroy();
    void create_instance(const std::vector<std::string>& extensions);
    void choose_device(const std::string& override_spec);
    void read_caps();
    void create_device();

    bool validation_ = false;
    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    mutable std::mutex queue_mutex_;
    VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    std::uint32_t queue_family_ = 0;
    std::uint32_t device_index_ = 0;
    DeviceCaps caps_;
    std::vector<DeviceInfo> devices_;
    std::unique_ptr<Allocator> allocator_;
    std::mutex kernel_mutex_;
    std::unordered_map<const KernelDecl*, std::unique_ptr<Kernel>> kernels_;
    std::atomic<std::uint32_t> validation_errors_{0};
    TrafficCounters traffic_;
    mutable std::mutex message_mutex_;
    std::string last_message_;
};

// Lists the devices the loader sees (for `celkit devices`) without creating a logical device.
std::vector<DeviceInfo> enumerate_devices();

// The device celkit uses: `override_spec` (an index, or a case-insensitive name substring) if given,
// else the first of discrete > integrated > virtual > CPU with a compute queue. InvalidArgument when
// the override matches nothing; VulkanUnavailable when no device can compute.
std::uint32_t choose_device_index(const std::vector<DeviceInfo>& devices, const std::string& override_spec);
// The override of the environment: CELKIT_DEVICE's value, empty when unset.
std::string device_override_from_env();

}  // namespace celkit::gpu
