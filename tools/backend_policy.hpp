// What `--backend auto|cpu|gpu` runs an operation on, and why (issue 19, item 6). A GPU-type Vulkan
// device (discrete, integrated or virtual) runs the GPU path; a CPU implementation of Vulkan (lavapipe)
// runs it only for the operations that the benches measured faster on it than the CPU reference, listed
// in one table (backend_policy.cpp). A pure function of the device list, so it is tested without devices.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "celkit/gpu/context.hpp"
#include "celkit/ops/backend.hpp"

namespace celkit::cli {

// One measured operation on a CPU-type device: GPU-path time over CPU-path time, both on the same cores.
struct CpuDeviceMeasure {
    std::string_view operation;  // the key a command passes: "filter log4x", "segment", ...
    double gpu_over_cpu;         // median GPU-path time / median CPU-path time
    std::string_view measured;   // the bench (or command) and the size that gave the ratio
    // `auto` runs the GPU path on a CPU-type device only below this ratio: a margin for noise between runs.
    bool gpu_faster() const { return gpu_over_cpu < 0.9; }
};

// The table, in the order of the README's.
std::span<const CpuDeviceMeasure> cpu_device_measures();

struct BackendDecision {
    ops::Backend backend = ops::Backend::cpu;
    std::string reason;  // why, when not the device alone: "asked for", "no Vulkan device", ...
    std::string device;  // the GPU path's device (describe_device), empty for the CPU path
    // What the summary lines print after "on": "cpu (asked for)", "gpu (NVIDIA ..., discrete GPU)",
    // "gpu (asked for; llvmpipe (LLVM 15.0.6, 256 bits), a CPU implementation)".
    std::string summary() const;
};

// `asked` is "auto", "cpu" or "gpu"; `operation` a key of the table (InvalidArgument otherwise, a bug of
// the caller); `devices` and `chosen` as gpu::enumerate_devices() and gpu::choose_device_index() give
// them, `chosen` empty when no Vulkan device can compute. `asked` == "gpu" without a device is the
// caller's error to report (the GPU path cannot run); this returns the CPU with the reason then.
// `table`: the measurements to follow (tests pass their own).
BackendDecision decide_backend(std::string_view asked, std::string_view operation,
                               const std::vector<gpu::DeviceInfo>& devices, std::optional<std::uint32_t> chosen,
                               std::span<const CpuDeviceMeasure> table = cpu_device_measures());

// What an operation runs on, with the context of the GPU path.
struct BackendUse {
    ops::Exec exec;
    BackendDecision decision;
};

// `asked` ("auto", "cpu" or "gpu") resolved for `operation` on this machine's devices: "gpu" always
// takes the GPU path (its errors are the caller's: no device throws VulkanUnavailable), "auto" follows
// decide_backend, falling back to the CPU with a note on stderr when Vulkan is unavailable. A GPU path
// runs on `context`, created here when empty (and then kept by the caller). CELKIT_VALIDATION=1 turns
// the validation layer on, CELKIT_DEVICE picks the device.
BackendUse resolve_backend(std::string_view asked, std::string_view operation, std::unique_ptr<gpu::Context>& context);
// The options of the contexts resolve_backend creates (CELKIT_VALIDATION).
gpu::ContextOptions backend_context_options();

// "llvmpipe (LLVM 15.0.6, 256 bits), a CPU implementation", "NVIDIA H100 PCIe, discrete GPU".
std::string describe_device(const gpu::DeviceInfo& device);

}  // namespace celkit::cli
