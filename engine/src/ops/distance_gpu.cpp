// GPU distance transforms (ops/distance.hpp): the exact separable EDT as a column pass and a row pass
// (one lane per column / row, shaders/distance_columns.comp and distance_rows.comp), and jump flooding
// with a final step-1 pass (JFA+1, shaders/distance_jfa.comp). A signed transform runs the chosen
// method on the features and on their complement and combines them on the GPU (distance_signed.comp).
// One submit: upload the mask, the passes, read back distance and nearest.
#include <algorithm>
#include <string>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/kernel.hpp"
#include "celkit/shaders/distance_columns.spv.h"
#include "celkit/shaders/distance_rows.spv.h"
#include "celkit/shaders/distance_jfa.spv.h"
#include "celkit/shaders/distance_signed.spv.h"
#include "celkit/gpu/memory.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/distance.hpp"

namespace celkit::ops {

// The kernels of this pass, declared beside it (shaders/distance_columns*.comp).
namespace {
constexpr gpu::BindingKind B = gpu::BindingKind::storage_buffer;
namespace k {

// Distance transforms (ops/distance.hpp, shaders/distance_*.comp).
struct DistancePush {
    std::int32_t width, height, flag, pad;  // flag: invert (columns), with_nearest (rows, signed)
};
static_assert(sizeof(DistancePush) == 16);
struct JfaPush {
    std::int32_t width, height, mode, step, invert, with_nearest, pad0, pad1;
};
static_assert(sizeof(JfaPush) == 32);

// Distance passes: one lane per column / row (sequential scans along it), 64 lanes per group; JFA and
// the signed combination one lane per pixel, 8 x 8.
// features -> nearest feature row per column (1 lane/column)
const gpu::TypedKernel<DistancePush> distance_columns{"distance_columns", celkit_spirv_distance_columns, {B, B}, {64, 1, 1}};
// near rows, scratch v, z -> distance, nearest (1 lane/row)
const gpu::TypedKernel<DistancePush> distance_rows{"distance_rows", celkit_spirv_distance_rows, {B, B, B, B, B}, {64, 1, 1}};
// features, seeds in -> seeds out | distance, nearest
const gpu::TypedKernel<JfaPush> distance_jfa{"distance_jfa", celkit_spirv_distance_jfa, {B, B, B, B, B}, {8, 8, 1}};
// features, inside distance/nearest -> signed (in place)
const gpu::TypedKernel<DistancePush> distance_signed{"distance_signed", celkit_spirv_distance_signed, {B, B, B, B, B}, {8, 8, 1}};

}  // namespace k

using gpu::Access;
using gpu::Binding;
using gpu::Buffer;

struct Field {  // one unsigned transform's outputs
    Buffer dist, nearest;
};

class GpuDistance {
public:
    // `features`: one byte per pixel, 4 per word, alive until the recording is submitted.
    GpuDistance(gpu::Recorder& rec, const Buffer& features, int width, int height, const DistanceParams& params)
        : context_(rec.context()), rec_(rec), params_(params), width_(width), height_(height), features_(features)
    {
        const VkDeviceSize n = cells();
        gpu::Context& context = context_;
        if (params.method == DistanceMethod::exact) {
            near_row_ = gpu::storage_buffer(context, n * 4);
            v_ = gpu::storage_buffer(context, n * 4);
            z_ = gpu::storage_buffer(context, (n + static_cast<VkDeviceSize>(height_)) * 4);
        } else {
            seeds_[0] = gpu::storage_buffer(context, n * 4);
            seeds_[1] = gpu::storage_buffer(context, n * 4);
        }
    }

    VkDeviceSize cells() const { return VkDeviceSize{static_cast<std::uint32_t>(width_)} * static_cast<std::uint32_t>(height_); }

    Field run(bool invert)
    {
        Field f{gpu::storage_buffer(context_, cells() * 4), gpu::storage_buffer(context_, params_.nearest ? cells() * 8 : 16)};
        run(invert, f.dist, f.nearest);
        return f;
    }

    // Into the given buffers (`nearest` is not written without params.nearest).
    void run(bool invert, const Buffer& dist, const Buffer& nearest)
    {
        if (params_.method == DistanceMethod::exact)
            exact(invert, dist, nearest);
        else
            jfa(invert, dist, nearest);
    }

    void combine_signed(const Field& outside, const Field& inside)
    {
        const k::DistancePush push{width_, height_, params_.nearest ? 1 : 0, 0};
        rec_.dispatch(k::distance_signed,
                      {Binding::buffer(features_, Access::read), Binding::buffer(inside.dist, Access::read),
                       Binding::buffer(inside.nearest, Access::read), Binding::buffer(outside.dist, Access::read_write),
                       Binding::buffer(outside.nearest, Access::read_write)},
                      push, gpu::groups_for(k::distance_signed, static_cast<std::uint32_t>(width_), static_cast<std::uint32_t>(height_)),
                      "distance_signed");
    }

private:
    void exact(bool invert, const Buffer& dist, const Buffer& nearest)
    {
        const k::DistancePush columns{width_, height_, invert ? 1 : 0, 0};
        rec_.dispatch(k::distance_columns, {Binding::buffer(features_, Access::read), Binding::buffer(near_row_, Access::read_write)},
                      columns, gpu::groups_for(k::distance_columns, static_cast<std::uint32_t>(width_)), "distance_columns");
        const k::DistancePush rows{width_, height_, params_.nearest ? 1 : 0, 0};
        rec_.dispatch(k::distance_rows,
                      {Binding::buffer(near_row_, Access::read), Binding::buffer(v_, Access::read_write),
                       Binding::buffer(z_, Access::read_write), Binding::buffer(dist, Access::write),
                       Binding::buffer(nearest, Access::write)},
                      rows, gpu::groups_for(k::distance_rows, static_cast<std::uint32_t>(height_)), "distance_rows");
    }

    void jfa(bool invert, const Buffer& dist, const Buffer& nearest)
    {
        const auto groups = gpu::groups_for(k::distance_jfa, static_cast<std::uint32_t>(width_), static_cast<std::uint32_t>(height_));
        k::JfaPush push{width_, height_, 0, 0, invert ? 1 : 0, params_.nearest ? 1 : 0, 0, 0};
        auto pass = [&](int mode, int step, int from, bool out) {
            push.mode = mode;
            push.step = step;
            const Buffer& dummy_dist = out ? dist : seeds_[from];
            const Buffer& dummy_near = out ? nearest : seeds_[from];
            rec_.dispatch(k::distance_jfa,
                          {Binding::buffer(features_, Access::read), Binding::buffer(seeds_[from], Access::read),
                           Binding::buffer(seeds_[1 - from], Access::write), Binding::buffer(dummy_dist, Access::write),
                           Binding::buffer(dummy_near, Access::write)},
                          push, groups, mode == 0 ? "jfa_init" : mode == 1 ? "jfa_step" : "jfa_finish");
        };
        // Seeds ping-pong: init writes seeds_[1]; each step reads `cur` and writes the other.
        pass(0, 0, 0, false);
        int cur = 1;
        int step = 1;
        while (step * 2 < std::max(width_, height_)) step *= 2;
        for (; step >= 1; step /= 2) {
            pass(1, step, cur, false);
            cur = 1 - cur;
        }
        pass(1, 1, cur, false);  // JFA+1: one more step of 1 fixes most of the remaining errors
        cur = 1 - cur;
        pass(2, 0, cur, true);
    }

    gpu::Context& context_;
    gpu::Recorder& rec_;
    const DistanceParams& params_;
    int width_, height_;
    const Buffer& features_;
    Buffer near_row_, v_, z_;
    Buffer seeds_[2];
};

}  // namespace

DistanceResult distance_transform_gpu(const ImageU8& features, const DistanceParams& params, gpu::Context& context,
                                      std::vector<gpu::PassTime>* pass_times)
{
    if (features.empty() || features.channels() != 1) throw InvalidArgument("distance: features must be a 1-channel mask");
    if (params.method == DistanceMethod::chamfer) throw InvalidArgument("distance: chamfer runs on the CPU backend");
    if (features.width() > 65535 || features.height() > 32767)
        throw InvalidArgument("distance: the GPU transforms take images up to 65535 x 32767 pixels");
    const auto count = static_cast<std::size_t>(std::count_if(features.data().begin(), features.data().end(),
                                                              [](std::uint8_t v) { return v != 0; }));
    const bool none = count == 0, all = count == features.data().size();
    if (!params.allow_empty && (none || (params.signed_distance && all)))
        throw InvalidArgument(none ? "distance: no feature pixel (use allow_empty for +inf distances)"
                                   : "distance: every pixel is a feature, so the signed transform has no outside "
                                     "(use allow_empty for -inf inside)");
    gpu::Recorder rec(context, pass_times ? 64u : 0u);
    Buffer mask = gpu::storage_buffer(context, (features.data().size() + 3) / 4 * 4);
    rec.upload(mask, std::as_bytes(features.data()));
    GpuDistance transform(rec, mask, features.width(), features.height(), params);
    const Field outside = transform.run(false);
    Field inside;
    if (params.signed_distance) {
        inside = transform.run(true);
        transform.combine_signed(outside, inside);
    }
    DistanceResult result;
    result.distance = ImageF(features.width(), features.height(), 1);
    rec.download(outside.dist, std::as_writable_bytes(result.distance.data()));
    if (params.nearest) {
        result.nearest = ImageF(features.width(), features.height(), 2);
        rec.download(outside.nearest, std::as_writable_bytes(result.nearest.data()));
    }
    auto times = rec.submit();
    if (pass_times) pass_times->insert(pass_times->end(), times.begin(), times.end());
    return result;
}

void distance_transform_gpu(gpu::Recorder& rec, const gpu::Buffer& features, const gpu::GpuImage& distance)
{
    const int w = distance.width(), h = distance.height();
    if (distance.channels() != 1) throw InvalidArgument("distance: the device distance image must have 1 channel");
    if (w > 65535 || h > 32767) throw InvalidArgument("distance: the GPU transforms take images up to 65535 x 32767 pixels");
    if (features.size() < (static_cast<VkDeviceSize>(w) * static_cast<VkDeviceSize>(h) + 3) / 4 * 4)
        throw InvalidArgument("distance: the device features need one byte per pixel of the distance image");
    DistanceParams params;
    params.nearest = false;
    // The scratch buffers live as long as the recording.
    const DistanceParams& kept = rec.transient<DistanceParams>(params);
    auto& transform = rec.transient<GpuDistance>(rec, features, w, h, kept);
    const Buffer& nearest = rec.transient<Buffer>(gpu::storage_buffer(rec.context(), 16));
    transform.run(false, distance.buffer(), nearest);
}

}  // namespace celkit::ops
