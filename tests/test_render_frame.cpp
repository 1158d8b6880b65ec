// The frame renderer (render/frame.hpp) end to end: ambient occlusion behind an occluder's edge, the
// whole pipeline on the CPU vs the GPU per pass (a synthetic scene of odd size and the bundled sample),
// reuse and warm starts on re-rendering, and refused inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "celkit/core/color_space.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/paint/lazybrush.hpp"
#include "celkit/render/frame.hpp"
#include "celkit/gpu/recorder.hpp"
#include "gpu_test.hpp"

namespace celkit::test {
namespace {

class RenderFrame : public GpuTest {
protected:
    ops::Exec gpu() { return ops::Exec::gpu(context()); }
};

// A 4x4 two-colour checker texture (enough structure to see the sampling).
ops::MipChain checker()
{
    ImageF t(4, 4, 3);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
            for (int c = 0; c < 3; ++c) t.at(x, y, c) = (x / 2 + y / 2) % 2 ? 0.9f : 0.3f + 0.1f * c;
    return ops::build_mip_chain(t);
}

struct Synthetic {
    std::vector<Label> labels;
    ImageF lineart;
    ImageI32 label_image;
    std::vector<DepthConstraint> depth;
};

// 97x83: paper, a textured body rectangle, a coloured disc overlapping it (in front), lines drawn
// around both.
Synthetic synthetic()
{
    Synthetic s;
    Label paper{"paper"}, body{"body"}, disc{"disc"};
    body.kind = LabelKind::texture;
    body.scale = 2.0f;
    body.rotation = 30.0f;
    disc.kind = LabelKind::color;
    disc.color = {0.9f, 0.5f, 0.2f};
    s.labels = {paper, body, disc};
    const int w = 97, h = 83;
    s.lineart = ImageF(w, h, 1, 1.0f);
    s.label_image = ImageI32(w, h, 1, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float px = x + 0.5f, py = y + 0.5f;
            const bool in_body = px > 10 && px < 70 && py > 12 && py < 72;
            const float dd = std::hypot(px - 68, py - 40);
            if (in_body) s.label_image.at(x, y) = 1;
            if (dd < 20) s.label_image.at(x, y) = 2;
            const bool body_edge = in_body && (px < 12 || px > 68 || py < 14 || py > 70) && dd > 20;
            if (body_edge || std::abs(dd - 20) < 1.0f) s.lineart.at(x, y) = 0.15f;
        }
    DepthConstraint c;
    c.front = {70, 40};
    c.back = {30, 40};
    s.depth = {c};
    return s;
}

render::SceneAssets assets_for(const std::vector<Label>& labels)
{
    render::SceneAssets a;
    a.textures.resize(labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i)
        if (labels[i].kind == LabelKind::texture) a.textures[i] = checker();
    return a;
}

float max_abs_diff(const ImageF& a, const ImageF& b)
{
    EXPECT_EQ(a.data().size(), b.data().size());
    float d = 0.0f;
    for (std::size_t i = 0; i < a.data().size() && i < b.data().size(); ++i) d = std::max(d, std::abs(a.data()[i] - b.data()[i]));
    return d;
}

double mean_abs_diff(const ImageF& a, const ImageF& b)
{
    double d = 0.0;
    for (std::size_t i = 0; i < a.data().size(); ++i) d += std::abs(a.data()[i] - b.data()[i]);
    return d / static_cast<double>(a.data().size());
}

render::RenderSettings settings()
{
    render::RenderSettings s;
    s.rounding.strength = 0.8f;
    s.occlusion = {8.0f, 0.6f};
    return s;
}

TEST_F(RenderFrame, OcclusionDarkensBehindAnOccludersEdge)
{
    const Synthetic s = synthetic();
    for (const ops::Exec& exec : {ops::Exec::cpu(), gpu()}) {
        render::FrameRenderer r(s.labels, assets_for(s.labels), exec);
        const render::FramePasses p = r.render(1, s.lineart, s.label_image, s.depth, settings());
        // Body pixels just left of the disc (which is in front): darkened by about strength / 2.
        EXPECT_LT(p.ao.at(46, 40), 1.0f - 0.3f * 0.6f);
        EXPECT_GT(p.ao.at(46, 40), 1.0f - 0.6f - 1e-6f);
        // Far from any nearer region, on the disc itself (nearer) and on paper: unoccluded.
        EXPECT_FLOAT_EQ(p.ao.at(20, 40), 1.0f);
        EXPECT_FLOAT_EQ(p.ao.at(68, 40), 1.0f);
        EXPECT_FLOAT_EQ(p.ao.at(2, 2), 1.0f);
        for (float v : p.ao.data()) ASSERT_TRUE(v >= 0.0f && v <= 1.0f);
        // Depth: paper 0, body 1, disc 2.
        EXPECT_EQ(p.depth.at(2, 2), 0.0f);
        EXPECT_EQ(p.depth.at(20, 40), 1.0f);
        EXPECT_EQ(p.depth.at(68, 40), 2.0f);
    }
}

// Tolerances (max abs unless stated; measured in brackets on lavapipe): normals 1e-4 [1.2e-5] and uv
// 0.01 px [2.3e-3] (solves to 1e-6 relative residual), depth exact, AO 1e-5 [0], shading 1e-4 [6.8e-6];
// the frame and base colours mean 1/255 [1.6e-4] and max 0.02 [4.5e-3] (bilinear weights of the
// 8-bit texels at slightly different coordinates).
void expect_passes_match(const render::FramePasses& c, const render::FramePasses& g)
{
    std::printf("CPU vs GPU max abs: normals %.2e uv %.2e ao %.2e shading %.2e color %.2e (mean %.2e) base mean %.2e\n",
                max_abs_diff(c.normals, g.normals), max_abs_diff(c.uv, g.uv), max_abs_diff(c.ao, g.ao),
                max_abs_diff(c.shading, g.shading), max_abs_diff(c.color, g.color), mean_abs_diff(c.color, g.color),
                mean_abs_diff(c.base, g.base));
    EXPECT_EQ(max_abs_diff(c.depth, g.depth), 0.0f);
    EXPECT_LT(max_abs_diff(c.normals, g.normals), 1e-4f);
    EXPECT_LT(max_abs_diff(c.uv, g.uv), 0.01f);
    EXPECT_LT(max_abs_diff(c.ao, g.ao), 1e-5f);
    EXPECT_LT(max_abs_diff(c.shading, g.shading), 1e-4f);
    EXPECT_LT(mean_abs_diff(c.color, g.color), 1.0 / 255);
    EXPECT_LT(max_abs_diff(c.color, g.color), 0.02f);
    EXPECT_LT(mean_abs_diff(c.base, g.base), 1.0 / 255);
}

TEST_F(RenderFrame, CpuAndGpuAgreePerPass)
{
    const Synthetic s = synthetic();
    render::RenderSettings st = settings();
    st.tolerance = 1e-6;
    render::FrameRenderer cpu(s.labels, assets_for(s.labels), ops::Exec::cpu());
    render::FrameRenderer gpu_r(s.labels, assets_for(s.labels), gpu());
    const render::FramePasses c = cpu.render(1, s.lineart, s.label_image, s.depth, st);
    const render::FramePasses g = gpu_r.render(1, s.lineart, s.label_image, s.depth, st);
    expect_passes_match(c, g);
    // Textured body pixels are not flat: rounding moved their coordinates.
    EXPECT_GT(std::abs(c.uv.at(15, 40, 0) - 15.5f), 0.05f);
    // Carried coordinates (a later frame of an animation): a smooth warp of the identity.
    ImageF coords(s.label_image.width(), s.label_image.height(), 2);
    for (int y = 0; y < coords.height(); ++y)
        for (int x = 0; x < coords.width(); ++x) {
            coords.at(x, y, 0) = 0.9f * x + 3.0f + 2.0f * std::sin(0.05f * y);
            coords.at(x, y, 1) = 1.1f * y - 2.0f + 0.02f * x;
        }
    const render::FramePasses cc = cpu.render(2, s.lineart, s.label_image, s.depth, st, nullptr, {}, &coords);
    const render::FramePasses gc = gpu_r.render(2, s.lineart, s.label_image, s.depth, st, nullptr, {}, &coords);
    expect_passes_match(cc, gc);
    EXPECT_GT(max_abs_diff(cc.uv, c.uv), 1.0f);  // the carried coordinates did change the uv pass
}

TEST_F(RenderFrame, BundledSampleCpuAndGpuAgree)
{
    const Scene scene = load_scene(std::filesystem::path(CELKIT_ASSETS_DIR) / "samples/character/scene.json");
    const ImageF grey = io::to_luminance(io::read_image(scene.frames.front()).pixels);
    const ImageI32 labels = paint::lazybrush(grey, scene.scribbles, static_cast<int>(scene.labels.size()), {}, ops::Exec::cpu());
    render::RenderSettings st = render::RenderSettings::of(scene);
    st.tolerance = 1e-6;
    render::FrameRenderer cpu(scene.labels, render::load_scene_assets(scene), ops::Exec::cpu());
    render::FrameRenderer gpu_r(scene.labels, render::load_scene_assets(scene), gpu());
    const render::FramePasses c = cpu.render(1, grey, labels, scene.depth, st);
    const render::FramePasses g = gpu_r.render(1, grey, labels, scene.depth, st);
    expect_passes_match(c, g);
}

// Without read-back (the viewer) nothing per pixel comes back, and the resident passes hold the frame a
// read-back render returns; on the CPU backend there are no resident passes.
TEST_F(RenderFrame, WithoutReadBackTheFrameStaysOnTheGpu)
{
    const Synthetic s = synthetic();
    const render::RenderSettings st = settings();
    render::FrameRenderer resident(s.labels, assets_for(s.labels), gpu());
    resident.set_read_back(false);
    EXPECT_EQ(resident.gpu_passes().color, nullptr);
    const render::FramePasses p = resident.render(1, s.lineart, s.label_image, s.depth, st);
    EXPECT_TRUE(p.color.empty());
    EXPECT_TRUE(p.normals.empty());
    const render::GpuFramePasses g = resident.gpu_passes();
    ASSERT_NE(g.color, nullptr);
    ImageF color, normals;
    gpu::Recorder rec(context());
    gpu::download(rec, *g.color, color);
    gpu::download(rec, *g.normals, normals);
    rec.submit();
    render::FrameRenderer reading(s.labels, assets_for(s.labels), gpu());
    const render::FramePasses q = reading.render(1, s.lineart, s.label_image, s.depth, st);
    EXPECT_EQ(max_abs_diff(color, q.color), 0.0f);
    EXPECT_EQ(max_abs_diff(normals, q.normals), 0.0f);
    // Asking for the passes again on the resident frame reads them back.
    resident.set_read_back(true);
    EXPECT_EQ(max_abs_diff(resident.render(1, s.lineart, s.label_image, s.depth, st).color, q.color), 0.0f);
    render::FrameRenderer cpu(s.labels, assets_for(s.labels), ops::Exec::cpu());
    (void)cpu.render(1, s.lineart, s.label_image, s.depth, st);
    EXPECT_EQ(cpu.gpu_passes().color, nullptr);
}

// The viewer's layer toggles, each off on its own and then all on again, on both backends and in one
// renderer (so the GPU's resident passes are reused and must not keep a toggled state): shading off
// gives shade 1, lines off the frame without the line art, occlusion off AO 1, texture off the body
// flat in its texture's mean colour, colour off the disc white, rounding off the flat coordinates; all
// on again the first frame exactly.
TEST_F(RenderFrame, LayersToggleOffAndBackOn)
{
    const Synthetic s = synthetic();
    for (const ops::Exec& exec : {ops::Exec::cpu(), gpu()}) {
        SCOPED_TRACE(ops::backend_name(exec.backend));
        render::FrameRenderer r(s.labels, assets_for(s.labels), exec);
        render::RenderSettings st = settings();
        const render::FramePasses all = r.render(1, s.lineart, s.label_image, s.depth, st);
        auto with = [&](auto change) {
            render::RenderSettings t = st;
            change(t.layers);
            return r.render(1, s.lineart, s.label_image, s.depth, t);
        };
        const render::FramePasses no_shading = with([](render::Layers& l) { l.shading = false; });
        for (float v : no_shading.shading.data()) ASSERT_EQ(v, 1.0f);
        const render::FramePasses no_lines = with([](render::Layers& l) { l.lines = false; });
        EXPECT_NEAR(no_lines.color.at(11, 40, 0), no_lines.base.at(11, 40, 0) * no_lines.shading.at(11, 40, 0) * no_lines.ao.at(11, 40), 1e-6f);
        EXPECT_GT(no_lines.color.at(11, 40, 0), all.color.at(11, 40, 0) + 0.1f);  // on the body's edge line
        const render::FramePasses no_ao = with([](render::Layers& l) { l.occlusion = false; });
        for (float v : no_ao.ao.data()) ASSERT_EQ(v, 1.0f);
        const render::FramePasses no_texture = with([](render::Layers& l) { l.texture = false; });
        const ops::MipChain chain = checker();
        for (int c = 0; c < 3; ++c) {
            EXPECT_EQ(no_texture.base.at(20, 30, c), chain.levels.back().at(0, 0, c));
            EXPECT_EQ(no_texture.base.at(40, 60, c), chain.levels.back().at(0, 0, c));
        }
        const render::FramePasses no_color = with([](render::Layers& l) { l.color = false; });
        for (int c = 0; c < 3; ++c) EXPECT_EQ(no_color.base.at(68, 40, c), 1.0f);
        const render::FramePasses no_rounding = with([](render::Layers& l) { l.rounding = false; });
        EXPECT_FLOAT_EQ(no_rounding.uv.at(15, 40, 0), 15.5f);
        EXPECT_GT(std::abs(all.uv.at(15, 40, 0) - 15.5f), 0.05f);
        const render::FramePasses again = r.render(1, s.lineart, s.label_image, s.depth, st);
        EXPECT_EQ(max_abs_diff(again.color, all.color), 0.0f);
        EXPECT_EQ(max_abs_diff(again.uv, all.uv), 0.0f);
        EXPECT_EQ(max_abs_diff(again.base, all.base), 0.0f);
    }
}

// The GPU renderer with host solves (the viewer's choice on a CPU-type device): the same passes as
// the CPU backend (the same direct solves; the rest on the device), cold, then at a new rounding
// strength (normals reused, rounding re-solved on the host from the kept normals) and for the next
// frame (warm starts from the kept host solutions).
TEST_F(RenderFrame, HostSolvesOnTheGpuBackendMatchTheCpuBackend)
{
    const Synthetic s = synthetic();
    render::RenderSettings st = settings();
    render::FrameRenderer cpu(s.labels, assets_for(s.labels), ops::Exec::cpu());
    render::FrameRenderer hybrid(s.labels, assets_for(s.labels), gpu());
    hybrid.set_host_solves(true);
    render::FrameStats stats;
    expect_passes_match(cpu.render(1, s.lineart, s.label_image, s.depth, st),
                        hybrid.render(1, s.lineart, s.label_image, s.depth, st, &stats));
    EXPECT_EQ(stats.normals.method, ops::LaplaceMethod::direct);
    st.rounding.strength = 0.5f;
    expect_passes_match(cpu.render(1, s.lineart, s.label_image, s.depth, st),
                        hybrid.render(1, s.lineart, s.label_image, s.depth, st, &stats));
    EXPECT_TRUE(stats.normals_reused);
    EXPECT_FALSE(stats.rounding_reused);
    expect_passes_match(cpu.render(2, s.lineart, s.label_image, s.depth, st),
                        hybrid.render(2, s.lineart, s.label_image, s.depth, st));
}

TEST_F(RenderFrame, ReRenderingReusesAndWarmStarts)
{
    const Synthetic s = synthetic();
    for (const ops::Exec& exec : {ops::Exec::cpu(), gpu()}) {
        render::FrameRenderer r(s.labels, assets_for(s.labels), exec);
        render::FrameStats cold, relit, rerounded;
        render::RenderSettings st = settings();
        (void)r.render(1, s.lineart, s.label_image, s.depth, st, &cold);
        EXPECT_FALSE(cold.normals_reused);
        st.shading.light = {-0.3f, 0.2f, 0.9f};
        const render::FramePasses p = r.render(1, s.lineart, s.label_image, s.depth, st, &relit);
        EXPECT_TRUE(relit.normals_reused);
        EXPECT_TRUE(relit.rounding_reused);
        render::FrameRenderer fresh(s.labels, assets_for(s.labels), exec);
        EXPECT_LT(max_abs_diff(p.color, fresh.render(1, s.lineart, s.label_image, s.depth, st).color), 1e-6f);
        st.occlusion.radius = 4.0f;  // the resident depth blur must be redone
        const render::FramePasses q = r.render(1, s.lineart, s.label_image, s.depth, st);
        render::FrameRenderer fresh2(s.labels, assets_for(s.labels), exec);
        EXPECT_LT(max_abs_diff(q.ao, fresh2.render(1, s.lineart, s.label_image, s.depth, st).ao), 1e-6f);
        st.rounding.strength = 0.9f;  // a new rounding solve, warm-started from the last coordinates
        const render::FramePasses pr = r.render(1, s.lineart, s.label_image, s.depth, st, &rerounded);
        // The same coordinates as a cold render at that strength (the GPU rescales the domain it built
        // for 0.8): within the solves' tolerance, 0.01 px as expect_passes_match() allows.
        render::FrameRenderer fresh3(s.labels, assets_for(s.labels), exec);
        EXPECT_LT(max_abs_diff(pr.uv, fresh3.render(1, s.lineart, s.label_image, s.depth, st).uv), 0.01f);
        EXPECT_TRUE(rerounded.normals_reused);
        EXPECT_FALSE(rerounded.rounding_reused);
        EXPECT_TRUE(rerounded.rounding.converged);
        if (exec.backend == ops::Backend::gpu) {
            EXPECT_LT(rerounded.rounding.iterations, cold.rounding.iterations);
        }
    }
}

// Section 3.3 gradients: harmonic between the stops inside the region that holds them (exact at the
// stops, monotone between them, symmetric), CPU vs GPU within 1e-4, the label's other region flat; a stop on another label is
// refused.
TEST_F(RenderFrame, ColourGradientsInterpolateTheirStops)
{
    Synthetic s = synthetic();
    // Label 2 (the disc) gets a second region, and stops red at its left and blue at its right.
    for (int y = 70; y < 80; ++y)
        for (int x = 80; x < 95; ++x) s.label_image.at(x, y) = 2;
    s.labels[2].gradient = {{{50.5f, 40.5f}, {1.0f, 0.0f, 0.0f}}, {{85.5f, 40.5f}, {0.0f, 0.0f, 1.0f}}};
    ImageF bases[2];
    int k = 0;
    for (const ops::Exec& exec : {ops::Exec::cpu(), gpu()}) {
        render::FrameRenderer r(s.labels, assets_for(s.labels), exec);
        render::RenderSettings st = settings();
        st.tolerance = 1e-6;
        const ImageF base = r.render(1, s.lineart, s.label_image, s.depth, st).base;
        EXPECT_NEAR(base.at(50, 40, 0), 1.0f, 1e-6f);
        EXPECT_NEAR(base.at(85, 40, 2), 1.0f, 1e-6f);
        for (int x = 51; x < 85; ++x) {
            EXPECT_LE(base.at(x, 40, 0), base.at(x - 1, 40, 0) + 1e-5f) << x;  // red falls, blue rises
            EXPECT_GE(base.at(x, 40, 2), base.at(x - 1, 40, 2) - 1e-5f) << x;
            EXPECT_NEAR(base.at(x, 40, 0) + base.at(x, 40, 2), 1.0f, 1e-4f) << x;  // stops sum to 1
        }
        EXPECT_NEAR(base.at(67, 40, 0), 0.5f, 0.02f);  // symmetric about the middle
        // No stop: flat, the label's colour in linear light.
        for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(base.at(90, 75, c), srgb_to_linear(s.labels[2].color[c]));
        bases[k++] = base;
    }
    float gradient_diff = 0.0f;  // on the gradient's label (the textured body differs by bilinear rounding)
    for (int c = 0; c < 3; ++c)
        for (int y = 0; y < s.label_image.height(); ++y)
            for (int x = 0; x < s.label_image.width(); ++x)
                if (s.label_image.at(x, y) == 2) gradient_diff = std::max(gradient_diff, std::abs(bases[0].at(x, y, c) - bases[1].at(x, y, c)));
    EXPECT_LT(gradient_diff, 1e-4f) << "CPU vs GPU gradient";
    s.labels[2].gradient[1].point = {20.5f, 40.5f};  // on the body
    render::FrameRenderer r(s.labels, assets_for(s.labels), ops::Exec::cpu());
    try {
        (void)r.render(1, s.lineart, s.label_image, s.depth, settings());
        FAIL() << "a stop on another label was accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("labels[2].gradient[1].point"), std::string::npos) << e.what();
    }
}

TEST_F(RenderFrame, RefusesContradictionsAndBadAssets)
{
    Synthetic s = synthetic();
    DepthConstraint back = s.depth[0];
    std::swap(back.front, back.back);
    s.depth.push_back(back);
    render::FrameRenderer r(s.labels, assets_for(s.labels), ops::Exec::cpu());
    try {
        (void)r.render(1, s.lineart, s.label_image, s.depth, settings());
        FAIL() << "a depth cycle was accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("depth[0]"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("depth[1]"), std::string::npos) << e.what();
    }
    // A texture label without its texture, and an unreadable texture file.
    EXPECT_THROW(render::FrameRenderer(s.labels, render::SceneAssets{{{}, {}, {}}, {}}, ops::Exec::cpu()), InvalidArgument);
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("celkit_render_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "bad.png") << "not a png";
    Scene scene;
    scene.labels = s.labels;
    scene.labels[1].texture_name = "bad.png";
    scene.labels[1].texture = dir / "bad.png";
    try {
        (void)render::load_scene_assets(scene);
        FAIL() << "a corrupt texture was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("labels[1].texture"), std::string::npos) << e.what();
    }
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace celkit::test
