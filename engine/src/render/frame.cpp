// FrameRenderer (render/frame.hpp): the stages of one frame, their reuse and warm starts. On the GPU the
// frame stays on the device from the upload of its labels to the readback of its passes: the solves
// write their solutions into resident images, the surface passes (render/surface_gpu.hpp) read them
// there, and the recording continues through the solvers' submits (which they need for their residual
// checks) to one final submit of texturing, compositing and the readbacks.
#include "celkit/render/frame.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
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
#include "celkit/render/surface_gpu.hpp"

namespace celkit::render {

// The GPU backend's resident frame (render() keeps it between calls). The *_valid flags say an image
// holds the solution for the last rendered frame (labels, depth, coordinates and rounding strength).
struct FrameRenderer::GpuResident {
    int width = 0, height = 0;
    bool valid = false;  // the composite's inputs hold the last rendered surface
    bool nxy_valid = false, rounded_valid = false, gradient_valid = false;
    std::unique_ptr<gpu::GpuImage> ink, depth, blurred, nxy, normals, scale, weights, rounded, coords, uv, gradient, base;
    std::unique_ptr<gpu::GpuImage> color, shade, ao, base_out;
    float blurred_radius = -1.0f;  // the occlusion radius `blurred` holds the depth blur of (-1: none)
    std::unique_ptr<gpu::Buffer> labels, flags;  // flags: surface_flags() of the renderer's labels
    std::vector<std::unique_ptr<ops::GpuTexture>> textures;  // per label; null unless a texture label
    std::unique_ptr<ops::GpuTexture> envmap;                 // the matcap, or 1x1 white
    ImageF ink_host, normals_host, uv_host;                  // what the device holds, as last read back
    // The solvers' hierarchies: a solve of the same operator skips the multigrid setup.
    ops::LaplaceGpuCache normals_solver, rounding_solver, gradient_solver;
    std::uint64_t surface_generation = 0;  // changes with the surface (names the rounding weights' contents)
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

ImageF expand_to_rgb(const ImageF& ink)
{
    if (ink.channels() == 3) return ink;
    ImageF rgb(ink.width(), ink.height(), 3);
    for (int c = 0; c < 3; ++c)
        std::copy(ink.data().begin(), ink.data().end(), rgb.data().begin() + static_cast<std::ptrdiff_t>(c * ink.plane_size()));
    return rgb;
}

}  // namespace

ImageF lineart_of(const ImageF& pixels)
{
    if (pixels.channels() == 1 || pixels.channels() == 3) return pixels;
    return io::to_luminance(pixels);
}

GpuFramePasses FrameRenderer::gpu_passes() const
{
    if (!gpu_ || !gpu_->valid) return {};
    const GpuResident& g = *gpu_;
    return {g.color.get(), g.shade.get(), g.ao.get(), g.depth.get(), g.normals.get(), g.uv.get(), g.base_out.get(), g.labels.get()};
}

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
    // On the GPU a stage's time includes the passes recorded before it that ran in its submits.
    auto finish = [&](const char* name, Clock::time_point t0) {
        st.stages.push_back({name, ms_since(t0), exec.backend == ops::Backend::gpu ? gpu_sum(times) : -1.0});
        if (exec_.pass_times) exec_.pass_times->insert(exec_.pass_times->end(), times.begin(), times.end());
        times.clear();
    };
    const bool same_frame = frame_key == key_ && last_labels_.width() == w && last_labels_.height() == h;
    const bool same_coords = coords ? std::equal(coords->data().begin(), coords->data().end(), last_coords_.data().begin(),
                                                 last_coords_.data().end())
                                    : last_coords_.empty();
    const bool same_surface = same_frame && last_depth_ == depth && same_coords &&
                              std::equal(labels.data().begin(), labels.data().end(), last_labels_.data().begin());
    const Layers& layers_on = settings.layers;
    const float strength = layers_on.rounding ? settings.rounding.strength : 0.0f;

    FramePasses out;
    out.labels = labels;
    auto t0 = stage("depth");
    const DepthLayers layers = resolve_depth(labels, labels_, depth);
    out.depth = depth_map(layers);
    // The gradient problem checks its stops: build it before any work so a bad stop leaves nothing done.
    const ops::LaplaceProblem gp = gradient_problem(layers, labels_);
    finish("depth", t0);

    ops::LaplaceParams params;
    params.tolerance = settings.tolerance;
    // Stops are single pixels, so the gradient system is ill-conditioned (a small residual can still
    // leave a visible colour error): its solve runs 100x tighter than the others (mixed precision on the GPU).
    ops::LaplaceParams gparams = params;
    gparams.tolerance = settings.tolerance * 0.01;
    std::vector<LabelStyle> styles = label_styles(labels_);
    for (std::size_t l = 0; l < labels_.size(); ++l) {
        LabelStyle& s = styles[l];
        if (labels_[l].kind == LabelKind::color && !layers_on.color) s = {1, {1.0f, 1.0f, 1.0f}};
        if (labels_[l].kind == LabelKind::texture && !layers_on.texture) {
            const ImageF& mean = assets_.textures[l].levels.back();  // the 1x1 level
            s = {1, {mean.at(0, 0, 0), mean.at(0, 0, 1), mean.at(0, 0, 2)}};
        }
    }
    CompositeParams cp;
    cp.light = settings.shading.light;
    cp.ambient = settings.shading.ambient;
    cp.occlusion_radius = settings.occlusion.radius;
    cp.occlusion_strength = layers_on.occlusion ? settings.occlusion.strength : 0.0f;
    cp.shading = layers_on.shading;
    cp.lines = layers_on.lines;
    cp.envmap = assets_.envmap ? &*assets_.envmap : nullptr;
    const ImageF ink = lineart_of(lineart);

    if (exec.backend == ops::Backend::cpu) {
        t0 = stage("normals");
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
        // Reuse before building the problem (its height scale needs a distance transform).
        const bool reuse_rounding = same_surface && strength == last_strength_ && !last_uv_.empty();
        RoundingDomain domain = reuse_rounding ? RoundingDomain{} : rounding_domain(layers, labels_, strength);
        const bool rounded_any = reuse_rounding || domain.problem.width() != 0;
        ImageF rounded = identity_coords(w, h);
        if (reuse_rounding) {
            rounded = last_uv_;
            st.rounding_reused = true;
            st.rounding.converged = true;
        } else if (!rounded_any) {
            st.rounding.converged = true;
        } else {
            domain.problem.weights = rounding_weights(domain, out.normals);
            // Cold: start from the flat coordinates (the solution at strength 0), which the rounded ones
            // stay close to; warm: from the last ones.
            const ImageF flat = identity_coords(w, h);
            params.initial = same_frame && last_uv_.width() == w ? &last_uv_ : &flat;
            ops::LaplaceResult r = ops::solve_laplace(domain.problem, params, exec);
            st.rounding = r.report;
            // Outside the textured regions the solution is 0: the identity stays there.
            for (int c = 0; c < 2; ++c)
                for (std::size_t i = 0; i < domain.problem.kind.plane_size(); ++i)
                    if (domain.problem.kind.data()[i] != static_cast<std::uint8_t>(ops::PixelKind::outside))
                        rounded.plane(c)[i] = r.solution.plane(c)[i];
        }
        out.uv = coords ? compose_coords(rounded, *coords, labels, labels_) : rounded;
        finish("rounding", t0);

        ImageF base = ImageF(w, h, 4, 0.0f);
        if (gp.width() != 0) {
            t0 = stage("gradients");
            if (same_surface && !last_gradient_.empty()) {
                base = last_gradient_;
            } else {
                base = gradient_base(layers, labels_, gp, ops::solve_laplace(gp, gparams, exec).solution);
            }
            finish("gradients", t0);
        }
        last_gradient_ = gp.width() != 0 ? base : ImageF();

        t0 = stage("composite");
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
        finish("composite", t0);
        last_nxy_ = std::move(nxy);
        last_uv_ = rounded_any ? std::move(rounded) : ImageF();
    } else {
        gpu::Context& ctx = *exec.context;
        if (!gpu_ || gpu_->width != w || gpu_->height != h) {
            auto g = std::make_unique<GpuResident>();
            g->width = w, g->height = h;
            auto image = [&](int channels) { return std::make_unique<gpu::GpuImage>(ctx, w, h, channels); };
            g->ink = image(3), g->depth = image(1), g->blurred = image(1), g->nxy = image(2), g->normals = image(3);
            g->scale = image(1), g->weights = image(2), g->rounded = image(2), g->coords = image(2), g->uv = image(2);
            g->gradient = image(4), g->base = image(4), g->color = image(3), g->shade = image(3), g->ao = image(1);
            g->base_out = image(4);
            g->labels = std::make_unique<gpu::Buffer>(ctx, labels.plane_size() * sizeof(std::int32_t),
                                                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                                      gpu::MemoryUsage::device_local);
            if (gpu_) g->textures = std::move(gpu_->textures), g->envmap = std::move(gpu_->envmap), g->flags = std::move(gpu_->flags);
            gpu_ = std::move(g);
        }
        GpuResident& g = *gpu_;
        auto rec = std::make_unique<gpu::Recorder>(ctx, 4096u);
        if (g.textures.empty()) {  // once per renderer: every texture, the matcap and the label flags
            const std::vector<float> f = surface_flags(labels_);
            g.flags = std::make_unique<gpu::Buffer>(ctx, f.size() * sizeof(float),
                                                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                                    gpu::MemoryUsage::device_local);
            rec->upload(*g.flags, std::as_bytes(std::span<const float>(f)));
            g.textures.resize(labels_.size());
            for (std::size_t l = 0; l < labels_.size(); ++l)
                if (labels_[l].kind == LabelKind::texture) g.textures[l] = std::make_unique<ops::GpuTexture>(*rec, assets_.textures[l]);
            g.envmap = std::make_unique<ops::GpuTexture>(*rec, cp.envmap ? *cp.envmap : white_texture());
        }
        const bool reuse_normals = same_surface && g.nxy_valid;
        const bool reuse_rounding = same_surface && strength == last_strength_ && g.rounded_valid;
        const bool reuse_gradient = same_surface && g.gradient_valid;
        RoundingDomain domain = reuse_rounding ? RoundingDomain{} : rounding_domain(layers, labels_, strength);
        const bool rounded_any = reuse_rounding || domain.problem.width() != 0;
        const bool same_ink = std::equal(ink.data().begin(), ink.data().end(), g.ink_host.data().begin(), g.ink_host.data().end());
        // Everything but the composite resident (a light, ambient or occlusion change)?
        const bool resident = g.valid && same_surface && reuse_normals && (!rounded_any || reuse_rounding) && same_ink &&
                              strength == last_strength_ &&
                              (!read_back_ || !g.normals_host.empty());  // the host copies exist when asked for
        st.normals_reused = reuse_normals;
        st.rounding_reused = reuse_rounding && rounded_any;
        if (reuse_normals) st.normals.converged = true;
        if (reuse_rounding || !rounded_any) st.rounding.converged = true;
        const gpu::Buffer& flags = *g.flags;
        if (!resident) {
            // Until the final submit succeeds nothing resident is trusted.
            const bool warm_nxy = same_frame && g.nxy_valid, warm_rounded = same_frame && g.rounded_valid;
            if (!same_surface) ++g.surface_generation;
            g.valid = g.nxy_valid = g.rounded_valid = g.gradient_valid = false;
            if (!same_ink) gpu::upload(*rec, *g.ink, expand_to_rgb(ink));
            gpu::upload(*rec, *g.depth, out.depth);
            rec->upload(*g.labels, std::as_bytes(labels.data()));

            t0 = stage("normals");
            if (!reuse_normals) {
                ops::LaplaceParams np = params;
                np.initial = nullptr;
                st.normals = ops::solve_laplace_gpu(normal_problem(layers, labels_), np, *rec,
                                                    {nullptr, warm_nxy ? g.nxy.get() : nullptr, g.nxy.get(), &g.normals_solver},
                                                    &times);
            }
            complete_normals_gpu(*rec, *g.labels, flags, *g.nxy, *g.normals);
            finish("normals", t0);

            t0 = stage("rounding");
            if (!reuse_rounding && rounded_any) {
                gpu::upload(*rec, *g.scale, domain.scale);
                rounding_weights_gpu(*rec, *g.labels, flags, *g.scale, *g.normals, *g.weights);
                // Cold: from the flat coordinates (the solution at strength 0); warm: from the last ones.
                const ImageF flat = identity_coords(w, h);
                ops::LaplaceParams rp = params;
                rp.initial = warm_rounded ? nullptr : &flat;
                // The weights are a function of the surface and the strength: that pair names them.
                std::uint32_t strength_bits = 0;
                std::memcpy(&strength_bits, &strength, sizeof strength_bits);
                const std::uint64_t key = (g.surface_generation << 32) ^ strength_bits ^ 0x9e3779b97f4a7c15ull;
                st.rounding = ops::solve_laplace_gpu(domain.problem, rp, *rec,
                                                     {g.weights.get(), warm_rounded ? g.rounded.get() : nullptr,
                                                      g.rounded.get(), &g.rounding_solver, key},
                                                     &times);
            }
            if (coords) gpu::upload(*rec, *g.coords, *coords);
            compose_coords_gpu(*rec, *g.labels, flags, rounded_any ? g.rounded.get() : nullptr, coords ? g.coords.get() : nullptr,
                               *g.uv);
            finish("rounding", t0);

            if (gp.width() != 0) {
                t0 = stage("gradients");
                if (!reuse_gradient) {
                    // The labels' own colours where no stop reaches, then the solve on top.
                    gpu::upload(*rec, *g.gradient, gradient_base(layers, labels_, gp, ImageF(w, h, 3, 0.0f)));
                    (void)ops::solve_laplace_gpu(gp, gparams, *rec, {nullptr, nullptr, g.gradient.get(), &g.gradient_solver},
                                                 &times);
                }
                rec->copy(g.gradient->buffer(), 0, g.base->buffer(), 0, g.base->buffer().size());
                finish("gradients", t0);
            } else {
                rec->fill(g.base->buffer(), 0);
            }
        }

        t0 = stage("composite");
        if (!resident)
            for (std::size_t l = 0; l < labels_.size(); ++l)
                if (g.textures[l])
                    ops::sample_texture_gpu(*rec, *g.textures[l], *g.uv, *g.labels, static_cast<int>(l),
                                            ops::Affine2::placement(labels_[l].scale, labels_[l].rotation, labels_[l].offset),
                                            *g.base, ops::label_bounds(labels, static_cast<int>(l)));
        const std::vector<float> table = label_table(styles);
        const bool blur = !resident || g.blurred_radius != cp.occlusion_radius;
        composite_gpu(*rec, *g.ink, *g.labels, rec->constants(table), *g.base, *g.depth, *g.normals, *g.envmap,
                      cp.envmap != nullptr, cp, {*g.color, *g.shade, *g.ao, *g.base_out}, *g.blurred, blur);
        if (read_back_) {
            gpu::download(*rec, *g.color, out.color);
            gpu::download(*rec, *g.shade, out.shading);
            gpu::download(*rec, *g.ao, out.ao);
            gpu::download(*rec, *g.base_out, out.base);
        }
        if (!resident && read_back_) {
            gpu::download(*rec, *g.normals, g.normals_host);
            gpu::download(*rec, *g.uv, g.uv_host);
        }
        g.blurred_radius = -1.0f;
        g.valid = false;  // until the submit succeeds
        const std::vector<gpu::PassTime> last = rec->submit();
        times.insert(times.end(), last.begin(), last.end());
        g.blurred_radius = cp.occlusion_radius;
        g.valid = true;
        if (!resident) {
            g.nxy_valid = true;
            g.rounded_valid = rounded_any;
            g.gradient_valid = gp.width() != 0;
            g.ink_host = ink;
            if (!read_back_) g.normals_host = g.uv_host = ImageF();
        }
        if (read_back_) {
            out.normals = g.normals_host;
            out.uv = g.uv_host;
        }
        finish("composite", t0);
    }

    key_ = frame_key;
    last_labels_ = labels;
    last_depth_ = depth;
    last_strength_ = strength;
    last_coords_ = coords ? *coords : ImageF();
    return out;
}

}  // namespace celkit::render
