// The render's device-built Laplace problems (render/problems_gpu.hpp): shaders/surface_keys.comp,
// normal_problem.comp, normal_rim.comp, rounding_problem.comp, region_inradius.comp and
// region_anchor.comp, with the GPU exact distance transform (ops/distance.hpp) for the inradius.
#include "celkit/render/problems_gpu.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/kernel.hpp"
#include "celkit/gpu/planar4.hpp"
#include "celkit/ops/distance.hpp"
#include "celkit/shaders/normal_problem.spv.h"
#include "celkit/shaders/normal_rim.spv.h"
#include "celkit/shaders/region_anchor.spv.h"
#include "celkit/shaders/region_inradius.spv.h"
#include "celkit/shaders/rounding_problem.spv.h"
#include "celkit/shaders/surface_keys.spv.h"

namespace celkit::render {

namespace {

using gpu::Access;
using gpu::Binding;
using gpu::Buffer;

// problem_common.glsl's push constants (the per-pixel kernels share them).
struct ProblemPush {
    std::int32_t width, height, groups_x, mode;
    float strength, pad0, pad1, pad2;
};
static_assert(sizeof(ProblemPush) == 32);

// normal_rim.comp's: the window's Gaussian as the CPU reference computes it.
struct RimPush {
    std::int32_t width, height, radius, pad;
    float gauss[16];
};
static_assert(sizeof(RimPush) == 80);

// normal_problem()'s window (render/normals.cpp): radius 6, sigma 2.
constexpr int kRimRadius = 6;
constexpr float kRimSigma = 2.0f;

constexpr gpu::BindingKind B = gpu::BindingKind::storage_buffer;
// Word kernels: one invocation per word of kinds (4 pixels), kWordLanes per group (as many as the
// planar4 kernels: region_anchor is both), folded into rows of groups.
constexpr std::uint32_t kWordLanes = gpu::kPlanar4Lanes;
// Four pixels per lane (gpu/planar4.hpp).
const gpu::Planar4Kernel<ProblemPush> surface_keys{"surface_keys", celkit_spirv_surface_keys, {B, B, B}};
const gpu::Planar4Kernel<ProblemPush> region_inradius{"region_inradius", celkit_spirv_region_inradius, {B, B, B}};
const gpu::TypedKernel<ProblemPush> normal_problem_k{
    "normal_problem", celkit_spirv_normal_problem, {B, B, B, B, B, B, B, B, B, B}, {kWordLanes, 1, 1}};
const gpu::TypedKernel<RimPush> normal_rim{"normal_rim", celkit_spirv_normal_rim, {B, B, B}, {64, 1, 1}};
const gpu::TypedKernel<ProblemPush> rounding_problem_k{
    "rounding_problem", celkit_spirv_rounding_problem, {B, B, B, B, B, B, B, B}, {kWordLanes, 1, 1}};
// A word kernel reading and writing four pixels per access (gpu/planar4.hpp: its variants).
const gpu::Planar4Kernel<ProblemPush> region_anchor{
    "region_anchor", celkit_spirv_region_anchor, {B, B, B, B, B, B, B, B}};

constexpr std::uint32_t kWordGroupsPerRow = 4096;

}  // namespace

GpuProblemBuilder::GpuProblemBuilder(gpu::Context& context) : context_(context) {}

void GpuProblemBuilder::upload(gpu::Recorder& rec, const DepthLayers& layers)
{
    const int w = layers.region.width(), h = layers.region.height();
    const auto regions = static_cast<int>(layers.label.size());
    const auto pixels = static_cast<VkDeviceSize>(w) * static_cast<VkDeviceSize>(h);
    // Buffers the recording may still read go with it.
    auto replace = [&](Buffer& b, VkDeviceSize bytes, VkBufferUsageFlags extra = 0) {
        if (b.handle() && b.size() >= bytes) return;
        if (b.handle()) (void)rec.transient<Buffer>(std::move(b));
        b = gpu::storage_buffer(context_, bytes, extra);
    };
    if (w != width_ || h != height_) {
        replace(region_, gpu::planar4_bytes(pixels));
        replace(keys_, (pixels + 3) / 4 * 32);  // whole ivec4s (surface_keys.comp)
        replace(rim_, (pixels + 1) * 4);
        replace(features_, (pixels + 3) / 4 * 4);
        if (distance_) (void)rec.transient<std::unique_ptr<gpu::GpuImage>>(std::move(distance_));
        distance_ = std::make_unique<gpu::GpuImage>(context_, w, h, 1);
        replace(args_, 16, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
    }
    const auto per_region = static_cast<VkDeviceSize>(std::max(regions, 1)) * 4;
    replace(table_, per_region * 2);
    replace(dirichlet_, per_region);
    replace(first_, per_region);
    replace(radius_, per_region);
    width_ = w, height_ = h, regions_ = regions;
    std::vector<std::int32_t> table(static_cast<std::size_t>(regions) * 2);
    for (int r = 0; r < regions; ++r) {
        table[2 * static_cast<std::size_t>(r)] = layers.group[static_cast<std::size_t>(r)];
        table[2 * static_cast<std::size_t>(r) + 1] = layers.level[static_cast<std::size_t>(r)];
    }
    rec.upload(region_, std::as_bytes(layers.region.data()));
    rec.upload(table_, std::as_bytes(std::span<const std::int32_t>(table)));
    const ProblemPush push{w, h, 0, 0, 0.0f, 0.0f, 0.0f, 0.0f};
    rec.dispatch(surface_keys.variant(w),
                 {Binding::buffer(region_, Access::read), Binding::buffer(table_, Access::read),
                  Binding::buffer(keys_, Access::write)},
                 push, surface_keys.groups(pixels), "surface_keys");
}

namespace {

// The word kernels' push constants and groups for a w x h frame.
std::pair<ProblemPush, std::array<std::uint32_t, 3>> word_grid(int w, int h, int mode, float strength)
{
    const std::uint64_t words = (static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) + 3) / 4;
    const std::uint64_t groups = (words + kWordLanes - 1) / kWordLanes;
    const auto gx = static_cast<std::uint32_t>(std::min<std::uint64_t>(groups, kWordGroupsPerRow));
    const auto gy = static_cast<std::uint32_t>((groups + gx - 1) / gx);
    return {ProblemPush{w, h, static_cast<std::int32_t>(gx), mode, strength, 0.0f, 0.0f, 0.0f}, {gx, gy, 1}};
}

}  // namespace

// region_anchor.comp in `mode` (1 anchors + scale, 2 anchors + the rim's indirect command, 3 scale
// only); `scale` is written in modes 1 and 3 (mode 2 binds a dummy).
void GpuProblemBuilder::anchor(gpu::Recorder& rec, int mode, float strength, const gpu::Buffer& kinds,
                               const gpu::Buffer& scale)
{
    const auto [push, groups] = word_grid(width_, height_, mode, strength);
    rec.dispatch(
        region_anchor.variant(width_),
        {Binding::buffer(region_, Access::read), Binding::buffer(kinds, mode == 3 ? Access::read : Access::read_write),
         Binding::buffer(dirichlet_, Access::read), Binding::buffer(first_, Access::read),
         Binding::buffer(radius_, Access::read), Binding::buffer(scale, mode == 2 ? Access::read : Access::write),
         Binding::buffer(rim_, Access::read), Binding::buffer(args_, mode == 2 ? Access::write : Access::read)},
        push, groups, "region_anchor");
}

void GpuProblemBuilder::check(const gpu::GpuImage& image, int channels, const char* what) const
{
    if (width_ == 0) throw InvalidArgument("render: the problem builder has no layers uploaded");
    if (image.width() != width_ || image.height() != height_ || image.channels() != channels)
        throw InvalidArgument(std::string("render: the ") + what + " image must have " + std::to_string(channels) +
                              " channels and the frame's size");
}

void GpuProblemBuilder::clear_regions(gpu::Recorder& rec)
{
    rec.fill(dirichlet_, 0);
    rec.fill(first_, 0xffffffffu);
}

void GpuProblemBuilder::normal_problem(gpu::Recorder& rec, const gpu::Buffer& labels, const gpu::Buffer& flags,
                                       const gpu::Buffer& kinds, const gpu::GpuImage& weights,
                                       const gpu::GpuImage& values)
{
    check(weights, 2, "normal weights");
    check(values, 2, "normal values");
    clear_regions(rec);
    rec.fill(rim_, 0);
    const auto [push, groups] = word_grid(width_, height_, 0, 0.0f);
    rec.dispatch(normal_problem_k,
                 {Binding::buffer(labels, Access::read), Binding::buffer(flags, Access::read),
                  Binding::buffer(region_, Access::read), Binding::buffer(keys_, Access::read),
                  Binding::buffer(kinds, Access::write), Binding::buffer(weights.buffer(), Access::write),
                  Binding::buffer(values.buffer(), Access::write), Binding::buffer(dirichlet_, Access::read_write),
                  Binding::buffer(first_, Access::read_write), Binding::buffer(rim_, Access::read_write)},
                 push, groups, "normal_problem");
    anchor(rec, 2, 0.0f, kinds, radius_);
    RimPush rim{width_, height_, kRimRadius, 0, {}};
    for (int d = -kRimRadius; d <= kRimRadius; ++d)
        rim.gauss[d + kRimRadius] = std::exp(-0.5f * static_cast<float>(d * d) / (kRimSigma * kRimSigma));
    rec.dispatch_indirect(normal_rim,
                          {Binding::buffer(keys_, Access::read), Binding::buffer(rim_, Access::read),
                           Binding::buffer(values.buffer(), Access::read_write)},
                          rim, args_, 0, "normal_rim");
}

void GpuProblemBuilder::rounding_problem(gpu::Recorder& rec, const gpu::Buffer& labels, const gpu::Buffer& flags,
                                         float strength, const gpu::Buffer& kinds, const gpu::GpuImage& values,
                                         const gpu::GpuImage& scale)
{
    check(values, 2, "rounding values");
    check(scale, 1, "rounding scale");
    clear_regions(rec);
    const auto [push, groups] = word_grid(width_, height_, 0, strength);
    rec.dispatch(rounding_problem_k,
                 {Binding::buffer(labels, Access::read), Binding::buffer(flags, Access::read),
                  Binding::buffer(region_, Access::read), Binding::buffer(kinds, Access::write),
                  Binding::buffer(values.buffer(), Access::write), Binding::buffer(features_, Access::write),
                  Binding::buffer(dirichlet_, Access::read_write), Binding::buffer(first_, Access::read_write)},
                 push, groups, "rounding_problem");
    // region_inradius(): the largest distance to a boundary per region, from 1; with one region there
    // is no boundary and every region's radius is half the frame's smaller side.
    if (regions_ > 1) {
        const float one = 1.0f;
        std::uint32_t bits = 0;
        std::memcpy(&bits, &one, sizeof bits);
        rec.fill(radius_, bits);
        ops::distance_transform_gpu(rec, features_, *distance_);
        rec.dispatch(region_inradius.variant(width_),
                     {Binding::buffer(region_, Access::read), Binding::buffer(distance_->buffer(), Access::read),
                      Binding::buffer(radius_, Access::read_write)},
                     push,
                     region_inradius.groups(static_cast<std::uint64_t>(width_) * static_cast<std::uint64_t>(height_)),
                     "region_inradius");
    } else {
        const float half = 0.5f * static_cast<float>(std::min(width_, height_));
        std::uint32_t bits = 0;
        std::memcpy(&bits, &half, sizeof bits);
        rec.fill(radius_, bits);
    }
    anchor(rec, 1, strength, kinds, scale.buffer());
}

void GpuProblemBuilder::rounding_scale(gpu::Recorder& rec, float strength, const gpu::Buffer& kinds,
                                       const gpu::GpuImage& scale)
{
    check(scale, 1, "rounding scale");
    anchor(rec, 3, strength, kinds, scale.buffer());
}

std::array<int, 4> label_box(const ImageI32& labels, const std::vector<Label>& scene_labels, bool textured)
{
    const int w = labels.width(), h = labels.height();
    std::vector<char> in(scene_labels.size());
    for (std::size_t l = 0; l < scene_labels.size(); ++l)
        in[l] = textured ? scene_labels[l].kind == LabelKind::texture : scene_labels[l].kind != LabelKind::transparent;
    int x0 = w, y0 = h, x1 = -1, y1 = -1;
    for (int y = 0; y < h; ++y) {
        const std::int32_t* row = labels.data().data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
        int first = -1, last = -1;
        for (int x = 0; x < w; ++x)
            if (in[static_cast<std::size_t>(row[x])]) {
                if (first < 0) first = x;
                last = x;
            }
        if (first < 0) continue;
        x0 = std::min(x0, first), x1 = std::max(x1, last), y0 = std::min(y0, y), y1 = y;
    }
    if (x1 < 0) return {0, 0, 0, 0};
    return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace celkit::render
