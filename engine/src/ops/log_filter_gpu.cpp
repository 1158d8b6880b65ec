// GPU LoG: log_rows (smooth and second-derivative rows from one read, into vec4-padded rows) and
// log_cols or log_cols_wide (their cross sum);
// the 4x LoG as log4x_rows + log4x_cols with the upsampling folded into polyphase taps (no dense
// intermediate grid); upsample4x alone; the packed LoG-negative mask (shaders/log*.comp, upsample4x.comp).
#include <algorithm>
#include <cstring>

#include "celkit/ops/filter_kernels.hpp"
#include "celkit/ops/log_filter.hpp"
#include "filter_gpu.hpp"
#include "gpu_run.hpp"

namespace celkit::ops {

namespace k = filter_gpu;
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
    const int padded = detail::padded_width(src.width());  // the rows pass stores vec4s
    const auto& smooth = rec.transient<gpu::GpuImage>(ctx, padded, src.height(), src.channels());
    const auto& second = rec.transient<gpu::GpuImage>(ctx, padded, src.height(), src.channels());
    const int r = log_radius(sigma);
    k::FilterPush push{src.width(), src.height(), r, 0, {}};
    // Push constants (cheap uniform loads on lavapipe, where buffer loads in a loop are per-lane): the
    // Gaussian half and d/g = alpha i^2 + beta, which reproduces d to about an ulp per weight.
    if (r <= k::kInlineLogRadius) {
        push.inline_weights = 1;
        for (int i = 0; i <= r; ++i) push.w[i] = lw.smooth[r + i];
        const double beta = double(lw.second[r]) / lw.smooth[r];
        // alpha from the outermost tap: the longest baseline, so the fit error stays near one ulp
        push.w[26] =
            r >= 1 ? static_cast<float>((double(lw.second[2 * r]) / lw.smooth[2 * r] - beta) / (double(r) * r)) : 0.0f;
        push.w[27] = static_cast<float>(beta);
    }
    const auto w = static_cast<std::uint32_t>(src.width()), h = static_cast<std::uint32_t>(src.height()),
               c = static_cast<std::uint32_t>(src.channels());
    rec.dispatch(k::log_rows,
                 {Binding::buffer(src.buffer(), Access::read), Binding::buffer(smooth.buffer(), Access::write),
                  Binding::buffer(second.buffer(), Access::write), Binding::buffer(weights, Access::read)},
                 push, gpu::groups_for(k::log_rows, w, h, c, {k::kRowOutputsPerInvocation, 1, 1}), "log_rows");
    const bool stream = r <= k::kStreamColumnRadius;  // (always inline weights)
    const auto& cols = stream ? k::log_cols : k::log_cols_wide;
    rec.dispatch(cols,
                 {Binding::buffer(smooth.buffer(), Access::read), Binding::buffer(second.buffer(), Access::read),
                  Binding::buffer(dst.buffer(), Access::write), Binding::buffer(weights, Access::read)},
                 push,
                 stream ? gpu::groups_for(cols, w, detail::stream_invocations(ctx.caps(), src.height()), c)
                        : gpu::groups_for(cols, w, h, c, {1, k::kColOutputsPerInvocation, 1}),
                 "log_cols");
}

}  // namespace

void upsample4x_band_gpu(gpu::Recorder& rec, const gpu::GpuImage& src, const gpu::GpuImage& dst, int row0)
{
    const int rows = dst.height() / 4;
    if (dst.width() != 4 * src.width() || dst.height() != 4 * rows || dst.channels() != src.channels() || row0 < 0 ||
        row0 + rows > src.height())
        throw InvalidArgument("upsample4x: band outside the source image");
    const k::UpsamplePush push{src.width(), src.height(), row0, rows};
    rec.dispatch(k::upsample4x,
                 {Binding::buffer(src.buffer(), Access::read), Binding::buffer(dst.buffer(), Access::write)}, push,
                 gpu::groups_for(k::upsample4x, static_cast<std::uint32_t>(src.width()),
                                 static_cast<std::uint32_t>(rows), static_cast<std::uint32_t>(src.channels())),
                 "upsample4x");
}

void upsample4x_gpu(gpu::Recorder& rec, const gpu::GpuImage& src, const gpu::GpuImage& dst)
{
    check_shape(src, dst, 4);
    upsample4x_band_gpu(rec, src, dst, 0);
}

void log4x_band_gpu(gpu::Recorder& rec, const gpu::GpuImage& src, const gpu::GpuImage& dst, int row0, float sigma,
                    int band_rows)
{
    const int w = src.width(), h = src.height(), c = src.channels();
    const int rows = dst.height() / 4;  // input rows whose dense rows dst holds
    if (dst.width() != 4 * w || dst.height() != 4 * rows || dst.channels() != c || row0 < 0 || row0 + rows > h)
        throw InvalidArgument("log4x: band outside the source image");
    const LogWeights lw = log_weights(sigma * 4.0f);
    const Polyphase4 pg = polyphase4(lw.smooth), pd = polyphase4(lw.second);
    const int count = pg.count();
    std::vector<float> taps(static_cast<std::size_t>(8 * count));  // vec4 per tap: its four phases
    for (int m = 0; m < count; ++m)
        for (int s = 0; s < 4; ++s) {
            taps[static_cast<std::size_t>(4 * m + s)] = pg.taps[static_cast<std::size_t>(s * count + m)];
            taps[static_cast<std::size_t>(4 * (count + m) + s)] = pd.taps[static_cast<std::size_t>(s * count + m)];
        }
    const gpu::Buffer& tap_buffer = rec.constants(taps);
    gpu::Context& ctx = rec.context();
    const VkDeviceSize range = ctx.caps().max_storage_buffer_range;
    const VkDeviceSize align = std::max<VkDeviceSize>(16, ctx.caps().min_storage_buffer_offset_alignment);
    const VkDeviceSize dense_row = VkDeviceSize(16) * w;  // bytes of one dense row (4W floats)
    // Output rows per band: the rows-pass outputs (c planes of band + count - 1 rows, 4W floats) and one
    // channel's window of dst (4 dense rows per input row, plus alignment slack) within one binding.
    int band = band_rows;
    if (band <= 0) {
        const auto by_rows = static_cast<long long>(range / (dense_row * c)) - (count - 1);
        const auto by_dst = static_cast<long long>((range - align) / (4 * dense_row));
        band = static_cast<int>(std::min<long long>({rows, by_rows, by_dst}));
        if (band < 1)
            throw InvalidArgument("image too wide for the 4x LoG on this device (" + std::to_string(w) + " px)");
    }
    band = std::min(band, rows);
    const int stride_rows = std::min(h, band + count - 1);
    const auto& smooth = rec.transient<gpu::GpuImage>(ctx, 4 * w, stride_rows, c);
    const auto& second = rec.transient<gpu::GpuImage>(ctx, 4 * w, stride_rows, c);
    const bool stream = count <= k::kLog4xStreamTaps;
    const auto& cols = stream ? k::log4x_cols : k::log4x_cols_wide;
    for (int a = row0; a < row0 + rows; a += band) {
        const int b = std::min(row0 + rows, a + band);
        const int ra = std::max(0, a + pg.lo), rb = std::min(h, b + pg.hi);  // input rows the taps reach
        const k::Log4xRowsPush rows_push{w, h, pg.lo, count, ra, rb - ra, stride_rows, 0};
        rec.dispatch(k::log4x_rows,
                     {Binding::buffer(src.buffer(), Access::read), Binding::buffer(smooth.buffer(), Access::write),
                      Binding::buffer(second.buffer(), Access::write), Binding::buffer(tap_buffer, Access::read)},
                     rows_push,
                     gpu::groups_for(k::log4x_rows, static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(rb - ra),
                                     static_cast<std::uint32_t>(c), {k::kLog4xRowBlock, 1, 1}),
                     "log4x_rows");
        for (int ch = 0; ch < c; ++ch) {
            // dst window from an aligned offset down to dense row 4a of this channel
            const VkDeviceSize first = (VkDeviceSize(ch) * dst.height() + 4 * VkDeviceSize(a - row0)) * dense_row;
            const VkDeviceSize start = first / align * align, end = first + 4 * VkDeviceSize(b - a) * dense_row;
            const k::Log4xColsPush cols_push{
                w,  h,       pg.lo, count, ra, stride_rows, a, b - a, static_cast<std::int32_t>((first - start) / 16),
                ch, rb - ra, 0};
            rec.dispatch(
                cols,
                {Binding::buffer(smooth.buffer(), Access::read), Binding::buffer(second.buffer(), Access::read),
                 Binding::buffer(dst.buffer(), Access::write, start, end - start),
                 Binding::buffer(tap_buffer, Access::read)},
                cols_push,
                stream ? gpu::groups_for(cols, static_cast<std::uint32_t>(w),
                                         detail::stream_invocations(ctx.caps(), b - a))
                       : gpu::groups_for(cols, static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(b - a), 1,
                                         {1, k::kLog4xWideColBlock, 1}),
                "log4x_cols");
        }
    }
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
    log4x_band_gpu(rec, src, dst, 0, params.sigma, params.gpu_band_rows);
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
    check_log_mask_params(params);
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
