// `--backend auto`'s choice per operation (see backend_policy.hpp) and the measurements behind it.
#include "backend_policy.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "celkit/core/error.hpp"

namespace celkit::cli {

namespace {

// Every operation a command runs, on Mesa lavapipe 22.3.6 (LLVM 15, 2 cores shared with the CPU path):
// the ratio is the whole command's wall time with --backend gpu over --backend cpu, medians of 5
// alternating runs (tools/measure_backend_policy.sh; a command pays the device and pipeline set-up
// once, so it is the figure `auto` decides by), with a bench's steady-state figures beside some; every
// pair reads CPU vs lavapipe. `auto` runs the GPU path on a CPU-type device only where the ratio is
// below 0.9 (gpu_faster); today that is nowhere. Measured 2026-12-22 at commit ceb4243 (after the
// allocator kept emptied blocks), on an idle 2-core AMD EPYC with lavapipe (LLVM 15.0.6).
// Re-measure an entry, here and in the README's table, whenever the kernels or the CPU path of its
// operation change.
constexpr std::array measures{
    CpuDeviceMeasure{"filter gaussian", 3.86,
                     "celkit filter gaussian --sigma 2, 720x576 frame: 44 vs 170 ms; bench filters 720x576: "
                     "CPU 1.2 ms, GPU wall 19.2 ms (2026-12-17)"},
    CpuDeviceMeasure{"filter log", 3.73,
                     "celkit filter log --sigma 2, 720x576 frame: 48 vs 179 ms; bench filters: 2.2 vs 25.5 ms"},
    CpuDeviceMeasure{"filter log4x", 1.94,
                     "celkit filter log4x --sigma 1, 720x576 frame: 261 vs 507 ms; bench filters: 14.7 vs 174 ms"},
    // The exact transform: jfa runs on the GPU only, chamfer on the CPU only.
    CpuDeviceMeasure{"distance", 2.28,
                     "celkit distance, 720x576 frame: 81 vs 185 ms; bench distance 720x576: 8.3 vs 16.1 ms"},
    CpuDeviceMeasure{"diffuse", 8.00,
                     "celkit diffuse, diffuse_holes.png 160x120: 68 vs 544 ms (pipeline compilation dominates); "
                     "bench laplace --methods multigrid direct 720x576: direct 394 ms, multigrid cold 282 ms"},
    CpuDeviceMeasure{"paint", 1.89, "celkit paint, the bundled character scene 720x576: 159 vs 300 ms"},
    CpuDeviceMeasure{"segment", 1.64, "celkit segment, the bundled cartoon 587x576: 723 vs 1185 ms"},
    CpuDeviceMeasure{"extract", 1.32, "celkit extract, the bundled cartoon with beethoven/head.json: 1126 vs 1487 ms"},
    CpuDeviceMeasure{"compose", 1.13, "celkit compose, beethoven/composition.json: 3859 vs 4344 ms"},
    CpuDeviceMeasure{"vectorize", 1.56, "celkit vectorize, the bundled cartoon: 829 vs 1293 ms"},
    // The viewer renders on the device and asks only where its frames' solves run (celkit-viewer --solves).
    CpuDeviceMeasure{"render solves", 1.05,
                     "celkit-viewer --bench, not-yet-cached frame: 412 ms with the solves on the device vs 393 ms "
                     "on the host (first frame 570 vs 453 ms: the solver's pipelines; 2026-12-22 after the "
                     "four-pixel kernels and the skipped segments); bench render 720x576 cold frame: normals + "
                     "rounding solves 124 ms of device timestamps vs 110 ms of Eigen direct"},
    CpuDeviceMeasure{"render", 3.46,
                     "celkit render, the bundled character frame 1: 351 vs 1215 ms (2026-12-22, after the heap "
                     "tuning and the four-pixel kernels); bench render 720x576 cold frame: 116-120 vs 204-217 ms "
                     "(the command pays the pipelines' compilation as well)"},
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

gpu::ContextOptions backend_context_options()
{
    gpu::ContextOptions options;
    const char* validation = std::getenv("CELKIT_VALIDATION");
    options.validation = validation && std::strcmp(validation, "0") != 0;
    return options;
}

BackendUse resolve_backend(std::string_view asked, std::string_view operation, std::unique_ptr<gpu::Context>& context)
{
    if (asked == "gpu") {  // no fallback: the context's own device choice, its errors the caller's
        if (!context) context = std::make_unique<gpu::Context>(backend_context_options());
        BackendDecision d = decide_backend(asked, operation, context->devices(), context->device_index());
        return {ops::Exec::gpu(*context), std::move(d)};
    }
    // auto: the chosen device's type decides before a logical device is made (none for the CPU path).
    std::vector<gpu::DeviceInfo> devices;
    std::optional<std::uint32_t> chosen;
    if (asked == "auto") {
        try {
            devices = gpu::enumerate_devices();
            chosen = gpu::choose_device_index(devices, gpu::device_override_from_env());
        } catch (const gpu::VulkanUnavailable& e) {
            std::fprintf(stderr, "celkit: note: %s; using the CPU backend\n", e.what());
        }
    }
    BackendDecision d = decide_backend(asked, operation, devices, chosen);
    if (d.backend == ops::Backend::cpu) return {ops::Exec::cpu(), std::move(d)};
    try {
        if (!context) context = std::make_unique<gpu::Context>(backend_context_options());
    } catch (const gpu::VulkanUnavailable& e) {
        std::fprintf(stderr, "celkit: note: %s; using the CPU backend\n", e.what());
        return {ops::Exec::cpu(), {ops::Backend::cpu, "no usable Vulkan device", ""}};
    }
    return {ops::Exec::gpu(*context), std::move(d)};
}

}  // namespace celkit::cli
