// `--backend auto`'s choice per operation (see backend_policy.hpp) and the measurements behind it.
#include "backend_policy.hpp"

#include <algorithm>
#include <array>

#include "celkit/core/error.hpp"

namespace celkit::cli {

namespace {

// Every operation a command runs, on Mesa lavapipe 22.3.6 (LLVM 15, 2 cores shared with the CPU path):
// the ratio is the whole command's wall time with --backend gpu over --backend cpu, medians of 5
// alternating runs (tools/measure_backend_policy.sh; a command pays the device and pipeline set-up
// once, so it is the figure `auto` decides by), with a bench's steady-state figures beside some; every
// pair reads CPU vs lavapipe. `auto` runs the GPU path on a CPU-type device only where the ratio is
// below 0.9 (gpu_faster); today that is nowhere. Measured 2026-12-17 at commit c88e696 (diffuse and
// render at 2351112, after the coarse kernels' compile-time fix), load average about 1.
// Re-measure an entry, here and in the README's table, whenever the kernels or the CPU path of its
// operation change.
constexpr std::array measures{
    CpuDeviceMeasure{"filter gaussian", 3.28,
                     "celkit filter gaussian --sigma 2, 720x576 frame: 47 vs 154 ms; bench filters 720x576: "
                     "CPU 1.2 ms, GPU wall 19.2 ms"},
    CpuDeviceMeasure{"filter log", 3.34,
                     "celkit filter log --sigma 2, 720x576 frame: 50 vs 167 ms; bench filters: 2.2 vs 25.5 ms"},
    CpuDeviceMeasure{"filter log4x", 1.63,
                     "celkit filter log4x --sigma 1, 720x576 frame: 414 vs 673 ms; bench filters: 14.7 vs 174 ms"},
    // The exact transform: jfa runs on the GPU only, chamfer on the CPU only.
    CpuDeviceMeasure{"distance", 2.12,
                     "celkit distance, 720x576 frame: 95 vs 201 ms; bench distance 720x576: 8.3 vs 16.1 ms"},
    CpuDeviceMeasure{"diffuse", 12.6,
                     "celkit diffuse, diffuse_holes.png 160x120: 61 vs 769 ms (pipeline compilation dominates); "
                     "bench laplace --methods multigrid direct 720x576: direct 455 ms, multigrid cold 1035 ms"},
    CpuDeviceMeasure{"paint", 1.52, "celkit paint, the bundled character scene 720x576: 215 vs 326 ms"},
    CpuDeviceMeasure{"segment", 1.63, "celkit segment, the bundled cartoon 587x576: 629 vs 1023 ms"},
    CpuDeviceMeasure{"extract", 2.60, "celkit extract, the bundled cartoon with beethoven/head.json: 841 vs 2183 ms"},
    CpuDeviceMeasure{"compose", 1.92, "celkit compose, beethoven/composition.json: 3432 vs 6597 ms"},
    CpuDeviceMeasure{"vectorize", 1.76, "celkit vectorize, the bundled cartoon: 720 vs 1267 ms"},
    // The viewer renders on the device and asks only where its frames' solves run (celkit-viewer --solves).
    CpuDeviceMeasure{"render solves", 3.38,
                     "bench render 720x576 cold frame: normals + rounding solves 750 ms on the device (multigrid, "
                     "problems built there) vs 222 ms on the host (Eigen direct)"},
    CpuDeviceMeasure{"render", 3.51,
                     "celkit render, the bundled character frame 1: 484 vs 1701 ms; bench render 720x576 cold "
                     "frame: 261 vs 899 ms"},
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
