// GPU outline inputs (segment/outline.hpp): per band of input rows, upsample4x (the dense intensity),
// the 4x LoG from the input (ops::log4x_band_gpu), then segment_outline_inputs; one submit per band. Bands keep every
// dense binding under maxStorageBufferRange (128 MiB on lavapipe: 2048x2048 at 4x is 256 MiB per plane) and bound the
// staging memory; the halo of ceil(r/4) + 1 input rows makes each band equal to the same rows of the whole-image
// result.
#include <algorithm>
#include <cstring>

#include "../ops/gpu_run.hpp"
#include "celkit/gpu/kernel.hpp"
#include "celkit/shaders/segment_outline_inputs.spv.h"
#include "celkit/ops/filter_kernels.hpp"
#include "celkit/ops/log_filter.hpp"
#include "celkit/segment/outline.hpp"

namespace celkit::segment {

// The kernels of this pass, declared beside it (shaders/segment_outline_inputs*.comp).
namespace {
constexpr gpu::BindingKind B = gpu::BindingKind::storage_buffer;
namespace k {

// Segmentation outline inputs (segment/outline.hpp): pixels [first, first + count) of the band.
struct SegmentInputsPush {
    std::int32_t first, count;
    float threshold;
    std::int32_t stride;  // words per row of the 2-D dispatch grid
};
static_assert(sizeof(SegmentInputsPush) == 16);

// intensity, response -> sharpened, packed mask bytes
const gpu::TypedKernel<SegmentInputsPush> segment_outline_inputs{"segment_outline_inputs", celkit_spirv_segment_outline_inputs, {B, B, B, B}, {64, 1, 1}};

}  // namespace k
}  // namespace

using gpu::Access;
using gpu::Binding;

void sharpen_and_mask_gpu(gpu::Recorder& rec, const gpu::GpuImage& intensity, const gpu::GpuImage& response, int row0,
                          int rows, const gpu::GpuImage& sharpened, const gpu::Buffer& mask, float threshold)
{
    const int w = intensity.width();
    if (response.width() != w || response.height() != intensity.height() || row0 < 0 || rows <= 0 ||
        row0 + rows > intensity.height() || sharpened.width() != w || sharpened.height() != rows ||
        mask.size() < (static_cast<VkDeviceSize>(w) * rows + 3) / 4 * 4)
        throw InvalidArgument("sharpen_and_mask_gpu: shapes do not match");
    const auto words = static_cast<std::uint32_t>((w * rows + 3) / 4);
    const std::uint32_t stride = std::min<std::uint32_t>(words, 65536);
    const k::SegmentInputsPush push{row0 * w, w * rows, threshold, static_cast<std::int32_t>(stride)};
    rec.dispatch(k::segment_outline_inputs,
                 {Binding::buffer(intensity.buffer(), Access::read), Binding::buffer(response.buffer(), Access::read),
                  Binding::buffer(sharpened.buffer(), Access::write), Binding::buffer(mask, Access::write)},
                 push, gpu::groups_for(k::segment_outline_inputs, stride, (words + stride - 1) / stride),
                 "segment_outline_inputs");
}

OutlineInputs outline_inputs(const ImageF& luminance, const OutlineInputParams& params, const ops::Exec& exec)
{
    if (exec.backend == ops::Backend::cpu) return outline_inputs_cpu(luminance, params);
    if (luminance.channels() != 1) throw InvalidArgument("outline inputs: luminance must have one channel");
    const int s = params.supersample;
    if (s != 1 && s != 4) throw InvalidArgument("segmentation supersample must be 1 or 4");
    ops::check_sigma(params.sigma);
    gpu::Context& ctx = ops::detail::require_context(exec);
    const int w = luminance.width(), h = luminance.height(), dw = s * w;
    const float dense_sigma = params.sigma * static_cast<float>(s);
    const int halo = (ops::log_radius(dense_sigma) + s - 1) / s + 1;
    // Dense band bytes (halo included) within one binding.
    const auto fit =
        static_cast<long long>(ctx.caps().max_storage_buffer_range / (VkDeviceSize(s) * s * w * sizeof(float)));
    if (fit <= 2 * halo)
        throw InvalidArgument("image too wide for segmentation on this device (" + std::to_string(w) + " px)");
    const int band =
        params.gpu_band_rows > 0 ? params.gpu_band_rows : static_cast<int>(std::min<long long>(h, fit - 2 * halo));

    OutlineInputs out{ImageF(dw, s * h, 1), ImageF(dw, s * h, 1), ImageU8(dw, s * h, 1)};
    gpu::GpuImage src(ctx, w, h, 1);
    for (int y0 = 0; y0 < h; y0 += band) {
        const int y1 = std::min(h, y0 + band);
        const int a = std::max(0, y0 - halo), b = std::min(h, y1 + halo);
        gpu::Recorder rec(ctx);
        if (y0 == 0) rec.upload(src.buffer(), std::as_bytes(luminance.plane(0)));
        const int rows = s * (y1 - y0), first_row = s * (y0 - a);
        const auto& dense = rec.transient<gpu::GpuImage>(ctx, dw, s * (b - a), 1);
        const auto& response = rec.transient<gpu::GpuImage>(ctx, dw, s * (b - a), 1);
        const auto& sharpened = rec.transient<gpu::GpuImage>(ctx, dw, rows, 1);
        const VkDeviceSize pixels = VkDeviceSize(dw) * rows;
        const auto& mask = rec.transient<gpu::Buffer>(
            ctx, (pixels + 3) / 4 * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
            gpu::MemoryUsage::device_local);
        if (s == 4) {
            ops::upsample4x_band_gpu(rec, src, dense, a);              // the dense intensity itself is an output
            ops::log4x_band_gpu(rec, src, response, a, params.sigma);  // upsampling folded into the taps
        } else {
            rec.copy(src.buffer(), VkDeviceSize(a) * w * sizeof(float), dense.buffer(), 0,
                     VkDeviceSize(b - a) * w * sizeof(float));
            ops::log_filter_gpu(rec, dense, response, {dense_sigma, 1});
        }
        sharpen_and_mask_gpu(rec, dense, response, first_row, rows, sharpened, mask, params.threshold);
        const std::size_t offset = static_cast<std::size_t>(s) * y0 * dw;
        rec.download(dense.buffer(), std::as_writable_bytes(out.intensity.data().subspan(offset, pixels)),
                     VkDeviceSize(first_row) * dw * sizeof(float));
        rec.download(sharpened.buffer(), std::as_writable_bytes(out.sharpened.data().subspan(offset, pixels)));
        std::vector<std::byte> bytes((pixels + 3) / 4 * 4);
        rec.download(mask, bytes);
        ops::detail::report_times(exec, rec.submit());
        std::memcpy(out.negative.data().data() + offset, bytes.data(), pixels);
    }
    return out;
}

}  // namespace celkit::segment
