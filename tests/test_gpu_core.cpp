// The Vulkan layer: device choice, capabilities, sub-allocation, transfers, barriers, timestamps,
// images, error reporting, and that the validation messenger really counts errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include "ops/filter_gpu.hpp"
#include "celkit/gpu/context.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/memory.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/shaders/sample_image.spv.h"
#include "gpu_test.hpp"

namespace celkit::test {
namespace {

using gpu::DeviceInfo;

TEST(DeviceChoice, PrefersDiscreteThenIntegratedThenCpu)
{
    const std::vector<DeviceInfo> devices{{0, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU, true},
                                          {1, "Intel UHD", VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU, true},
                                          {2, "NVIDIA H100", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, true}};
    EXPECT_EQ(gpu::choose_device_index(devices, ""), 2u);
    EXPECT_EQ(gpu::choose_device_index({devices[0], devices[1]}, ""), 1u);
    EXPECT_EQ(gpu::choose_device_index({devices[0]}, ""), 0u);
}

TEST(DeviceChoice, SkipsDevicesWithoutCompute)
{
    const std::vector<DeviceInfo> devices{{0, "llvmpipe", VK_PHYSICAL_DEVICE_TYPE_CPU, true},
                                          {1, "display only", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, false}};
    EXPECT_EQ(gpu::choose_device_index(devices, ""), 0u);
    EXPECT_THROW(gpu::choose_device_index({devices[1]}, ""), gpu::VulkanUnavailable);
    EXPECT_THROW(gpu::choose_device_index({}, ""), gpu::VulkanUnavailable);
}

TEST(DeviceChoice, OverrideByIndexOrNameSubstring)
{
    const std::vector<DeviceInfo> devices{{0, "llvmpipe (LLVM 15)", VK_PHYSICAL_DEVICE_TYPE_CPU, true},
                                          {1, "NVIDIA H100", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, true}};
    EXPECT_EQ(gpu::choose_device_index(devices, "0"), 0u);
    EXPECT_EQ(gpu::choose_device_index(devices, "LLVMpipe"), 0u);
    EXPECT_EQ(gpu::choose_device_index(devices, "h100"), 1u);
    try {
        gpu::choose_device_index(devices, "radeon");
        FAIL() << "expected InvalidArgument";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("radeon"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("NVIDIA H100"), std::string::npos);  // lists what exists
    }
    EXPECT_THROW(gpu::choose_device_index(devices, "7"), InvalidArgument);
}

TEST(VulkanError, NamesTheResultFileAndLine)
{
    try {
        CELKIT_VK_CHECK(VK_ERROR_OUT_OF_DEVICE_MEMORY);
        FAIL();
    } catch (const gpu::VulkanError& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.result(), VK_ERROR_OUT_OF_DEVICE_MEMORY);
        EXPECT_NE(what.find("VK_ERROR_OUT_OF_DEVICE_MEMORY"), std::string::npos);
        EXPECT_NE(what.find("test_gpu_core.cpp"), std::string::npos);
    }
}

class GpuCore : public GpuTest {};

TEST_F(GpuCore, CapabilitiesAreRecorded)
{
    const gpu::DeviceCaps& caps = context().caps();
    EXPECT_FALSE(caps.name.empty());
    EXPECT_GE(caps.subgroup_size, 1u);
    EXPECT_GE(caps.max_shared_memory, 16384u);  // Vulkan minimum
    EXPECT_GE(caps.max_workgroup_invocations, 128u);
    EXPECT_GE(caps.max_workgroup_size[0], 128u);
    if (caps.timestamps) {
        EXPECT_GT(caps.timestamp_period_ns, 0.0f);
        EXPECT_GE(caps.timestamp_valid_bits, 36u);  // Vulkan requires 36..64 when supported
    }
    EXPECT_TRUE(caps.storage_image_rgba32f);  // required by Vulkan for storage images
    EXPECT_TRUE(context().validation_enabled());
}

TEST_F(GpuCore, SmallBuffersShareOneMemoryBlock)
{
    gpu::Allocator& allocator = context().allocator();
    const std::size_t blocks_before = allocator.block_count();
    {
        std::vector<gpu::Buffer> buffers;
        for (int i = 0; i < 100; ++i)
            buffers.emplace_back(context(), 1000 + 17 * i, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                 gpu::MemoryUsage::device_local);
        EXPECT_LE(allocator.block_count(), blocks_before + 1);
        EXPECT_GE(allocator.allocation_count(), 100u);
    }
    EXPECT_LE(allocator.block_count(), blocks_before + 1);  // an emptied block may be kept
    allocator.release_empty();
    EXPECT_LE(allocator.block_count(), blocks_before);
}

TEST_F(GpuCore, EmptyBlocksAreKeptWithinTheirBudget)
{
    gpu::Allocator& allocator = context().allocator();
    allocator.release_empty();
    const std::size_t blocks_before = allocator.block_count();
    const VkDeviceSize block = gpu::Allocator::kBlockSize;
    const std::size_t keep = static_cast<std::size_t>(gpu::Allocator::kKeepEmpty / block);
    std::size_t created = 0;
    {
        // A block each (each buffer takes more than half of one); at most one may fit a live block.
        std::vector<gpu::Buffer> buffers;
        for (std::size_t i = 0; i < keep + 3; ++i)
            buffers.emplace_back(context(), block / 2 + 4096, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                 gpu::MemoryUsage::device_local);
        created = allocator.block_count() - blocks_before;
        EXPECT_GE(created, keep + 2);
    }
    // Emptied: kKeepEmpty's worth stays, for the next allocations, which take it without allocating.
    const std::size_t kept = blocks_before + keep;
    EXPECT_EQ(allocator.block_count(), kept);
    {
        gpu::Buffer again(context(), block / 2 + 4096, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                          gpu::MemoryUsage::device_local);
        EXPECT_EQ(allocator.block_count(), kept);
    }
    allocator.release_empty();
    EXPECT_EQ(allocator.block_count(), blocks_before);
}

TEST_F(GpuCore, UploadDownloadRoundTripOddSizes)
{
    for (int n : {1, 5, 85, 1001}) {
        std::vector<float> data(n);
        std::iota(data.begin(), data.end(), -3.5f);
        gpu::Buffer buffer(context(), n * sizeof(float),
                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                               VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                           gpu::MemoryUsage::device_local);
        std::vector<float> back(n, 0.0f);
        gpu::Recorder rec(context());
        rec.upload(buffer, std::as_bytes(std::span(data)));
        rec.download(buffer, std::as_writable_bytes(std::span(back)));
        rec.submit();
        EXPECT_EQ(back, data) << n;
    }
}

TEST_F(GpuCore, BarriersOnlyBetweenDependentPasses)
{
    ImageF img(17, 5, 1, 0.25f);
    gpu::GpuImage a(context(), 17, 5, 1), b(context(), 17, 5, 1), c(context(), 17, 5, 1), d(context(), 17, 5, 1);
    gpu::Recorder rec(context());
    gpu::upload(rec, a, img);
    gpu::upload(rec, c, img);
    EXPECT_EQ(rec.barrier_count(), 0u);  // two uploads to different buffers are independent
    const std::vector<float> w{1.0f};
    const gpu::Buffer& weights = rec.constants(w);
    EXPECT_EQ(rec.barrier_count(), 0u);
    namespace k = ops::filter_gpu;
    const k::FilterPush push{17, 5, 0, 0, {}};
    auto conv = [&](const gpu::GpuImage& s, const gpu::GpuImage& t) {
        rec.dispatch(k::conv_rows, {gpu::Binding::buffer(s.buffer(), gpu::Access::read),
                                    gpu::Binding::buffer(t.buffer(), gpu::Access::write),
                                    gpu::Binding::buffer(weights, gpu::Access::read)},
                     push, gpu::groups_for(k::conv_rows, 17, 5, 1, {4, 1, 1}), "copy");
    };
    conv(a, b);  // reads uploads: one barrier
    EXPECT_EQ(rec.barrier_count(), 1u);
    conv(c, d);  // independent of a->b, and c's upload is already synchronised
    EXPECT_EQ(rec.barrier_count(), 1u);
    conv(b, a);  // reads b written by the first pass: barrier
    EXPECT_EQ(rec.barrier_count(), 2u);
    ImageF out;
    gpu::download(rec, a, out);
    const auto times = rec.submit();
    EXPECT_EQ(out.at(16, 4), 0.25f);
    ASSERT_FALSE(times.empty());
    EXPECT_EQ(times.back().name, "download");
    if (context().caps().timestamps) {
        for (const auto& t : times) EXPECT_GE(t.gpu_ms, 0.0) << t.name;
    }
}

// A typed declaration takes only its own push struct: another of the same size does not compile.
template <typename Kernel, typename Push>
concept Dispatchable = requires(gpu::Recorder& rec, const Kernel& kernel, const Push& push) {
    rec.dispatch(kernel, {}, push, std::array<std::uint32_t, 3>{1, 1, 1}, "x");
};
static_assert(Dispatchable<gpu::TypedKernel<ops::filter_gpu::FilterPush>, ops::filter_gpu::FilterPush>);
static_assert(!Dispatchable<gpu::TypedKernel<ops::filter_gpu::FilterPush>, ops::filter_gpu::UpsamplePush>);
static_assert(sizeof(ops::filter_gpu::UpsamplePush) == sizeof(ops::filter_gpu::MaskPush));
static_assert(!Dispatchable<gpu::TypedKernel<ops::filter_gpu::UpsamplePush>, ops::filter_gpu::MaskPush>);

TEST_F(GpuCore, PushConstantAndBindingMismatchesAreRejected)
{
    gpu::GpuImage a(context(), 4, 4, 1);
    gpu::Recorder rec(context());
    namespace k = ops::filter_gpu;
    const k::UpsamplePush wrong{4, 4, 0, 0};
    // The untyped form checks the size at run time, and the binding count.
    EXPECT_THROW(rec.dispatch(k::conv_rows.decl, {gpu::Binding::buffer(a.buffer(), gpu::Access::read)}, &wrong,
                              sizeof wrong, {1, 1, 1}, "x"),
                 Error);
    const k::FilterPush right{4, 4, 0, 0, {}};
    EXPECT_THROW(rec.dispatch(k::conv_rows, {gpu::Binding::buffer(a.buffer(), gpu::Access::read)}, right, {1, 1, 1}, "x"),
                 Error);
    rec.submit();
}

TEST_F(GpuCore, ImageRoundTripThroughBuffers)
{
    const std::uint32_t w = 17, h = 5;
    gpu::Image2D image(context(), w, h, VK_FORMAT_R32_SFLOAT);
    std::vector<float> data(w * h), back(w * h, 0.0f);
    std::iota(data.begin(), data.end(), 0.5f);
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    gpu::Buffer src(context(), data.size() * 4, usage, gpu::MemoryUsage::device_local);
    gpu::Buffer dst(context(), data.size() * 4, usage, gpu::MemoryUsage::device_local);
    gpu::Recorder rec(context());
    rec.upload(src, std::as_bytes(std::span(data)));
    rec.copy_buffer_to_image(src, image);
    rec.copy_image_to_buffer(image, dst);
    rec.download(dst, std::as_writable_bytes(std::span(back)));
    rec.submit();
    EXPECT_EQ(back, data);
    EXPECT_EQ(image.layout(), VK_IMAGE_LAYOUT_GENERAL);
}

const gpu::KernelDecl sample_image_kernel{
    "sample_image",
    celkit_spirv_sample_image,
    {gpu::BindingKind::sampled_image, gpu::BindingKind::storage_image, gpu::BindingKind::storage_buffer},
    16,
    {8, 8, 1}};

TEST_F(GpuCore, SampledAndStorageImagesInADispatch)
{
    const std::uint32_t tw = 5, th = 3, w = 10, h = 6;  // 2x magnification: texel offsets of 1/4 and 3/4
    std::vector<float> texels(tw * th);
    for (std::uint32_t i = 0; i < texels.size(); ++i) texels[i] = static_cast<float>((i * 7) % 11) / 10.0f;
    gpu::Image2D texture(context(), tw, th, VK_FORMAT_R32_SFLOAT);
    gpu::Image2D stored(context(), w, h, VK_FORMAT_R32_SFLOAT);
    const gpu::Sampler sampler(context(), VK_FILTER_LINEAR);
    const VkBufferUsageFlags usage =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    gpu::Buffer staging(context(), texels.size() * 4, usage, gpu::MemoryUsage::device_local);
    gpu::Buffer out(context(), w * h * 4, usage, gpu::MemoryUsage::device_local);
    gpu::Buffer stored_copy(context(), w * h * 4, usage, gpu::MemoryUsage::device_local);
    std::vector<float> sampled(w * h), from_image(w * h);
    gpu::Recorder rec(context());
    rec.upload(staging, std::as_bytes(std::span(texels)));
    rec.copy_buffer_to_image(staging, texture);
    const std::int32_t push[4] = {static_cast<std::int32_t>(w), static_cast<std::int32_t>(h), 0, 0};
    rec.dispatch(sample_image_kernel,
                 {gpu::Binding::sampled_image(texture, sampler), gpu::Binding::storage_image(stored, gpu::Access::write),
                  gpu::Binding::buffer(out, gpu::Access::write)},
                 push, sizeof push, gpu::groups_for(sample_image_kernel, w, h), "sample");
    rec.copy_image_to_buffer(stored, stored_copy);
    rec.download(out, std::as_writable_bytes(std::span(sampled)));
    rec.download(stored_copy, std::as_writable_bytes(std::span(from_image)));
    rec.submit();

    VkPhysicalDeviceProperties props{};
    vkGetPhysicalDeviceProperties(context().physical_device(), &props);
    const float tol = 1.0f / static_cast<float>(1u << props.limits.subTexelPrecisionBits) + 1e-6f;  // range is 1
    auto texel = [&](int x, int y) {
        return texels[std::clamp(y, 0, int(th) - 1) * tw + std::clamp(x, 0, int(tw) - 1)];
    };
    for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x) {
            const float u = (x + 0.5f) / 2.0f - 0.5f, v = (y + 0.5f) / 2.0f - 0.5f;
            const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
            const float fx = u - x0, fy = v - y0;
            const float expect = (texel(x0, y0) * (1 - fx) + texel(x0 + 1, y0) * fx) * (1 - fy) +
                                 (texel(x0, y0 + 1) * (1 - fx) + texel(x0 + 1, y0 + 1) * fx) * fy;
            EXPECT_NEAR(sampled[y * w + x], expect, tol) << x << "," << y;
        }
    EXPECT_EQ(from_image, sampled);  // the storage image holds what the buffer got
}

// The zero-error checks of every GPU test are only meaningful if errors are really counted.
TEST(Validation, MessengerCountsErrors)
{
    gpu::ContextOptions options;
    options.validation = true;
    gpu::Context ctx(options);
    EXPECT_EQ(ctx.validation_errors(), 0u);
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = 0;  // invalid: size must be > 0
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    const VkResult r = vkCreateBuffer(ctx.device(), &info, nullptr, &buffer);
    if (r == VK_SUCCESS && buffer) vkDestroyBuffer(ctx.device(), buffer, nullptr);
    EXPECT_GE(ctx.validation_errors(), 1u);
    EXPECT_FALSE(ctx.last_validation_message().empty());
}

}  // namespace
}  // namespace celkit::test
