// GPU Gaussian blur: conv_rows into a scratch image with vec4-padded rows, then conv_cols (streaming,
// radius <= 8) or conv_cols_wide into dst (shaders/conv_*.comp).
#include "celkit/ops/filter_kernels.hpp"
#include "celkit/ops/gaussian_blur.hpp"
#include "filter_gpu.hpp"
#include "gpu_run.hpp"

namespace celkit::ops {

void gaussian_blur_gpu(gpu::Recorder& rec, const gpu::GpuImage& src, const gpu::GpuImage& dst,
                       const GaussianParams& params)
{
    namespace k = filter_gpu;
    using gpu::Access;
    using gpu::Binding;
    const std::vector<float> g = gaussian_weights(params.sigma);
    const gpu::Buffer& weights = rec.constants(g);
    const auto& tmp =
        rec.transient<gpu::GpuImage>(rec.context(), detail::padded_width(src.width()), src.height(), src.channels());
    const int r = filter_radius(params.sigma);
    k::FilterPush push{src.width(), src.height(), r, 0, {}};
    if (r <= k::kInlineGaussianRadius) {  // push constants: cheap uniform loads (see filter_gpu.hpp)
        push.inline_weights = 1;
        for (int i = 0; i <= r; ++i) push.w[i] = g[r + i];
    }
    const auto w = static_cast<std::uint32_t>(src.width()), h = static_cast<std::uint32_t>(src.height()),
               c = static_cast<std::uint32_t>(src.channels());
    rec.dispatch(k::conv_rows,
                 {Binding::buffer(src.buffer(), Access::read), Binding::buffer(tmp.buffer(), Access::write),
                  Binding::buffer(weights, Access::read)},
                 push, gpu::groups_for(k::conv_rows, w, h, c, {k::kRowOutputsPerInvocation, 1, 1}), "gaussian_rows");
    const bool stream = r <= k::kStreamColumnRadius;
    const auto& cols = stream ? k::conv_cols : k::conv_cols_wide;
    rec.dispatch(cols,
                 {Binding::buffer(tmp.buffer(), Access::read), Binding::buffer(dst.buffer(), Access::write),
                  Binding::buffer(weights, Access::read)},
                 push,
                 stream ? gpu::groups_for(cols, w, detail::stream_invocations(rec.context().caps(), src.height()), c)
                        : gpu::groups_for(cols, w, h, c, {1, k::kColOutputsPerInvocation, 1}),
                 "gaussian_cols");
}

ImageF gaussian_blur(const ImageF& image, const GaussianParams& params, const Exec& exec)
{
    check_sigma(params.sigma);
    if (exec.backend == Backend::cpu) return gaussian_blur_cpu(image, params);
    return detail::run_gpu(exec, image, image.width(), image.height(), image.channels(),
                           [&](gpu::Recorder& rec, const gpu::GpuImage& src, const gpu::GpuImage& dst) {
                               gaussian_blur_gpu(rec, src, dst, params);
                           });
}

}  // namespace celkit::ops
