// `--backend auto|cpu|gpu` (tools/backend_policy.cpp): which backend runs an operation on which devices,
// and the reason text the summary lines print. Fake device lists, so every case runs on any machine.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "backend_policy.hpp"
#include "celkit/core/error.hpp"

namespace celkit::test {
namespace {

using cli::decide_backend;
using gpu::DeviceInfo;
using ops::Backend;

const DeviceInfo lavapipe{0, "llvmpipe (LLVM 15.0.6, 256 bits)", VK_PHYSICAL_DEVICE_TYPE_CPU, true};
const DeviceInfo h100{1, "NVIDIA H100 PCIe", VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, true};
const DeviceInfo uhd{2, "Intel UHD 770", VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU, true};
const DeviceInfo virgl{3, "virgl", VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU, true};

TEST(BackendPolicy, AutoTakesAGpuTypeDeviceForEveryOperation)
{
    for (const DeviceInfo& d : {h100, uhd, virgl})
        for (const cli::CpuDeviceMeasure& m : cli::cpu_device_measures()) {
            const cli::BackendDecision c = decide_backend("auto", m.operation, {lavapipe, d}, d.index);
            EXPECT_EQ(c.backend, Backend::gpu) << m.operation << " on " << d.name;
            EXPECT_EQ(c.summary(), "gpu (" + d.name + ", " + gpu::device_type_name(d.type) + ")");
        }
    EXPECT_EQ(decide_backend("auto", "render", {h100}, 1u).summary(), "gpu (NVIDIA H100 PCIe, discrete GPU)");
}

TEST(BackendPolicy, AutoOnACpuImplementationFollowsTheMeasurements)
{
    int faster = 0;
    for (const cli::CpuDeviceMeasure& m : cli::cpu_device_measures()) {
        const cli::BackendDecision c = decide_backend("auto", m.operation, {lavapipe}, 0u);
        if (m.gpu_faster()) {
            ++faster;
            EXPECT_EQ(c.backend, Backend::gpu) << m.operation;
            EXPECT_EQ(c.summary(), "gpu (measured faster than the CPU path for " + std::string(m.operation) +
                                       "; llvmpipe (LLVM 15.0.6, 256 bits), a CPU implementation)");
        } else {
            EXPECT_EQ(c.backend, Backend::cpu) << m.operation;
            EXPECT_EQ(c.summary(), "cpu (the only Vulkan device is a CPU implementation)");
        }
    }
    EXPECT_LT(faster, static_cast<int>(cli::cpu_device_measures().size()));
    // A table with an operation measured faster on the CPU device (today's has none).
    const cli::CpuDeviceMeasure table[]{{"filter log4x", 0.5, "test"}, {"render", 0.95, "test"}};
    EXPECT_EQ(decide_backend("auto", "filter log4x", {lavapipe}, 0u, table).summary(),
              "gpu (measured faster than the CPU path for filter log4x; llvmpipe (LLVM 15.0.6, 256 bits), a CPU "
              "implementation)");
    EXPECT_EQ(decide_backend("auto", "render", {lavapipe}, 0u, table).backend, Backend::cpu);  // within the margin
    EXPECT_EQ(decide_backend("auto", "render", {lavapipe, h100}, 1u, table).backend, Backend::gpu);
    EXPECT_THROW(decide_backend("auto", "segment", {lavapipe}, 0u, table), InvalidArgument);
    // A CPU implementation chosen among other devices (CELKIT_DEVICE=llvmpipe) says so.
    EXPECT_EQ(decide_backend("auto", "segment", {lavapipe, h100}, 0u).summary(),
              "cpu (the chosen Vulkan device is a CPU implementation)");
}

TEST(BackendPolicy, AskedForAndNoDevice)
{
    EXPECT_EQ(decide_backend("cpu", "render", {h100}, 1u).summary(), "cpu (asked for)");
    EXPECT_EQ(decide_backend("cpu", "render", {}, std::nullopt).summary(), "cpu (asked for)");
    const cli::BackendDecision forced = decide_backend("gpu", "render", {lavapipe}, 0u);
    EXPECT_EQ(forced.backend, Backend::gpu);
    EXPECT_EQ(forced.summary(), "gpu (asked for; llvmpipe (LLVM 15.0.6, 256 bits), a CPU implementation)");
    EXPECT_EQ(decide_backend("gpu", "filter log", {h100}, 1u).summary(),
              "gpu (asked for; NVIDIA H100 PCIe, discrete GPU)");
    EXPECT_EQ(decide_backend("auto", "paint", {}, std::nullopt).summary(), "cpu (no Vulkan device)");
}

TEST(BackendPolicy, TheTableNamesEachOperationOnce)
{
    std::set<std::string> seen;
    for (const cli::CpuDeviceMeasure& m : cli::cpu_device_measures()) {
        EXPECT_TRUE(seen.insert(std::string(m.operation)).second) << m.operation;
        EXPECT_GT(m.gpu_over_cpu, 0.0) << m.operation << ": not measured";
        EXPECT_FALSE(m.measured.empty()) << m.operation;
    }
    for (const char* op : {"filter gaussian", "filter log", "filter log4x", "distance", "diffuse", "paint", "segment",
                           "extract", "compose", "vectorize", "render"})
        EXPECT_TRUE(seen.contains(op)) << op << " has no entry";
    EXPECT_THROW(decide_backend("auto", "sharpen", {lavapipe}, 0u), InvalidArgument);
    EXPECT_THROW(decide_backend("cpu", "sharpen", {}, std::nullopt), InvalidArgument);
}

}  // namespace
}  // namespace celkit::test
