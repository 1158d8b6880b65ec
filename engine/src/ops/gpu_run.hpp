// Runs a GPU operator on host images: upload, record the operator's passes, one submit, readback.
#pragma once

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/backend.hpp"

namespace celkit::ops::detail {

inline gpu::Context& require_context(const Exec& exec)
{
    if (!exec.context) throw InvalidArgument("GPU backend requested without a Vulkan context");
    return *exec.context;
}

inline void report_times(const Exec& exec, std::vector<gpu::PassTime> times)
{
    if (exec.pass_times) exec.pass_times->insert(exec.pass_times->end(), times.begin(), times.end());
}

template <typename Record>
ImageF run_gpu(const Exec& exec, const ImageF& input, int out_width, int out_height, int out_channels, Record&& record)
{
    gpu::Context& context = require_context(exec);
    gpu::Recorder recorder(context);
    gpu::GpuImage src(context, input.width(), input.height(), input.channels());
    gpu::GpuImage dst(context, out_width, out_height, out_channels);
    gpu::upload(recorder, src, input);
    record(recorder, src, dst);
    ImageF out;
    gpu::download(recorder, dst, out);
    report_times(exec, recorder.submit());
    return out;
}

}  // namespace celkit::ops::detail
