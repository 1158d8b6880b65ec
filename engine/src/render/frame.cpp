// FrameRenderer (render/frame.hpp): the stages of one frame, their reuse and warm starts, and the one
// GPU submit of texturing and compositing.
#include "celkit/render/frame.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>

#include "celkit/core/image_io.hpp"
#include "celkit/gpu/context.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/render/composite.hpp"
#include "celkit/render/depth.hpp"
#include "celkit/render/gradient.hpp"
#include "celkit/render/normals.hpp"
#include "celkit/render/rounding.hpp"

namespace celkit::render {

// The GPU backend's resident passes and textures (render() keeps them between calls).
struct FrameRenderer::GpuResident {
    int width = 0, height = 0;
    bool valid = false;  // holds the last rendered surface
    std::unique_ptr<gpu::GpuImage> ink, depth, blurred, normals, uv, base, color, shade, ao;
    float blurred_radius = -1.0f;  // the occlusion radius `blurred` holds the depth blur of (-1: none)
    std::unique_ptr<gpu::Buffer> labels;
    std::vector<std::unique_ptr<ops::GpuTexture>> textures;  // per label; null unless a texture label
    std::unique_ptr<ops::GpuTexture> envmap;                 // the matcap, or 1x1 white
    ImageF ink_host, base_host;
};

FrameRenderer::~FrameRenderer() = default;
FrameRenderer::FrameRenderer(FrameRenderer&&) noexcept = default;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

ops::MipChain read_chain(const std::filesystem::path& file, const std::string& json_path)
{
    try {
        return ops::build_mip_chain(io::read_image(file).pixels);
    } catch (const IoError& e) {
        throw IoError(json_path + ": " + e.what());
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(json_path + ": " + e.what());
    }
}

double gpu_sum(const std::vector<gpu::PassTime>& times)
{
    double sum = 0.0;
    for (const gpu::PassTime& t : times) {
        if (t.gpu_ms < 0.0) return -1.0;
        sum += t.gpu_ms;
    }
    return times.empty() ? -1.0 : sum;
}

// Line art as the composite multiplies it: grey or RGB; alpha composited on white paper.
ImageF ink_of(const ImageF& lineart)
{
    if (lineart.channels() == 1 || lineart.channels() == 3) return lineart;
    return io::to_luminance(lineart);
}

ImageF expand_to_rgb(const ImageF& ink)
{
    if (ink.channels() == 3) return ink;
    ImageF rgb(ink.width(), ink.height(), 3);
    for (int c = 0; c < 3; ++c)
        std::copy(ink.data().begin(), ink.data().end(), rgb.data().begin() + static_cast<std::ptrdiff_t>(c * ink.plane_size()));
    return rgb;
}

// uv(x) = coords at the rounded position r(x), bilinear over the pixels of x's label (weights
// renormalised; the nearest pixel's value when none of the four has it).
ImageF compose_coords(const ImageF& rounded, const ImageF& coords, const ImageI32& labels, const std::vector<Label>& scene_labels)
{
    const int w = labels.width(), h = labels.height();
    ImageF out = rounded;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int l = labels.at(x, y);
            if (scene_labels[static_cast<std::size_t>(l)].kind != LabelKind::texture) {
                out.at(x, y, 0) = coords.at(x, y, 0), out.at(x, y, 1) = coords.at(x, y, 1);
                continue;
            }
            const float fx = rounded.at(x, y, 0) - 0.5f, fy = rounded.at(x, y, 1) - 0.5f;
            const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
            const float ax = fx - static_cast<float>(x0), ay = fy - static_cast<float>(y0);
            float sum = 0.0f, u = 0.0f, v = 0.0f;
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) {
                    const int qx = std::clamp(x0 + dx, 0, w - 1), qy = std::clamp(y0 + dy, 0, h - 1);
                    if (labels.at(qx, qy) != l) continue;
                    const float wt = (dx ? ax : 1.0f - ax) * (dy ? ay : 1.0f - ay);
                    sum += wt, u += wt * coords.at(qx, qy, 0), v += wt * coords.at(qx, qy, 1);
                }
            if (sum > 1e-6f) {
                out.at(x, y, 0) = u / sum, out.at(x, y, 1) = v / sum;
            } else {
                out.at(x, y, 0) = coords.at(x, y, 0), out.at(x, y, 1) = coords.at(x, y, 1);
            }
        }
    return out;
}

}  // namespace

SceneAssets load_scene_assets(const Scene& scene)
{
    SceneAssets a;
    a.textures.resize(scene.labels.size());
    for (std::size_t i = 0; i < scene.labels.size(); ++i)
        if (scene.labels[i].kind == LabelKind::texture)
            a.textures[i] = read_chain(scene.labels[i].texture, "labels[" + std::to_string(i) + "].texture");
    if (!scene.shading.envmap_name.empty()) a.envmap = read_chain(scene.shading.envmap, "shading.envmap");
    return a;
}

FrameRenderer::FrameRenderer(std::vector<Label> labels, SceneAssets assets, const ops::Exec& exec)
    : labels_(std::move(labels)), assets_(std::move(assets)), exec_(exec)
{
    if (assets_.textures.size() != labels_.size()) throw InvalidArgument("FrameRenderer: one texture slot per label");
    for (std::size_t i = 0; i < labels_.size(); ++i)
        if (labels_[i].kind == LabelKind::texture && assets_.textures[i].levels.empty())
            throw InvalidArgument("FrameRenderer: label \"" + labels_[i].name + "\" has no texture loaded");
    if (exec_.backend == ops::Backend::gpu && !exec_.context) throw InvalidArgument("FrameRenderer: GPU without a context");
}

FramePasses FrameRenderer::render(int frame_key, const ImageF& lineart, const ImageI32& labels,
                                  const std::vector<DepthConstraint>& depth, const RenderSettings& settings,
                                  FrameStats* stats, const std::function<void(std::string_view)>& progress,
                                  const ImageF* coords)
{
    if (coords && (coords->width() != labels.width() || coords->height() != labels.height() || coords->channels() != 2))
        throw InvalidArgument("render: the coordinate map must have 2 channels and the frame's size");
    const int w = labels.width(), h = labels.height();
    if (lineart.width() != w || lineart.height() != h) throw InvalidArgument("render: the label pass must match the frame's size");
    FrameStats local;
    FrameStats& st = stats ? *stats : local;
    st = {};
    auto stage = [&](const char* name) {
        if (progress) progress(name);
        return Clock::now();
    };
    std::vector<gpu::PassTime> times;
    ops::Exec exec = exec_;
    exec.pass_times = &times;
    auto finish = [&](const char* name, Clock::time_point t0) {
        st.stages.push_back({name, ms_since(t0), exec.backend == ops::Backend::gpu ? gpu_sum(times) : -1.0});
        times.clear();
    };
    const bool same_frame = frame_key == key_ && last_labels_.width() == w && last_labels_.height() == h;
    const bool same_coords = coords ? std::equal(coords->data().begin(), coords->data().end(), last_coords_.data().begin(),
                                                 last_coords_.data().end())
                                    : last_coords_.empty();
    const bool same_surface = same_frame && last_depth_ == depth && same_coords &&
                              std::equal(labels.data().begin(), labels.data().end(), last_labels_.data().begin());

    FramePasses out;
    out.labels = labels;
    auto t0 = stage("depth");
    const DepthLayers layers = resolve_depth(labels, labels_, depth);
    out.depth = depth_map(layers);
    finish("depth", t0);

    t0 = stage("normals");
    ops::LaplaceParams params;
    params.tolerance = settings.tolerance;
    ImageF nxy;
    if (same_surface && !last_nxy_.empty()) {
        nxy = last_nxy_;
        st.normals_reused = true;
        st.normals.converged = true;
    } else {
        params.initial = same_frame && !last_nxy_.empty() ? &last_nxy_ : nullptr;
        ops::LaplaceResult r = ops::solve_laplace(normal_problem(layers, labels_), params, exec);
        nxy = std::move(r.solution);
        st.normals = r.report;
    }
    out.normals = complete_normals(nxy, shaded_mask(layers, labels_));
    finish("normals", t0);

    t0 = stage("rounding");
    const float strength = settings.rounding.strength;
    // Reuse before building the problem (its height field needs a distance transform).
    const bool reuse_rounding = same_surface && strength == last_strength_ && !last_uv_.empty();
    const ops::LaplaceProblem rp = reuse_rounding ? ops::LaplaceProblem{} : rounding_problem(layers, labels_, out.normals, strength);
    const bool rounded_any = reuse_rounding || rp.width() != 0;
    if (reuse_rounding) {
        out.uv = last_uv_;
        st.rounding_reused = true;
        st.rounding.converged = true;
    } else if (rp.width() == 0) {
        out.uv = identity_coords(w, h);
        st.rounding.converged = true;
    } else {
        // Cold: start from the flat coordinates (the solution at strength 0), which the rounded ones stay
        // close to; warm: from the last ones.
        const ImageF flat = identity_coords(w, h);
        params.initial = same_frame && last_uv_.width() == w ? &last_uv_ : &flat;
        ops::LaplaceResult r = ops::solve_laplace(rp, params, exec);
        out.uv = std::move(r.solution);
        st.rounding = r.report;
        // Outside the textured regions the solution is 0: the identity there.
        const ImageF id = identity_coords(w, h);
        for (std::size_t i = 0; i < rp.kind.data().size(); ++i)
            if (rp.kind.data()[i] == static_cast<std::uint8_t>(ops::PixelKind::outside))
                for (int c = 0; c < 2; ++c) out.uv.data()[c * rp.kind.plane_size() + i] = id.data()[c * rp.kind.plane_size() + i];
    }
    ImageF rounded = out.uv;
    if (coords) out.uv = compose_coords(rounded, *coords, labels, labels_);
    finish("rounding", t0);

    // Colour gradients: the base colours of their labels (a third solve, only when a label has stops).
    ImageF base_in;
    const ops::LaplaceProblem gp = gradient_problem(layers, labels_);
    if (gp.width() != 0) {
        t0 = stage("gradients");
        if (same_surface && !last_gradient_.empty()) {
            base_in = last_gradient_;
        } else {
            // Stops are single pixels, so the system is ill-conditioned (a small residual can still leave a
            // visible colour error): this solve runs 100x tighter than the others (mixed precision on the GPU).
            ops::LaplaceParams gparams = params;
            gparams.initial = nullptr;
            gparams.tolerance = settings.tolerance * 0.01;
            base_in = gradient_base(layers, labels_, gp, ops::solve_laplace(gp, gparams, exec).solution);
        }
        finish("gradients", t0);
    }
    if (base_in.empty()) base_in = ImageF(w, h, 4, 0.0f);

    t0 = stage("composite");
    const std::vector<LabelStyle> styles = label_styles(labels_);
    CompositeParams cp;
    cp.light = settings.shading.light;
    cp.ambient = settings.shading.ambient;
    cp.occlusion_radius = settings.occlusion.radius;
    cp.occlusion_strength = settings.occlusion.strength;
    cp.envmap = assets_.envmap ? &*assets_.envmap : nullptr;
    const ImageF ink = ink_of(lineart);
    if (exec.backend == ops::Backend::cpu) {
        ImageF base = base_in;
        for (std::size_t l = 0; l < labels_.size(); ++l)
            if (labels_[l].kind == LabelKind::texture)
                ops::sample_texture_cpu(assets_.textures[l], out.uv, labels, static_cast<int>(l),
                                        ops::Affine2::placement(labels_[l].scale, labels_[l].rotation, labels_[l].offset), base,
                                        ops::label_bounds(labels, static_cast<int>(l)));
        CompositeResult c = composite_cpu(ink, labels, styles, base, out.depth, out.normals, cp);
        out.base = std::move(c.base);
        out.shading = std::move(c.shading);
        out.ao = std::move(c.ao);
        out.color = std::move(c.color);
    } else {
        gpu::Context& ctx = *exec.context;
        gpu::Recorder rec(ctx);
        if (!gpu_ || gpu_->width != w || gpu_->height != h) {
            auto g = std::make_unique<GpuResident>();
            g->width = w, g->height = h;
            auto image = [&](int channels) { return std::make_unique<gpu::GpuImage>(ctx, w, h, channels); };
            g->ink = image(3), g->depth = image(1), g->blurred = image(1), g->normals = image(3), g->uv = image(2), g->base = image(4);
            g->color = image(3), g->shade = image(3), g->ao = image(1);
            g->labels = std::make_unique<gpu::Buffer>(ctx, labels.plane_size() * sizeof(std::int32_t),
                                                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                                      gpu::MemoryUsage::device_local);
            if (gpu_) g->textures = std::move(gpu_->textures), g->envmap = std::move(gpu_->envmap);
            gpu_ = std::move(g);
        }
        GpuResident& g = *gpu_;
        if (g.textures.empty()) {  // once per renderer: every texture and the matcap, recorded here
            g.textures.resize(labels_.size());
            for (std::size_t l = 0; l < labels_.size(); ++l)
                if (labels_[l].kind == LabelKind::texture) g.textures[l] = std::make_unique<ops::GpuTexture>(rec, assets_.textures[l]);
            g.envmap = std::make_unique<ops::GpuTexture>(rec, cp.envmap ? *cp.envmap : white_texture());
        }
        // The surface passes stay resident while the frame's labels, depth, rounding, gradients and line
        // art are unchanged: then only the composite runs (a light or occlusion change).
        const bool resident = g.valid && same_surface && st.normals_reused && (!rounded_any || st.rounding_reused) &&
                              std::equal(ink.data().begin(), ink.data().end(), g.ink_host.data().begin(), g.ink_host.data().end());
        if (!resident) {
            gpu::upload(rec, *g.ink, expand_to_rgb(ink));
            gpu::upload(rec, *g.depth, out.depth);
            gpu::upload(rec, *g.normals, out.normals);
            gpu::upload(rec, *g.uv, out.uv);
            rec.upload(*g.labels, std::as_bytes(labels.data()));
            gpu::upload(rec, *g.base, base_in);
            for (std::size_t l = 0; l < labels_.size(); ++l)
                if (g.textures[l])
                    ops::sample_texture_gpu(rec, *g.textures[l], *g.uv, *g.labels, static_cast<int>(l),
                                            ops::Affine2::placement(labels_[l].scale, labels_[l].rotation, labels_[l].offset),
                                            *g.base, ops::label_bounds(labels, static_cast<int>(l)));
        }
        const std::vector<float> table = label_table(styles);
        const bool blur = !resident || g.blurred_radius != cp.occlusion_radius;
        composite_gpu(rec, *g.ink, *g.labels, rec.constants(table), *g.base, *g.depth, *g.normals, *g.envmap,
                      cp.envmap != nullptr, cp, {*g.color, *g.shade, *g.ao}, *g.blurred, blur);
        gpu::download(rec, *g.color, out.color);
        if (!resident) gpu::download(rec, *g.base, g.base_host);
        gpu::download(rec, *g.shade, out.shading);
        gpu::download(rec, *g.ao, out.ao);
        g.valid = false;  // until the submit succeeds
        g.blurred_radius = -1.0f;
        times = rec.submit();
        g.valid = true;
        g.blurred_radius = cp.occlusion_radius;
        if (!resident) g.ink_host = ink;
        out.base = g.base_host;
        if (exec_.pass_times) exec_.pass_times->insert(exec_.pass_times->end(), times.begin(), times.end());
    }
    finish("composite", t0);

    key_ = frame_key;
    last_labels_ = labels;
    last_depth_ = depth;
    last_nxy_ = std::move(nxy);
    last_uv_ = rounded_any ? std::move(rounded) : ImageF();
    last_strength_ = strength;
    last_gradient_ = gp.width() != 0 ? base_in : ImageF();
    last_coords_ = coords ? *coords : ImageF();
    return out;
}

}  // namespace celkit::render
