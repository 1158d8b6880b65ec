// Vulkan instance/device set-up and the capability record (see context.hpp).
#include "celkit/gpu/context.hpp"

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "celkit/gpu/kernel.hpp"
#include "celkit/gpu/memory.hpp"

namespace celkit::gpu {

namespace {

#if defined(__SANITIZE_ADDRESS__)
#define CELKIT_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CELKIT_ASAN 1
#endif
#endif

// Under AddressSanitizer: the loader unloads the driver (and layers) at vkDestroyInstance, after which
// their one-time global state is unreachable and LeakSanitizer reports it from an "<unknown module>"
// in every process that used the GPU. Marking the loaded drivers and layers RTLD_NODELETE keeps them,
// and that state reachable, until exit, so leak checking stays on for everything else.
void keep_drivers_loaded()
{
#ifdef CELKIT_ASAN
    dl_iterate_phdr(
        [](dl_phdr_info* info, std::size_t, void*) {
            const char* name = info->dlpi_name;
            if (name && (std::strstr(name, "libvulkan_") || std::strstr(name, "libVkLayer_")))
                dlopen(name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
            return 0;
        },
        nullptr);
#endif
}

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool has_layer(const char* name)
{
    std::uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    return std::any_of(layers.begin(), layers.end(),
                       [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool has_instance_extension(const char* name)
{
    std::uint32_t count = 0;
    vkEnumerateInstanceExtensionProperties(nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> exts(count);
    vkEnumerateInstanceExtensionProperties(nullptr, &count, exts.data());
    return std::any_of(exts.begin(), exts.end(),
                       [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

int type_rank(VkPhysicalDeviceType type)
{
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
        default: return 4;
    }
}

std::vector<DeviceInfo> describe(VkInstance instance, std::vector<VkPhysicalDevice>* handles)
{
    std::uint32_t count = 0;
    CELKIT_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
    std::vector<VkPhysicalDevice> devices(count);
    CELKIT_VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
    std::vector<DeviceInfo> infos;
    for (std::uint32_t i = 0; i < count; ++i) {
        VkPhysicalDeviceProperties props{};
        vkGetPhysicalDeviceProperties(devices[i], &props);
        std::uint32_t nq = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(devices[i], &nq, nullptr);
        std::vector<VkQueueFamilyProperties> families(nq);
        vkGetPhysicalDeviceQueueFamilyProperties(devices[i], &nq, families.data());
        const bool compute = std::any_of(families.begin(), families.end(), [](const VkQueueFamilyProperties& f) {
            return (f.queueFlags & VK_QUEUE_COMPUTE_BIT) != 0;
        });
        infos.push_back({i, props.deviceName, props.deviceType, compute});
    }
    if (handles) *handles = std::move(devices);
    return infos;
}

VkInstance make_instance(bool validation, bool debug_utils, const std::vector<std::string>& extra)
{
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "celkit";
    app.pEngineName = "celkit";
    app.apiVersion = VK_API_VERSION_1_2;
    std::vector<const char*> layers;
    std::vector<const char*> extensions;
    if (validation) layers.push_back(kValidationLayer);
    if (debug_utils) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    for (const std::string& e : extra) extensions.push_back(e.c_str());
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    VkInstance instance = VK_NULL_HANDLE;
    const VkResult r = vkCreateInstance(&info, nullptr, &instance);
    keep_drivers_loaded();
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
        throw VulkanUnavailable(std::string("no Vulkan driver available (vkCreateInstance: ") + result_name(r) +
                                "); install mesa-vulkan-drivers for the CPU device, or use --backend cpu");
    CELKIT_VK_CHECK(r);
    return instance;
}

}  // namespace

const char* device_type_name(VkPhysicalDeviceType type)
{
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
        default: return "other";
    }
}

std::uint32_t choose_device_index(const std::vector<DeviceInfo>& devices, const std::string& override_spec)
{
    if (!override_spec.empty()) {
        const bool numeric = std::all_of(override_spec.begin(), override_spec.end(),
                                         [](unsigned char c) { return std::isdigit(c) != 0; });
        for (const DeviceInfo& d : devices) {
            const bool match = numeric ? std::to_string(d.index) == override_spec
                                       : lower(d.name).find(lower(override_spec)) != std::string::npos;
            if (!match) continue;
            if (!d.has_compute) throw InvalidArgument("CELKIT_DEVICE=" + override_spec + ": device '" + d.name +
                                                      "' has no compute queue");
            return d.index;
        }
        std::string names;
        for (const DeviceInfo& d : devices) names += (names.empty() ? "" : ", ") + std::to_string(d.index) + ": " + d.name;
        throw InvalidArgument("CELKIT_DEVICE=" + override_spec + " matches no Vulkan device (devices: " +
                              (names.empty() ? "none" : names) + ")");
    }
    const DeviceInfo* best = nullptr;
    for (const DeviceInfo& d : devices)
        if (d.has_compute && (!best || type_rank(d.type) < type_rank(best->type))) best = &d;
    if (!best) throw VulkanUnavailable("no Vulkan device with a compute queue; use --backend cpu");
    return best->index;
}

std::vector<DeviceInfo> enumerate_devices()
{
    VkInstance instance = make_instance(false, false, {});
    std::vector<DeviceInfo> infos;
    try {
        infos = describe(instance, nullptr);
    } catch (...) {
        vkDestroyInstance(instance, nullptr);
        throw;
    }
    vkDestroyInstance(instance, nullptr);
    return infos;
}

Context::Context(const ContextOptions& options) : validation_(options.validation)
{
    try {
        create_instance(options.instance_extensions);
        if (options.create_surface) {
            surface_ = options.create_surface(instance_);
            if (!surface_) throw VulkanUnavailable("the window's Vulkan surface could not be created");
        }
        choose_device(options.device_override.empty() ? device_override_from_env() : options.device_override);
        read_caps();
        create_device();
        allocator_ = std::make_unique<Allocator>(*this);
    } catch (...) {
        destroy();
        throw;
    }
}

Context::~Context() { destroy(); }

void Context::destroy()
{
    if (device_) vkDeviceWaitIdle(device_);
    kernels_.clear();
    allocator_.reset();
    if (device_) vkDestroyDevice(device_, nullptr);
    if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
}

void Context::create_instance(const std::vector<std::string>& extensions)
{
    for (const std::string& e : extensions)
        if (!has_instance_extension(e.c_str()))
            throw VulkanUnavailable("the Vulkan instance extension " + e + " is not available");
    if (validation_ && !has_layer(kValidationLayer))
        throw VulkanUnavailable(std::string(kValidationLayer) +
                                " requested but not installed (Debian package vulkan-validationlayers)");
    const bool debug_utils = validation_ && has_instance_extension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    if (validation_ && !debug_utils)
        throw VulkanUnavailable("validation requested but VK_EXT_debug_utils is missing");
    instance_ = make_instance(validation_, debug_utils, extensions);
    if (!debug_utils) return;
    VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    info.pfnUserCallback = &Context::debug_callback;
    info.pUserData = this;
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (!create) throw VulkanUnavailable("vkCreateDebugUtilsMessengerEXT not available");
    CELKIT_VK_CHECK(create(instance_, &info, nullptr, &messenger_));
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                       VkDebugUtilsMessageTypeFlagsEXT /*types*/,
                                                       const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                       void* user)
{
    auto* self = static_cast<Context*>(user);
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
        self->validation_errors_.fetch_add(1);
        std::lock_guard lock(self->message_mutex_);
        self->last_message_ = data && data->pMessage ? data->pMessage : "(no message)";
        std::fprintf(stderr, "celkit: vulkan validation error: %s\n", self->last_message_.c_str());
    }
    return VK_FALSE;
}

std::string Context::last_validation_message() const
{
    std::lock_guard lock(message_mutex_);
    return last_message_;
}

void Context::choose_device(const std::string& override_spec)
{
    std::vector<VkPhysicalDevice> handles;
    devices_ = describe(instance_, &handles);
    device_index_ = choose_device_index(devices_, override_spec);
    physical_device_ = handles[device_index_];
}

void Context::read_caps()
{
    VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props2.pNext = &subgroup;
    vkGetPhysicalDeviceProperties2(physical_device_, &props2);
    const VkPhysicalDeviceProperties& p = props2.properties;
    const VkPhysicalDeviceLimits& l = p.limits;
    caps_.name = p.deviceName;
    caps_.type = p.deviceType;
    caps_.api_version = p.apiVersion;
    caps_.vendor_id = p.vendorID;
    caps_.subgroup_size = subgroup.subgroupSize;
    caps_.subgroup_arithmetic = (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) &&
                                (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_ARITHMETIC_BIT);
    caps_.subgroup_shuffle_relative = (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) &&
                                      (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_SHUFFLE_RELATIVE_BIT);
    VkPhysicalDeviceFeatures features{};
    vkGetPhysicalDeviceFeatures(physical_device_, &features);
    caps_.shader_float64 = features.shaderFloat64 == VK_TRUE;
    caps_.max_shared_memory = l.maxComputeSharedMemorySize;
    caps_.max_workgroup_invocations = l.maxComputeWorkGroupInvocations;
    for (int i = 0; i < 3; ++i) {
        caps_.max_workgroup_size[i] = l.maxComputeWorkGroupSize[i];
        caps_.max_workgroup_count[i] = l.maxComputeWorkGroupCount[i];
    }
    caps_.max_storage_buffer_range = l.maxStorageBufferRange;
    caps_.min_storage_buffer_offset_alignment = l.minStorageBufferOffsetAlignment;
    caps_.timestamp_period_ns = l.timestampPeriod;

    std::uint32_t nq = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> families(nq);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_device_, &nq, families.data());
    // Prefer a compute-only family (async compute on discrete GPUs), else any with compute; when
    // presenting, one that computes, draws and presents to the surface.
    std::uint32_t chosen = nq;
    if (surface_) {
        for (std::uint32_t i = 0; i < nq && chosen == nq; ++i) {
            VkBool32 present = VK_FALSE;
            CELKIT_VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(physical_device_, i, surface_, &present));
            const VkQueueFlags f = families[i].queueFlags;
            if (present && (f & VK_QUEUE_COMPUTE_BIT) && (f & VK_QUEUE_GRAPHICS_BIT)) chosen = i;
        }
        if (chosen == nq)
            throw VulkanUnavailable(caps_.name + " has no queue family that computes, draws and presents to the window");
    }
    for (std::uint32_t i = 0; i < nq && chosen == nq; ++i) {
        const VkQueueFlags f = families[i].queueFlags;
        if ((f & VK_QUEUE_COMPUTE_BIT) && !(f & VK_QUEUE_GRAPHICS_BIT)) chosen = i;
    }
    for (std::uint32_t i = 0; i < nq && chosen == nq; ++i)
        if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) chosen = i;
    queue_family_ = chosen;
    caps_.timestamp_valid_bits = families[chosen].timestampValidBits;
    caps_.timestamps = caps_.timestamp_valid_bits > 0 && caps_.timestamp_period_ns > 0.0f;

    auto storage = [&](VkFormat format, VkFormatFeatureFlags bit) {
        VkFormatProperties fp{};
        vkGetPhysicalDeviceFormatProperties(physical_device_, format, &fp);
        return (fp.optimalTilingFeatures & bit) != 0;
    };
    caps_.storage_image_r32f = storage(VK_FORMAT_R32_SFLOAT, VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT);
    caps_.storage_image_rgba32f = storage(VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT);
    caps_.storage_image_rgba8 = storage(VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT);
    caps_.sampled_linear_rgba32f =
        storage(VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT);

    VkPhysicalDeviceMemoryProperties mem{};
    vkGetPhysicalDeviceMemoryProperties(physical_device_, &mem);
    const VkMemoryPropertyFlags both = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
    for (std::uint32_t i = 0; i < mem.memoryTypeCount; ++i)
        if ((mem.memoryTypes[i].propertyFlags & both) == both &&
            mem.memoryHeaps[mem.memoryTypes[i].heapIndex].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT &&
            (caps_.type == VK_PHYSICAL_DEVICE_TYPE_CPU || caps_.type == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU))
            caps_.unified_memory = true;

    // The one CPU implementation celkit is measured on (lavapipe) has per-lane memory access; other
    // CPU drivers are assumed alike.
    if (caps_.type == VK_PHYSICAL_DEVICE_TYPE_CPU) caps_.quirks = {true, 64, 64};
}

void Context::create_device()
{
    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue.queueFamilyIndex = queue_family_;
    queue.queueCount = 1;
    queue.pQueuePriorities = &priority;
    VkPhysicalDeviceVulkan12Features features12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features.pNext = &features12;
    features.features.shaderFloat64 = caps_.shader_float64 ? VK_TRUE : VK_FALSE;
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    info.pNext = &features;
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queue;
    const char* swapchain = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
    if (surface_) {
        info.enabledExtensionCount = 1;
        info.ppEnabledExtensionNames = &swapchain;
    }
    CELKIT_VK_CHECK(vkCreateDevice(physical_device_, &info, nullptr, &device_));
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
}

const Kernel& Context::kernel(const KernelDecl& decl)
{
    std::lock_guard lock(kernel_mutex_);
    auto& slot = kernels_[&decl];
    if (!slot) slot = std::make_unique<Kernel>(*this, decl);
    return *slot;
}

void Context::submit(VkCommandBuffer cmd, VkFence fence, bool wait) const
{
    VkSubmitInfo info{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    info.commandBufferCount = 1;
    info.pCommandBuffers = &cmd;
    std::lock_guard lock(queue_mutex_);
    CELKIT_VK_CHECK(vkQueueSubmit(queue_, 1, &info, fence));
    if (wait) CELKIT_VK_CHECK(vkQueueWaitIdle(queue_));
}

std::string device_override_from_env()
{
    const char* env = std::getenv("CELKIT_DEVICE");
    return env ? env : "";
}

void Context::wait_idle() const
{
    std::lock_guard lock(queue_mutex_);  // vkDeviceWaitIdle uses every queue of the device
    CELKIT_VK_CHECK(vkDeviceWaitIdle(device_));
}

}  // namespace celkit::gpu
