// The traffic model in the benches (README, "Traffic model"): the device's copy bandwidth (a compute
// copy kernel) and per-dispatch overhead (dependent empty dispatches) measured in the same run, and the
// rows that print a solve's or a frame's dispatches, submits and bytes with its modelled time on this
// device and on the assumed H100-class card beside the measured time.
#pragma once

#include <cstdio>
#include <string>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/kernel.hpp"
#include "celkit/gpu/traffic.hpp"

namespace celkit::cli {

// The yardstick kernels (shaders/copy_vec4.comp, fma_vec4.comp): they belong to the measurement, not to
// an operator.
struct CopyPush {
    std::int32_t count, row;  // vec4s to copy; invocations per row of the dispatch grid
};
static_assert(sizeof(CopyPush) == 8);
struct FmaPush {
    std::int32_t count, row, iters;  // invocations; per row of the dispatch grid; rounds of 8 vec4 FMAs
    float b;
};
static_assert(sizeof(FmaPush) == 16);
extern const gpu::TypedKernel<CopyPush> copy_vec4;  // src -> dst (the bandwidth yardstick)
extern const gpu::TypedKernel<FmaPush> fma_vec4;    // -> dst (the FMA-rate yardstick of `bench filters`)

struct MeasuredDevice {
    gpu::DeviceModel model;     // this device: copy-kernel bandwidth, empty-dispatch overhead
    double transfer_gbs = 0.0;  // vkCmdCopyBuffer, for comparison
};

// Copies `bytes` each way (median of `repeat`) and times 256 dependent empty dispatches.
MeasuredDevice measure_device(gpu::Context& context, VkDeviceSize bytes, int repeat);

// "dispatches, submits, MB, modelled here, modelled H100, measured" for one solve or frame.
void print_traffic_header();
void print_traffic_row(const std::string& what, const gpu::TrafficSnapshot& t, double measured_ms,
                       const gpu::DeviceModel& here);

}  // namespace celkit::cli
