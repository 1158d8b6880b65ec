// Lumo normals and texture rounding (render/normals.hpp, render/rounding.hpp) against analytic shapes:
// a disc in front of the paper gets the hemisphere (n = ((x, y) / R, sqrt(1 - r^2 / R^2))), a disc
// partly covered by a nearer rectangle keeps smooth normals under the occluder's border (no false
// rim), and rounding pulls coordinates toward the centre and compresses them at the rim, leaving the
// identity at strength 0. Each on the CPU (direct solve) and the GPU (multigrid), and CPU vs GPU; the
// GPU surface passes between the solves (render/surface_gpu.hpp) against their CPU references.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "celkit/gpu/recorder.hpp"
#include "celkit/ops/texture_sample.hpp"
#include "celkit/render/normals.hpp"
#include "celkit/render/problems_gpu.hpp"
#include "celkit/render/rounding.hpp"
#include "celkit/render/surface_gpu.hpp"
#include "gpu_test.hpp"

namespace celkit::test {
namespace {

std::vector<Label> disc_labels()
{
    Label paper{"paper"}, disc{"disc"}, box{"box"};
    disc.kind = LabelKind::texture;
    box.kind = LabelKind::color;
    return {paper, disc, box};
}

// Paper with a disc of radius r at (cx, cy); optionally a rectangle x >= box_x (label 2) in front.
ImageI32 disc_image(int w, int h, float cx, float cy, float r, int box_x = -1)
{
    ImageI32 labels(w, h, 1, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (std::hypot(x + 0.5f - cx, y + 0.5f - cy) < r) labels.at(x, y) = 1;
            if (box_x >= 0 && x >= box_x && y > 10 && y < h - 10) labels.at(x, y) = 2;
        }
    return labels;
}

struct Surface {
    render::DepthLayers layers;
    ImageF normals;
    ops::LaplaceReport report;
};

Surface solve_normals(const ImageI32& labels, const std::vector<DepthConstraint>& depth, const ops::Exec& exec)
{
    Surface s;
    s.layers = render::resolve_depth(labels, disc_labels(), depth);
    const ops::LaplaceProblem p = render::normal_problem(s.layers, disc_labels());
    ops::LaplaceParams params;
    params.tolerance = 1e-6;
    const ops::LaplaceResult r = ops::solve_laplace(p, params, exec);
    s.report = r.report;
    s.normals = render::complete_normals(r.solution, render::shaded_mask(s.layers, disc_labels()));
    return s;
}

class RenderSurface : public GpuTest {
protected:
    ops::Exec gpu() { return ops::Exec::gpu(context()); }
};

// Max-norm errors (on 35-px discs). The Dirichlet ring lies on the disc's outermost pixels, about half a pixel inside
// the radius.
void expect_hemisphere(const ImageF& n, float cx, float cy, float r)
{
    const float re = r - 0.5f;
    double err = 0.0, inner_err = 0.0, unit = 0.0;
    int count = 0;
    for (int y = 0; y < n.height(); ++y)
        for (int x = 0; x < n.width(); ++x) {
            const float dx = x + 0.5f - cx, dy = y + 0.5f - cy;
            if (std::hypot(dx, dy) >= r - 1.0f) continue;
            const double e = std::max(std::abs(n.at(x, y, 0) - dx / re), std::abs(n.at(x, y, 1) - dy / re));
            err = std::max(err, e);
            if (std::hypot(dx, dy) < r - 3.0f) inner_err = std::max(inner_err, e);
            unit = std::max(unit, std::abs(std::hypot(n.at(x, y, 0), n.at(x, y, 1), n.at(x, y, 2)) - 1.0));
            ++count;
        }
    ASSERT_GT(count, 100);
    // Next to the rim the pixel staircase tilts the rim normals by a few degrees.
    EXPECT_LT(err, 0.08) << "max |n_xy - (x, y) / R| inside the disc";
    EXPECT_LT(inner_err, 0.04) << "max |n_xy - (x, y) / R| 3 px inside the rim";
    EXPECT_LT(unit, 1e-5) << "| |n| - 1 |";
    EXPECT_GT(n.at(int(cx), int(cy), 2), 0.99f);  // facing the viewer at the centre
}

TEST_F(RenderSurface, DiscInFrontOfPaperIsAHemisphere)
{
    const int w = 101, h = 87;
    const ImageI32 labels = disc_image(w, h, 50.3f, 43.1f, 35.0f);
    const Surface cpu = solve_normals(labels, {}, ops::Exec::cpu());
    const Surface gpu_s = solve_normals(labels, {}, gpu());
    expect_hemisphere(cpu.normals, 50.3f, 43.1f, 35.0f);
    expect_hemisphere(gpu_s.normals, 50.3f, 43.1f, 35.0f);
    EXPECT_TRUE(gpu_s.report.converged);
    float diff = 0.0f;
    for (std::size_t i = 0; i < cpu.normals.data().size(); ++i)
        diff = std::max(diff, std::abs(cpu.normals.data()[i] - gpu_s.normals.data()[i]));
    EXPECT_LT(diff, 2e-3f) << "CPU vs GPU normals, max abs";
    // Outside the disc: zero (paper is not shaded).
    EXPECT_EQ(cpu.normals.at(2, 2, 2), 0.0f);
}

TEST_F(RenderSurface, OccludedBorderIsNeumannWithoutARim)
{
    const int w = 121, h = 97;
    const float cx = 50.0f, cy = 48.5f, r = 38.0f;
    const int box_x = 65;
    const ImageI32 labels = disc_image(w, h, cx, cy, r, box_x);
    DepthConstraint front;
    front.front = {100, 48};
    front.back = {30, 48};
    for (const ops::Exec& exec : {ops::Exec::cpu(), gpu()}) {
        const Surface s = solve_normals(labels, {front}, exec);
        // Disc pixels just left of the box, well inside the disc: nz stays high, and the normals vary
        // smoothly into the border (no rim where the box covers the disc).
        for (int y = 35; y <= 62; ++y) {
            const int x = box_x - 1;
            ASSERT_EQ(labels.at(x, y), 1);
            EXPECT_GT(s.normals.at(x, y, 2), 0.6f) << "y " << y;
            EXPECT_LT(std::abs(s.normals.at(x, y, 0) - s.normals.at(x - 1, y, 0)), 0.05f) << "y " << y;
        }
        // The box itself is nearer than the disc: it has a rim at its left edge, pointing left.
        EXPECT_LT(s.normals.at(box_x, 48, 0), -0.9f);
    }
}

TEST_F(RenderSurface, RoundingCompressesTowardTheSilhouette)
{
    const int w = 91, h = 91;
    const float c = 45.5f, r = 40.0f;
    const ImageI32 labels = disc_image(w, h, c, c, r);
    EXPECT_EQ(render::rounding_problem(solve_normals(labels, {}, ops::Exec::cpu()).layers, disc_labels(),
                                       solve_normals(labels, {}, ops::Exec::cpu()).normals, 0.0f)
                  .width(),
              0);  // strength 0: no solve, the identity
    for (const ops::Exec& exec : {ops::Exec::cpu(), gpu()}) {
        const Surface s = solve_normals(labels, {}, exec);
        const ops::LaplaceProblem p = render::rounding_problem(s.layers, disc_labels(), s.normals, 1.0f);
        ops::LaplaceParams params;
        params.tolerance = 1e-6;
        const ImageF uv = ops::solve_laplace(p, params, exec).solution;
        const int y = 45;
        for (int x = 10; x < 81; ++x) {
            const float off = x + 0.5f - c;
            EXPECT_LE(std::abs(uv.at(x, y, 0) - c), std::abs(off) + 1e-3f) << x;  // pulled toward the centre
            EXPECT_NEAR(uv.at(x, y, 1), y + 0.5f, 0.05f) << x;                    // symmetric: v unchanged
        }
        const float centre_step = uv.at(46, y, 0) - uv.at(45, y, 0);
        const float rim_step = uv.at(83, y, 0) - uv.at(82, y, 0);
        EXPECT_LT(centre_step, 0.9f);  // magnified in the middle ...
        EXPECT_GT(rim_step, 1.5f);     // ... compressed at the rim
    }
}

// The three surface kernels against their CPU references, on the same inputs: normals from a random
// (nx, ny) (some outside the unit disc), the rounding weights from those normals, and the uv pass from
// random rounded positions and carried coordinates, with and without each. Tolerance 1e-5 (fp32
// rounding of sqrt and the bilinear sums). Three sizes, none a multiple of a workgroup's 256 pixels:
// 93 x 71 (the general variant, gpu/planar4.hpp: planes after the first start inside a vec4, the last
// quad is partial), 92 x 71 (the aligned variant: rows and planes in whole vec4s, as 720 x 576) and
// 94 x 70 (the general variant with every plane in whole vec4s, the rows not).
TEST_F(RenderSurface, SurfacePassesMatchTheirCpuReferences)
{
    for (const auto [w, h] : {std::pair{93, 71}, std::pair{92, 71}, std::pair{94, 70}}) {
        SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
        const ImageI32 labels = disc_image(w, h, 40.0f, 35.0f, 30.0f, 60);
        const std::vector<Label> scene_labels = disc_labels();
        const render::DepthLayers layers = render::resolve_depth(labels, scene_labels, {});
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> unit(-0.8f, 0.8f), jitter(-3.0f, 3.0f);
        ImageF nxy(w, h, 2);
        for (float& v : nxy.data()) v = unit(rng);
        ImageF rounded = ops::identity_coords(w, h), coords = ops::identity_coords(w, h);
        for (float& v : rounded.data()) v += jitter(rng);
        for (float& v : coords.data()) v = 0.5f * v + jitter(rng);
        const render::RoundingDomain domain = render::rounding_domain(layers, scene_labels, 0.7f);
        ASSERT_GT(domain.problem.width(), 0);

        const ImageF normals = render::complete_normals(nxy, render::shaded_mask(layers, scene_labels));
        const ImageF weights = render::rounding_weights(domain, normals);
        gpu::Context& ctx = context();
        gpu::GpuImage g_nxy(ctx, w, h, 2), g_normals(ctx, w, h, 3), g_scale(ctx, w, h, 1), g_weights(ctx, w, h, 2);
        gpu::GpuImage g_rounded(ctx, w, h, 2), g_coords(ctx, w, h, 2), g_uv(ctx, w, h, 2);
        gpu::Recorder rec(ctx);
        gpu::Buffer label_bits(ctx, gpu::planar4_bytes(labels.plane_size()),
                               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                               gpu::MemoryUsage::device_local);
        rec.upload(label_bits, std::as_bytes(labels.data()));
        const gpu::Buffer& flags = rec.constants(render::surface_flags(scene_labels));
        gpu::upload(rec, g_nxy, nxy);
        gpu::upload(rec, g_scale, domain.scale);
        gpu::upload(rec, g_rounded, rounded);
        gpu::upload(rec, g_coords, coords);
        render::complete_normals_gpu(rec, label_bits, flags, g_nxy, g_normals);
        render::rounding_weights_gpu(rec, label_bits, flags, g_scale, g_normals, g_weights);
        ImageF got_normals, got_weights, got_uv[4];
        gpu::download(rec, g_normals, got_normals);
        gpu::download(rec, g_weights, got_weights);
        rec.submit();
        // The uv pass in its four modes, each in its own recording (one output image).
        for (int mode = 0; mode < 4; ++mode) {
            gpu::Recorder r(ctx);
            const gpu::Buffer& f = r.constants(render::surface_flags(scene_labels));
            render::compose_coords_gpu(r, label_bits, f, mode & 1 ? &g_rounded : nullptr,
                                       mode & 2 ? &g_coords : nullptr, g_uv);
            gpu::download(r, g_uv, got_uv[mode]);
            r.submit();
        }
        auto max_diff = [](const ImageF& a, const ImageF& b) {
            double m = 0.0;
            for (std::size_t i = 0; i < a.data().size(); ++i)
                m = std::max(m, double(std::abs(a.data()[i] - b.data()[i])));
            return m;
        };
        EXPECT_LE(max_diff(got_normals, normals), 1e-5);
        EXPECT_LE(max_diff(got_weights, weights), 1e-5);
        // CPU references of the four modes: the identity stands for a missing input.
        const ImageF id = ops::identity_coords(w, h);
        auto cpu_uv = [&](const ImageF& r, const ImageF* c) {
            if (c) return render::compose_coords(r, *c, labels, scene_labels);
            ImageF out = id;  // no carried coordinates: r in texture labels, the identity elsewhere
            for (std::size_t i = 0; i < labels.plane_size(); ++i)
                if (scene_labels[static_cast<std::size_t>(labels.data()[i])].kind == LabelKind::texture)
                    for (int ch = 0; ch < 2; ++ch) out.plane(ch)[i] = r.plane(ch)[i];
            return out;
        };
        EXPECT_LE(max_diff(got_uv[0], cpu_uv(id, nullptr)), 1e-5);
        EXPECT_LE(max_diff(got_uv[1], cpu_uv(rounded, nullptr)), 1e-5);
        EXPECT_LE(max_diff(got_uv[2], cpu_uv(id, &coords)), 1e-5);
        EXPECT_LE(max_diff(got_uv[3], cpu_uv(rounded, &coords)), 1e-5);
    }
}

// On the rim (|n|^2 within 1e-6 of 1: the silhouettes' Dirichlet values, or solver rounding just past
// them) a normal lies in the image plane, nz = 0 exactly, on both backends: sqrt(1 - |n|^2) would turn
// the last bit of (nx, ny) into up to 3e-4 of nz. A normal just inside keeps its nz.
TEST_F(RenderSurface, RimNormalsLieInTheImagePlane)
{
    const float below = std::nextafter(1.0f, 0.0f), above = std::nextafter(1.0f, 2.0f);
    const std::vector<std::array<float, 2>> v{{1.0f, 0.0f},   {below, 0.0f}, {above, 0.0f},  {0.6f, 0.8f},
                                              {0.0f, -above}, {0.5f, 0.5f},  {0.9995f, 0.0f}};
    const int w = static_cast<int>(v.size()), h = 1;
    ImageF nxy(w, h, 2);
    for (int x = 0; x < w; ++x) nxy.at(x, 0, 0) = v[x][0], nxy.at(x, 0, 1) = v[x][1];
    const ImageF cpu = render::complete_normals(nxy, ImageU8(w, h, 1, 1));
    for (int x = 0; x < 5; ++x) {
        EXPECT_EQ(cpu.at(x, 0, 2), 0.0f) << x;
        EXPECT_NEAR(std::hypot(cpu.at(x, 0, 0), cpu.at(x, 0, 1)), 1.0f, 1e-7f) << x;
    }
    EXPECT_NEAR(cpu.at(5, 0, 2), std::sqrt(0.5f), 1e-7f);
    EXPECT_NEAR(cpu.at(6, 0, 2), std::sqrt(1.0f - 0.9995f * 0.9995f), 1e-6f);  // 0.0316: not the rim

    gpu::Context& ctx = context();
    const std::vector<Label> scene_labels = disc_labels();  // label 1 is shaded
    const ImageI32 labels(w, h, 1, 1);
    gpu::Buffer label_bits(ctx, gpu::planar4_bytes(labels.plane_size()),
                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                           gpu::MemoryUsage::device_local);
    gpu::GpuImage g_nxy(ctx, w, h, 2), g_normals(ctx, w, h, 3);
    gpu::Recorder rec(ctx);
    rec.upload(label_bits, std::as_bytes(labels.data()));
    gpu::upload(rec, g_nxy, nxy);
    render::complete_normals_gpu(rec, label_bits, rec.constants(render::surface_flags(scene_labels)), g_nxy, g_normals);
    ImageF got;
    gpu::download(rec, g_normals, got);
    rec.submit();
    for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(got.at(x, 0, c), cpu.at(x, 0, c), 1e-6f) << x << " " << c;
}

// The device-built problems (render/problems_gpu.hpp) against normal_problem() and rounding_domain()
// followed by apply_gauge(), on a 93 x 71 frame (its 6603 pixels end in a partial word of kinds):
// a shaded wall behind everything (no silhouette of its own: the gauge anchors its first pixel), a
// textured disc in front of it, a box in the wall's plane, one-pixel specks (regions of their own),
// paper at the bottom and a disc-coloured region cut off by the box (two regions of one label).
// Kinds and weights must be equal, values within 1e-5 (float sums of the Gaussian window), the
// rounding scale within 1e-5 relative (the exact distance transform on both sides).
TEST_F(RenderSurface, DeviceBuiltProblemsMatchTheCpuBuilders)
{
    const int w = 93, h = 71;
    Label paper{"paper"}, wall{"wall"}, disc{"disc"}, box{"box"};
    wall.kind = LabelKind::color;
    disc.kind = LabelKind::texture;
    box.kind = LabelKind::color;
    const std::vector<Label> scene_labels{paper, wall, disc, box};
    ImageI32 labels(w, h, 1, 1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (std::hypot(x + 0.5f - 40.0f, y + 0.5f - 33.0f) < 22.0f) labels.at(x, y) = 2;
            if (x >= 70 && y > 8 && y < 50) labels.at(x, y) = 3;
            if (x >= 80 && y > 20 && y < 30) labels.at(x, y) = 2;  // inside the box: another disc region
            if (y >= 64) labels.at(x, y) = 0;
        }
    for (const auto& [x, y] : std::vector<std::pair<int, int>>{{5, 5}, {12, 58}, {88, 3}}) labels.at(x, y) = 3;
    std::vector<DepthConstraint> depth(1);
    depth[0].front = {40.0f, 33.0f};
    depth[0].back = {2.0f, 2.0f};
    const render::DepthLayers layers = render::resolve_depth(labels, scene_labels, depth);
    ASSERT_GE(layers.label.size(), 7u);

    const ops::GaugedProblem normal = ops::apply_gauge(render::normal_problem(layers, scene_labels), nullptr);
    const float strength = 0.6f;
    const render::RoundingDomain domain = render::rounding_domain(layers, scene_labels, strength);
    ASSERT_GT(domain.problem.width(), 0);
    const ImageF flat = ops::identity_coords(w, h);
    const ops::GaugedProblem rounding = ops::apply_gauge(domain.problem, &flat);
    ASSERT_GE(normal.gauge_components, 1);  // the wall

    gpu::Context& ctx = context();
    const auto usage =
        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    gpu::Buffer label_bits(ctx, gpu::planar4_bytes(labels.plane_size()), usage, gpu::MemoryUsage::device_local);
    gpu::Buffer normal_kinds(ctx, (labels.plane_size() + 3) / 4 * 4, usage, gpu::MemoryUsage::device_local);
    gpu::Buffer rounding_kinds(ctx, (labels.plane_size() + 3) / 4 * 4, usage, gpu::MemoryUsage::device_local);
    gpu::GpuImage g_weights(ctx, w, h, 2), g_values(ctx, w, h, 2), g_rvalues(ctx, w, h, 2), g_scale(ctx, w, h, 1);
    render::GpuProblemBuilder builder(ctx);
    gpu::Recorder rec(ctx);
    rec.upload(label_bits, std::as_bytes(labels.data()));
    const gpu::Buffer& flags = rec.constants(render::surface_flags(scene_labels));
    builder.upload(rec, layers);
    builder.normal_problem(rec, label_bits, flags, normal_kinds, g_weights, g_values);
    builder.rounding_problem(rec, label_bits, flags, strength, rounding_kinds, g_rvalues, g_scale);
    std::vector<std::uint8_t> got_kinds((labels.plane_size() + 3) / 4 * 4), got_rkinds(got_kinds.size());
    rec.download(normal_kinds, std::as_writable_bytes(std::span<std::uint8_t>(got_kinds)));
    rec.download(rounding_kinds, std::as_writable_bytes(std::span<std::uint8_t>(got_rkinds)));
    ImageF got_weights, got_values, got_rvalues, got_scale;
    gpu::download(rec, g_weights, got_weights);
    gpu::download(rec, g_values, got_values);
    gpu::download(rec, g_rvalues, got_rvalues);
    gpu::download(rec, g_scale, got_scale);
    rec.submit();

    int normal_mismatch = 0, rounding_mismatch = 0, anchors = 0;
    double value_err = 0.0, weight_err = 0.0, rvalue_err = 0.0, scale_err = 0.0;
    const auto dirichlet = static_cast<std::uint8_t>(ops::PixelKind::dirichlet);
    for (std::size_t i = 0; i < labels.plane_size(); ++i) {
        normal_mismatch += got_kinds[i] != normal.problem.kind.data()[i];
        rounding_mismatch += got_rkinds[i] != rounding.problem.kind.data()[i];
        anchors += normal.problem.kind.data()[i] == dirichlet &&
                   render::normal_problem(layers, scene_labels).kind.data()[i] != dirichlet;
        for (int c = 0; c < 2; ++c) {
            weight_err =
                std::max(weight_err, double(std::abs(got_weights.plane(c)[i] - normal.problem.weights.plane(c)[i])));
            if (normal.problem.kind.data()[i] == dirichlet)
                value_err =
                    std::max(value_err, double(std::abs(got_values.plane(c)[i] - normal.problem.values.plane(c)[i])));
            if (rounding.problem.kind.data()[i] == dirichlet)
                rvalue_err = std::max(rvalue_err,
                                      double(std::abs(got_rvalues.plane(c)[i] - rounding.problem.values.plane(c)[i])));
        }
        const float want = domain.scale.data()[i];
        scale_err = std::max(scale_err, double(std::abs(got_scale.data()[i] - want)) / std::max(1.0f, want));
    }
    EXPECT_EQ(normal_mismatch, 0);
    EXPECT_EQ(rounding_mismatch, 0);
    EXPECT_EQ(anchors, normal.gauge_components);
    EXPECT_EQ(weight_err, 0.0);
    EXPECT_LE(value_err, 1e-5);
    EXPECT_EQ(rvalue_err, 0.0);
    EXPECT_LE(scale_err, 1e-5);
}

}  // namespace
}  // namespace celkit::test
