// `--backend auto`'s choice per operation (see backend_policy.hpp) and the measurements behind it.
#include "backend_policy.hpp"

#include <algorithm>
#include <array>

#include "celkit/core/error.hpp"

namespace celkit::cli {

namespace {

// Every operation a command runs, on Mesa lavapipe 22.3.6 (LLVM 15, 2 cores shared with the CPU path):
// the ratio is the whole command's wall time with --backend gpu over --backend cpu, medians of 5
// interleaved runs (a command pays the device and pipeline set-up once, so it is the figure `auto`
// decides by), with the bench's steady-state figures beside it; every pair reads CPU vs lavapipe. `auto`
// runs the GPU path on a CPU-type device only where the ratio is below 0.9 (gpu_faster); today that is
// nowhere. Measured 2026-12-17 at commit 7b0a3b3 plus the filter rewrite then in progress (the fast CPU
// filters), on a loaded machine (load average 4-6).
// Re-measure an entry, here and in the README's table, whenever the kernels or the CPU path of its
// operation change: the Laplace solver (diffuse, render) and the filters are being rewritten.
constexpr std::array measures{
    CpuDeviceMeasure{"filter gaussian", 3.55,
                     "celkit filter gaussian --sigma 2, 720x576 frame: 33 vs 117 ms; bench filters 720x576: "
                     "CPU 1.1 ms, GPU wall 23.5 ms"},
    CpuDeviceMeasure{"filter log", 3.78,
                     "celkit filter log --sigma 2, 720x576 frame: 37 vs 140 ms; bench filters: 2.0 vs 34.9 ms"},
    CpuDeviceMeasure{"filter log4x", 2.48,
                     "celkit filter log4x --sigma 1, 720x576 frame: 307 vs 762 ms; bench filters: 22.5 vs 618 ms"},
    // The exact transform: jfa runs on the GPU only, chamfer on the CPU only.
    CpuDeviceMeasure{"distance", 2.22,
                     "celkit distance, 720x576 frame: 64 vs 142 ms; bench distance 720x576: 17.6 vs 96.1 ms"},
    CpuDeviceMeasure{"diffuse", 11.8,
                     "celkit diffuse, diffuse_holes.png 160x120: 55 vs 651 ms; bench laplace --methods multigrid "
                     "direct 720x576: direct 615 ms, multigrid cold 8754 ms"},
    CpuDeviceMeasure{"paint", 1.71, "celkit paint, the bundled character scene 720x576: 147 vs 251 ms"},
    CpuDeviceMeasure{"segment", 2.98,
                     "celkit segment, the bundled cartoon 587x576: 698 vs 2079 ms; bench segment 720x576: 788 vs "
                     "2308 ms"},
    CpuDeviceMeasure{"extract", 4.08, "celkit extract, the bundled cartoon with beethoven/head.json: 1110 vs 4526 ms"},
    CpuDeviceMeasure{"compose", 3.33, "celkit compose, beethoven/composition.json: 4228 vs 14099 ms"},
    CpuDeviceMeasure{"vectorize", 2.64, "celkit vectorize, the bundled cartoon: 533 vs 1405 ms"},
    // The viewer renders on the device and asks only where its frames' solves run (celkit-viewer --solves).
    CpuDeviceMeasure{"render solves", 2.61,
                     "bench render 720x576 cold frame: normals + rounding solves 605 ms on the device (multigrid, "
                     "problems built there) vs 231 ms on the host (Eigen direct), at commit 5f5e2c1"},
    CpuDeviceMeasure{"render", 7.67,
                     "celkit render, the bundled character frame 1: 420 vs 3221 ms; bench render 720x576 cold "
                     "frame: 388 vs 4801 ms"},
};

const CpuDeviceMeasure& measure_of(std::string_view operation, std::span<const CpuDeviceMeasure> table)
{
    const auto it = std::ranges::find(table, operation, &CpuDeviceMeasure::operation);
    if (it == table.end())
        throw InvalidArgument("no backend measurement for the operation '" + std::string(operation) + "'");
    return *it;
}

}  // namespace

std::span<const CpuDeviceMeasure> cpu_device_measures()
{
    return measures;
}

std::string BackendDecision::summary() const
{
    const char* separator = reason.empty() || device.empty() ? "" : "; ";
    return std::string(ops::backend_name(backend)) + " (" + reason + separator + device + ")";
}

std::string describe_device(const gpu::DeviceInfo& device)
{
    if (device.type == VK_PHYSICAL_DEVICE_TYPE_CPU) return device.name + ", a CPU implementation";
    if (device.type == VK_PHYSICAL_DEVICE_TYPE_OTHER) return device.name + ", device type other";
    return device.name + ", " + gpu::device_type_name(device.type);
}

BackendDecision decide_backend(std::string_view asked, std::string_view operation,
                               const std::vector<gpu::DeviceInfo>& devices, std::optional<std::uint32_t> chosen,
                               std::span<const CpuDeviceMeasure> table)
{
    const CpuDeviceMeasure& measure = measure_of(operation, table);  // checked first: a bug whatever was asked
    if (asked == "cpu") return {ops::Backend::cpu, "asked for", ""};
    const auto device = chosen ? std::ranges::find(devices, *chosen, &gpu::DeviceInfo::index) : devices.end();
    if (device == devices.end()) return {ops::Backend::cpu, "no Vulkan device", ""};
    if (asked == "gpu") return {ops::Backend::gpu, "asked for", describe_device(*device)};
    if (asked != "auto")
        throw InvalidArgument("unknown backend '" + std::string(asked) + "' (expected auto, cpu or gpu)");
    // VK_PHYSICAL_DEVICE_TYPE_OTHER is taken as a GPU: only a CPU implementation shares the CPU path's cores.
    if (device->type != VK_PHYSICAL_DEVICE_TYPE_CPU) return {ops::Backend::gpu, "", describe_device(*device)};
    if (measure.gpu_faster())
        return {ops::Backend::gpu, "measured faster than the CPU path for " + std::string(operation),
                describe_device(*device)};
    const auto computes = std::ranges::count_if(devices, &gpu::DeviceInfo::has_compute);
    return {ops::Backend::cpu,
            computes == 1 ? "the only Vulkan device is a CPU implementation"
                          : "the chosen Vulkan device is a CPU implementation",
            ""};
}

}  // namespace celkit::cli
