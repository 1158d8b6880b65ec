// GPU LoG: optional upsample4x, then log_rows (smooth and second-derivative rows from one read) and
// log_cols (their cross sum); the packed LoG-negative mask (shaders/log_*.comp, upsample4x.comp).
#include <algorithm>
#include <cstring>

#include "celkit/gpu/kernels.hpp"
#include "celkit/ops/filter_kernels.hpp"
#include "celkit/ops/log_filter.hpp"
#include "gpu_run.hpp"

namespace celkit::ops {

namespace k = gpu::kernels;
using gpu::Access;
using gpu::Binding;

namespace {

void check_shape(const gpu::GpuImage& src, const gpu::GpuImage& dst, int scale)
{
    if (dst.width() != src.width() * scale || dst.height() != src.height() * scale || dst.channels() != src.channels())
        throw InvalidArgument("GPU filter: destination shape does not match the source and supersample factor");
}

void log_passes(gpu::Recorder& rec, const gpu::GpuImage& src, const gpu::GpuImage& dst, float sigma)
{
    const LogWeights lw = log_weights(sigma);
    std::vector<float> packed(lw.smooth);
    packed.insert(packed.end(), lw.second.begin(), lw.second.end());
    const gpu::Buffer& weights = rec.constants(packed);
    gpu::Context& ctx = rec.context();
    const auto& smooth = rec.transient<gpu::GpuImage>(ctx, src.width(), src.height(), src.channels());
    const auto& second = rec.transient<gpu::GpuImage>(ctx, src.width(), src.height(), src.channels());
    const int r = log_radius(sigma);
    k::FilterPush push{src.width(), src.height(), r, 0, {}};
    // Push constants (cheap uniform loads on lavapipe, where buffer loads in a loop are per-lane): the
    // Gaussian half and d/g = alpha i^2 + beta, which reproduces d to about an ulp per weight.
    if (r <= k::kInlineLogRadius) {
        push.inline_weights = 1;
        for (int i = 0; i <= r; ++i) push.w[i] = lw.smooth[r + i];
        const double beta = double(lw.second[r]) / lw.smooth[r];
        // alpha from the outermost tap: the longest baseline, so the fit error stays near one ulp
        push.w[26] = r >= 1 ? static_cast<float>((double(lw.second[2 * r]) / lw.smooth[2 * r] - beta) / (double(r) * r))
                            : 0.0f;
        push.w[27] = static_cast<float>(beta);
    }
    const auto w = static_cast<std::uint32_t>(src.width()), h = static_cast<std::uint32_t>(src.height()),
               c = static_cast<std::uint32_t>(src.channels());
    rec.dispatch(k::log_rows,
                 {Binding::buffer(src.buffer(), Access::read), Binding::buffer(smooth.buffer(), Access::write),
                  Binding::buffer(second.buffer(), Access::write), Binding::buffer(weights, Access::read)},
                 push, gpu::groups_for(k::log_rows, w, h, c, {k::kRowOutputsPerInvocation, 1, 1}), "log_rows");
    rec.dispatch(k::log_cols,
                 {Binding::buffer(smooth.buffer(), Access::read), Binding::buffer(second.buffer(), Access::read),
                  Binding::buffer(dst.buffer(), Access::write), Binding::buffer(weights, Access::read)},
                 push, gpu::groups_for(k::log_cols, w, h, c, {1, k::kColOutputsPerInvocation, 1}), "log_cols");
}

}  // namespace

void upsample4x_band_gpu(gpu::Recorder& rec, const gpu::GpuImage& src, const gpu::GpuImage& dst, int row0)
{
    const int rows = dst.height() / 4;
    if (dst.width() != 4 * src.width() || dst.height() != 4 * rows || dst.channels() != src.channels() || row0 < 0 ||
        row0 + rows > src.height())
        throw InvalidArgument("upsample4x: band outside the source image");
    const k::UpsamplePush push{src.width(), src.height(), row0, rows};
    rec.dispatch(k::upsample4x, {Binding::buffer(src.buffer(), Access::read), Binding::buffer(dst.buffer(), Access::write)},
                 push,
                 gpu::groups_for(k::upsample4x, static_cast<std::uint32_t>(src.width()), static_cast<std::uint32_t>(rows),
                                 static_cast<std::uint32_t>(src.channels())),
                 "upsample4x");
}

void upsample4x_gpu(gpu::Recorder& rec, const gpu::GpuImage& src, const gpu::GpuImage& dst)
{
    check_shape(src, dst, 4);
    upsample4x_band_gpu(rec, src, dst, 0);
}

void log_filter_gpu(gpu::Recorder& rec, const gpu::GpuImage& src, const gpu::GpuImage& dst, const LogParams& params)
{
    check_sigma(params.sigma);
    if (params.supersample == 1) {
        check_shape(src, dst, 1);
        log_passes(rec, src, dst, params.sigma);
        return;
    }
    if (params.supersample != 4)
        throw InvalidArgument("LoG supersample must be 1 or 4 (got " + std::to_string(params.supersample) + ")");
    check_shape(src, dst, 4);
    const float dense_sigma = params.sigma * 4.0f;
    const int halo = (log_radius(dense_sigma) + 3) / 4;  // input rows whose dense rows the filter reaches
    const int h = src.height(), c = src.channels();
    const VkDeviceSize row_bytes = VkDeviceSize(16) * src.width() * c * sizeof(float);  // 4 dense rows, all planes
    int band = params.gpu_band_rows;
    if (band <= 0) {
        const auto fit = static_cast<long long>(rec.context().caps().max_storage_buffer_range / row_bytes);
        if (fit >= h) {  // the whole dense grid fits one binding
            const auto& dense = rec.transient<gpu::GpuImage>(rec.context(), dst.width(), dst.height(), c);
            upsample4x_gpu(rec, src, dense);
            log_passes(rec, dense, dst, dense_sigma);
            return;
        }
        if (fit <= 2 * halo)
            throw InvalidArgument("image too wide for the 4x LoG on this device (" + std::to_string(src.width()) +
                                  " px at sigma " + std::to_string(params.sigma) + ")");
        band = static_cast<int>(fit) - 2 * halo;
    }
    // Bands of `band` output rows, each computed with `halo` extra input rows on both sides (fewer at the
    // image edges, where clamping is the true border rule) and copied into place.
    const int computed_rows = std::min(h, band + 2 * halo);
    gpu::Context& ctx = rec.context();
    const auto& dense = rec.transient<gpu::GpuImage>(ctx, dst.width(), 4 * computed_rows, c);
    const auto& filtered = rec.transient<gpu::GpuImage>(ctx, dst.width(), 4 * computed_rows, c);
    const VkDeviceSize dense_row = VkDeviceSize(dst.width()) * sizeof(float);
    for (int y0 = 0; y0 < h; y0 += band) {
        const int y1 = std::min(h, y0 + band);
        const int a = std::max(0, y0 - halo), b = std::min(h, y1 + halo);
        // Band images of exactly 4(b - a) dense rows: views of the scratch buffers would need their own
        // shapes, so the last, shorter bands get their own scratch images.
        const bool full = b - a == computed_rows;
        const auto& band_dense = full ? dense : rec.transient<gpu::GpuImage>(ctx, dst.width(), 4 * (b - a), c);
        const auto& band_out = full ? filtered : rec.transient<gpu::GpuImage>(ctx, dst.width(), 4 * (b - a), c);
        upsample4x_band_gpu(rec, src, band_dense, a);
        log_passes(rec, band_dense, band_out, dense_sigma);
        for (int ch = 0; ch < c; ++ch) {
            const VkDeviceSize src_off = (VkDeviceSize(ch) * 4 * (b - a) + 4 * (y0 - a)) * dense_row;
            const VkDeviceSize dst_off = (VkDeviceSize(ch) * dst.height() + 4 * y0) * dense_row;
            rec.copy(band_out.buffer(), src_off, dst.buffer(), dst_off, 4 * (y1 - y0) * dense_row);
        }
    }
}

ImageF log_filter(const ImageF& image, const LogParams& params, const Exec& exec)
{
    if (exec.backend == Backend::cpu) return log_filter_cpu(image, params);
    check_sigma(params.sigma);
    const int s = params.supersample;
    return detail::run_gpu(exec, image, image.width() * s, image.height() * s, image.channels(),
                           [&](gpu::Recorder& rec, const gpu::GpuImage& src, const gpu::GpuImage& dst) {
                               log_filter_gpu(rec, src, dst, params);
                           });
}

void log_negative_mask_gpu(gpu::Recorder& rec, const gpu::GpuImage& response, const gpu::Buffer& dst,
                           const LogMaskParams& params)
{
    const std::uint32_t count = response.plane_elements();
    if (dst.size() < (count + 3) / 4 * 4) throw InvalidArgument("LoG mask buffer too small");
    const k::MaskPush push{static_cast<std::int32_t>(count), params.threshold, 0, 0};
    rec.dispatch(k::log_negative_mask,
                 {Binding::buffer(response.buffer(), Access::read), Binding::buffer(dst, Access::write)}, push,
                 gpu::groups_for(k::log_negative_mask, (count + 3) / 4), "log_negative_mask");
}

ImageU8 log_negative_mask(const ImageF& response, const LogMaskParams& params, const Exec& exec)
{
    if (exec.backend == Backend::cpu) return log_negative_mask_cpu(response, params);
    gpu::Context& ctx = detail::require_context(exec);
    gpu::Recorder rec(ctx);
    gpu::GpuImage src(ctx, response.width(), response.height(), 1);
    const std::size_t count = src.plane_elements();
    // Only the first channel is masked: upload just that plane.
    rec.upload(src.buffer(), std::as_bytes(response.plane(0)));
    gpu::Buffer packed(ctx, (count + 3) / 4 * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                       gpu::MemoryUsage::device_local);
    log_negative_mask_gpu(rec, src, packed, params);
    std::vector<std::byte> bytes((count + 3) / 4 * 4);
    rec.download(packed, bytes);
    detail::report_times(exec, rec.submit());
    ImageU8 mask(response.width(), response.height(), 1);
    std::memcpy(mask.plane(0).data(), bytes.data(), count);
    return mask;
}

}  // namespace celkit::ops
