// The benches' traffic model (bench_model.hpp). The yardstick kernels live here: they belong to the
// measurement, not to an operator.
#include "bench_model.hpp"

#include <vector>

#include "celkit/gpu/recorder.hpp"
#include "celkit/shaders/copy_vec4.spv.h"
#include "celkit/shaders/fma_vec4.spv.h"
#include "celkit/shaders/noop.spv.h"
#include "commands.hpp"

namespace celkit::cli {

const gpu::TypedKernel<CopyPush> copy_vec4{
    "copy_vec4", celkit_spirv_copy_vec4, {gpu::BindingKind::storage_buffer, gpu::BindingKind::storage_buffer}, {256, 1, 1}};
const gpu::TypedKernel<FmaPush> fma_vec4{"fma_vec4", celkit_spirv_fma_vec4, {gpu::BindingKind::storage_buffer}, {64, 1, 1}};

namespace {

const gpu::KernelDecl noop{"noop", celkit_spirv_noop, {gpu::BindingKind::storage_buffer}, 0, {64, 1, 1}};

}  // namespace

MeasuredDevice measure_device(gpu::Context& context, VkDeviceSize bytes, int repeat)
{
    const VkBufferUsageFlags usage =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    bytes = bytes / 16 * 16;
    gpu::Buffer a(context, bytes, usage, gpu::MemoryUsage::device_local),
        b(context, bytes, usage, gpu::MemoryUsage::device_local);
    const auto count = static_cast<std::uint32_t>(bytes / 16), row = 4096u;
    const CopyPush push{static_cast<std::int32_t>(count), static_cast<std::int32_t>(row)};
    std::vector<double> copy_ms, kernel_ms, noop_ms;
    constexpr int kNoops = 256;
    for (int r = 0; r < repeat + 1; ++r) {  // the first round warms up
        gpu::Recorder rec(context, 2 + kNoops + 2);
        rec.fill(a, 0);
        rec.copy(a, 0, b, 0, bytes);
        rec.dispatch(copy_vec4,
                     {gpu::Binding::buffer(a, gpu::Access::read), gpu::Binding::buffer(b, gpu::Access::write)}, push,
                     gpu::groups_for(copy_vec4, row, (count + row - 1) / row), "copy_vec4");
        for (int k = 0; k < kNoops; ++k)
            rec.dispatch(noop, {gpu::Binding::buffer(a, gpu::Access::read_write)}, nullptr, 0, {1, 1, 1}, "noop");
        const auto t = rec.submit();
        if (r == 0 || t.size() != 3 + kNoops || t[1].gpu_ms < 0.0) continue;
        copy_ms.push_back(t[1].gpu_ms);
        kernel_ms.push_back(t[2].gpu_ms);
        double sum = 0.0;
        for (int k = 0; k < kNoops; ++k) sum += t[3 + static_cast<std::size_t>(k)].gpu_ms;
        noop_ms.push_back(sum / kNoops);
    }
    auto gbs = [&](const std::vector<double>& ms) {
        return ms.empty() ? 0.0 : 2.0 * static_cast<double>(bytes) / (median(ms) * 1e6);
    };
    MeasuredDevice d;
    d.model = {context.caps().name + " (measured)", gbs(kernel_ms), noop_ms.empty() ? 0.0 : median(noop_ms) * 1e3};
    d.transfer_gbs = gbs(copy_ms);
    return d;
}

void print_traffic_header()
{
    std::printf("%-26s %10s %8s %10s %12s %12s %12s\n", "traffic", "dispatches", "submits", "MB", "model here",
                "model H100", "measured");
}

void print_traffic_row(const std::string& what, const gpu::TrafficSnapshot& t, double measured_ms,
                       const gpu::DeviceModel& here)
{
    const gpu::DeviceModel h100 = gpu::h100_model();
    std::printf("%-26s %10llu %8llu %10.1f %10.2f ms %9.3f ms %9.1f ms\n", what.c_str(),
                static_cast<unsigned long long>(t.dispatches), static_cast<unsigned long long>(t.submits),
                static_cast<double>(t.bytes()) / 1e6, here.ms(t), h100.ms(t), measured_ms);
}

}  // namespace celkit::cli
