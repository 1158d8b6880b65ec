// FrameRenderer's GPU stages (render/frame.hpp): the frame stays on the device from the upload of its
// labels, depth and line art to the readback of its passes. The solves write their solutions into
// resident images (each with its own multigrid hierarchy, cached while the operator stays), the
// surface passes (render/surface_gpu.hpp) read them there, and the recording continues through the
// solvers' flushes (their convergence checks) to one final submit of texturing, compositing and the
// readbacks. Between renders the passes and textures stay resident, so a changed light, ambient or
// occlusion costs one composite.
#include <cstring>

#include "celkit/gpu/context.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/render/gradient.hpp"
#include "celkit/render/normals.hpp"
#include "celkit/render/problems_gpu.hpp"
#include "celkit/render/rounding.hpp"
#include "celkit/render/surface_gpu.hpp"
#include "frame_plan.hpp"

namespace celkit::render {

// The GPU backend's resident frame (render() keeps it between calls). The *_valid flags say an image
// holds the solution for the last rendered frame (labels, depth, coordinates and rounding strength).
struct FrameRenderer::GpuResident {
    int width = 0, height = 0;
    bool valid = false;  // the composite's inputs hold the last rendered surface
    bool nxy_valid = false, rounded_valid = false, gradient_valid = false;
    std::unique_ptr<gpu::GpuImage> ink, depth, blurred, nxy, normals, scale, weights, rounded, coords, uv, gradient,
        base;
    std::unique_ptr<gpu::GpuImage> color, shade, ao, base_out;
    // The solves' problems, built here from the resident labels and the layers (render/problems_gpu.hpp).
    std::unique_ptr<GpuProblemBuilder> builder;
    std::unique_ptr<gpu::Buffer> normal_kinds, rounding_kinds;
    std::unique_ptr<gpu::GpuImage> normal_weights, normal_values, rounding_values;
    float blurred_radius = -1.0f;                // the occlusion radius `blurred` holds the depth blur of (-1: none)
    std::unique_ptr<gpu::Buffer> labels, flags;  // flags: surface_flags() of the renderer's labels
    std::vector<std::unique_ptr<ops::GpuTexture>> textures;  // per label; null unless a texture label
    std::unique_ptr<ops::GpuTexture> envmap;                 // the matcap, or 1x1 white
    ImageF ink_host, normals_host, uv_host;                  // what the device holds, as last read back
    ImageF host_nxy, host_rounded;  // with host solves: the solutions nxy and rounded hold (warm starts)
    // The solvers' hierarchies: a solve of the same operator skips the multigrid setup.
    ops::LaplaceGpuCache normals_solver, rounding_solver, gradient_solver;
    std::uint64_t surface_generation = 0;  // changes with the surface (names the rounding weights' contents)
    std::uint64_t rounding_domain_generation = 0;  // the surface rounding_kinds and the builder's inradius are of (0: none)
};

// Here, where GpuResident is complete (the members' clean-up needs it).
FrameRenderer::FrameRenderer(std::vector<Label> labels, SceneAssets assets, const ops::Exec& exec)
    : labels_(std::move(labels)), assets_(std::move(assets)), exec_(exec)
{
    if (assets_.textures.size() != labels_.size()) throw InvalidArgument("FrameRenderer: one texture slot per label");
    for (std::size_t i = 0; i < labels_.size(); ++i)
        if (labels_[i].kind == LabelKind::texture && assets_.textures[i].levels.empty())
            throw InvalidArgument("FrameRenderer: label \"" + labels_[i].name + "\" has no texture loaded");
    if (exec_.backend == ops::Backend::gpu && !exec_.context)
        throw InvalidArgument("FrameRenderer: GPU without a context");
}
FrameRenderer::~FrameRenderer() = default;
FrameRenderer::FrameRenderer(FrameRenderer&&) noexcept = default;

namespace {

ImageF expand_to_rgb(const ImageF& ink)
{
    if (ink.channels() == 3) return ink;
    ImageF rgb(ink.width(), ink.height(), 3);
    for (int c = 0; c < 3; ++c)
        std::copy(ink.data().begin(), ink.data().end(),
                  rgb.data().begin() + static_cast<std::ptrdiff_t>(c * ink.plane_size()));
    return rgb;
}

}  // namespace

GpuFramePasses FrameRenderer::gpu_passes() const
{
    if (!gpu_ || !gpu_->valid) return {};
    const GpuResident& g = *gpu_;
    return {g.color.get(),   g.shade.get(), g.ao.get(),       g.depth.get(),
            g.normals.get(), g.uv.get(),    g.base_out.get(), g.labels.get()};
}

void FrameRenderer::render_gpu(const Inputs& in, const Plan& plan, FramePasses& out, Stages& stages)
{
    gpu::Context& ctx = *exec_.context;
    const int w = in.width, h = in.height;
    const ImageI32& labels = in.labels;
    const CompositeParams& cp = in.composite;
    FrameStats& st = stages.stats();
    std::vector<gpu::PassTime>& times = *stages.times();
    const ops::LaplaceParams& params = in.params;
    if (!gpu_ || gpu_->width != w || gpu_->height != h) {
        auto g = std::make_unique<GpuResident>();
        g->width = w, g->height = h;
        auto image = [&](int channels) { return std::make_unique<gpu::GpuImage>(ctx, w, h, channels); };
        g->ink = image(3), g->depth = image(1), g->blurred = image(1), g->nxy = image(2), g->normals = image(3);
        g->scale = image(1), g->weights = image(2), g->rounded = image(2), g->coords = image(2), g->uv = image(2);
        g->gradient = image(4), g->base = image(4), g->color = image(3), g->shade = image(3), g->ao = image(1);
        g->base_out = image(4);
        g->normal_weights = image(2), g->normal_values = image(2), g->rounding_values = image(2);
        const VkDeviceSize kind_bytes = (labels.plane_size() + 3) / 4 * 4;
        for (auto* kinds : {&g->normal_kinds, &g->rounding_kinds})
            *kinds = std::make_unique<gpu::Buffer>(gpu::storage_buffer(ctx, kind_bytes));
        g->builder = std::make_unique<GpuProblemBuilder>(ctx);
        g->labels = std::make_unique<gpu::Buffer>(gpu::storage_buffer(ctx, gpu::planar4_bytes(labels.plane_size())));
        if (gpu_)
            g->textures = std::move(gpu_->textures), g->envmap = std::move(gpu_->envmap),
            g->flags = std::move(gpu_->flags);
        gpu_ = std::move(g);
    }
    GpuResident& g = *gpu_;
    auto rec = std::make_unique<gpu::Recorder>(ctx, 4096u);
    if (g.textures.empty()) {  // once per renderer: every texture, the matcap and the label flags
        const std::vector<float> f = surface_flags(labels_);
        g.flags = std::make_unique<gpu::Buffer>(gpu::storage_buffer(ctx, f.size() * sizeof(float)));
        rec->upload(*g.flags, std::as_bytes(std::span<const float>(f)));
        g.textures.resize(labels_.size());
        for (std::size_t l = 0; l < labels_.size(); ++l)
            if (labels_[l].kind == LabelKind::texture)
                g.textures[l] = std::make_unique<ops::GpuTexture>(*rec, assets_.textures[l]);
        g.envmap = std::make_unique<ops::GpuTexture>(*rec, cp.envmap ? *cp.envmap : white_texture());
    }
    const bool reuse_normals = plan.same_surface && g.nxy_valid && (!host_solves_ || !g.host_nxy.empty());
    const bool reuse_rounding = plan.same_surface && plan.same_strength && g.rounded_valid;
    const bool reuse_gradient = plan.same_surface && g.gradient_valid;
    // rounding_domain()'s condition: a rounding strength and a texture region.
    bool textured_region = false;
    for (const int l : in.layers.label)
        textured_region = textured_region || labels_[static_cast<std::size_t>(l)].kind == LabelKind::texture;
    const bool rounded_any = reuse_rounding || (plan.strength > 0.0f && textured_region);
    const bool same_ink =
        std::equal(in.ink.data().begin(), in.ink.data().end(), g.ink_host.data().begin(), g.ink_host.data().end());
    // Everything but the composite resident (a light, ambient or occlusion change)?
    const bool resident = g.valid && plan.same_surface && reuse_normals && (!rounded_any || reuse_rounding) &&
                          same_ink && plan.same_strength &&
                          (!read_back_ || !g.normals_host.empty());  // the host copies exist when asked for
    st.normals_reused = reuse_normals;
    st.rounding_reused = reuse_rounding && rounded_any;
    if (reuse_normals) st.normals.converged = true;
    if (reuse_rounding || !rounded_any) st.rounding.converged = true;
    const gpu::Buffer& flags = *g.flags;
    bool rounding_built = false;
    if (!host_solves_) g.host_nxy = g.host_rounded = ImageF();
    // fp32 solves go into the frame's one submit (LaplaceDeviceIo::deferred); a solve that needs more
    // than its budget sends the frame round again, checking back (below).
    const bool defer = defer_solves_ && params.method == ops::LaplaceMethod::multigrid &&
                       params.tolerance >= params.fp32_floor;
    if (!resident) {
        // Until the final submit succeeds nothing resident is trusted.
        const bool warm_nxy = plan.same_frame && g.nxy_valid, warm_rounded = plan.same_frame && g.rounded_valid;
        if (!plan.same_surface) ++g.surface_generation;
        g.valid = g.nxy_valid = g.rounded_valid = g.gradient_valid = false;
        if (!same_ink) gpu::upload(*rec, *g.ink, expand_to_rgb(in.ink));
        gpu::upload(*rec, *g.depth, out.depth);
        rec->upload(*g.labels, std::as_bytes(labels.data()));
        const bool build_rounding = !reuse_rounding && rounded_any;
        const bool same_domain = build_rounding && g.rounding_domain_generation == g.surface_generation;
        if (!host_solves_ && (!reuse_normals || (build_rounding && !same_domain))) g.builder->upload(*rec, in.layers);
        // The operators are functions of the surface (and the strength): the generation names them.
        const std::uint64_t surface_key = g.surface_generation * 0x9e3779b97f4a7c15ull + 1;

        stages.start("normals", rec->passes_recorded());
        if (!reuse_normals && host_solves_) {
            ops::LaplaceParams np = params;
            np.initial = warm_nxy && !g.host_nxy.empty() ? &g.host_nxy : nullptr;
            ops::LaplaceResult r = ops::solve_laplace_cpu(normal_problem(in.layers, labels_), np);
            st.normals = r.report;
            g.host_nxy = std::move(r.solution);
            gpu::upload(*rec, *g.nxy, g.host_nxy);
        } else if (!reuse_normals) {
            ops::LaplaceParams np = params;
            np.initial = nullptr;
            g.builder->normal_problem(*rec, *g.labels, flags, *g.normal_kinds, *g.normal_weights, *g.normal_values);
            const std::array<int, 4> box = label_box(labels, labels_, false);
            const ops::LaplaceDeviceProblem problem{w,      h,      2,      g.normal_kinds.get(), g.normal_weights.get(),
                                                    g.normal_values.get(), box[0], box[1], box[2], box[3],
                                                    surface_key};
            st.normals = ops::solve_laplace_gpu(problem, np, *rec,
                                                {nullptr, warm_nxy ? g.nxy.get() : nullptr, g.nxy.get(),
                                                 &g.normals_solver, 0, defer ? &st.normals : nullptr},
                                                &times);
        }
        // A reused (nx, ny) leaves the normals completed from it in place.
        if (!reuse_normals) complete_normals_gpu(*rec, *g.labels, flags, *g.nxy, *g.normals);
        stages.finish("normals", rec->passes_recorded());

        stages.start("rounding", rec->passes_recorded());
        if (build_rounding && host_solves_) {
            // rounding_problem() as the CPU backend builds it: the normals completed on the host.
            RoundingDomain domain = rounding_domain(in.layers, labels_, plan.strength);
            domain.problem.weights =
                rounding_weights(domain, complete_normals(g.host_nxy, shaded_mask(in.layers, labels_)));
            const ImageF flat = ops::identity_coords(w, h);
            ops::LaplaceParams rp = params;
            rp.initial = warm_rounded && !g.host_rounded.empty() ? &g.host_rounded : &flat;
            ops::LaplaceResult r = ops::solve_laplace_cpu(domain.problem, rp);
            st.rounding = r.report;
            g.host_rounded = std::move(r.solution);
            gpu::upload(*rec, *g.rounded, g.host_rounded);
        } else if (build_rounding) {
            // A new strength on the same surface only rescales the domain built for it.
            g.rounding_domain_generation = 0;  // until the submit succeeds
            rounding_built = true;
            if (same_domain)
                g.builder->rounding_scale(*rec, plan.strength, *g.rounding_kinds, *g.scale);
            else
                g.builder->rounding_problem(*rec, *g.labels, flags, plan.strength, *g.rounding_kinds,
                                            *g.rounding_values, *g.scale);
            rounding_weights_gpu(*rec, *g.labels, flags, *g.scale, *g.normals, *g.weights);
            ops::LaplaceParams rp = params;
            rp.initial = nullptr;
            // The weights are a function of the surface and the strength: that pair names them.
            std::uint32_t strength_bits = 0;
            std::memcpy(&strength_bits, &plan.strength, sizeof strength_bits);
            const std::uint64_t key = (g.surface_generation << 32) ^ strength_bits ^ 0x9e3779b97f4a7c15ull;
            const std::array<int, 4> box = label_box(labels, labels_, true);
            const ops::LaplaceDeviceProblem problem{w,      h,      2,      g.rounding_kinds.get(), g.weights.get(),
                                                    g.rounding_values.get(), box[0], box[1], box[2], box[3], key};
            // Cold: from the flat coordinates (the solution at strength 0: the problem's values are
            // the identity everywhere); warm: from the last ones.
            st.rounding = ops::solve_laplace_gpu(problem, rp, *rec,
                                                 {nullptr, warm_rounded ? g.rounded.get() : g.rounding_values.get(),
                                                  g.rounded.get(), &g.rounding_solver, 0, defer ? &st.rounding : nullptr},
                                                 &times);
        }
        if (in.coords) gpu::upload(*rec, *g.coords, *in.coords);
        compose_coords_gpu(*rec, *g.labels, flags, rounded_any ? g.rounded.get() : nullptr,
                           in.coords ? g.coords.get() : nullptr, *g.uv);
        stages.finish("rounding", rec->passes_recorded());

        if (in.gradient.width() != 0) {
            stages.start("gradients", rec->passes_recorded());
            if (!reuse_gradient) {
                // The labels' own colours where no stop reaches, then the solve on top.
                gpu::upload(*rec, *g.gradient, gradient_base(in.layers, labels_, in.gradient, ImageF(w, h, 3, 0.0f)));
                (void)ops::solve_laplace_gpu(in.gradient, in.gradient_params, *rec,
                                             {nullptr, nullptr, g.gradient.get(), &g.gradient_solver}, &times);
            }
            rec->copy(g.gradient->buffer(), 0, g.base->buffer(), 0, g.base->buffer().size());
            stages.finish("gradients", rec->passes_recorded());
        } else {
            rec->fill(g.base->buffer(), 0);
        }
    }

    stages.start("composite", rec->passes_recorded());
    if (!resident)
        for (std::size_t l = 0; l < labels_.size(); ++l)
            if (g.textures[l])
                ops::sample_texture_gpu(
                    *rec, *g.textures[l], *g.uv, *g.labels, static_cast<int>(l),
                    ops::Affine2::placement(labels_[l].scale, labels_[l].rotation, labels_[l].offset), *g.base,
                    ops::label_bounds(labels, static_cast<int>(l)));
    const std::vector<float> table = label_table(in.styles);
    // The depth blur stands while the surface (so the depth) and the radius do.
    const bool blur = !plan.same_surface || g.blurred_radius != cp.occlusion_radius;
    composite_gpu(*rec, *g.ink, *g.labels, rec->constants(table), *g.base, *g.depth, *g.normals, *g.envmap,
                  cp.envmap != nullptr, cp, {*g.color, *g.shade, *g.ao, *g.base_out}, *g.blurred, blur);
    if (read_back_) {
        gpu::download(*rec, *g.color, out.color);
        gpu::download(*rec, *g.shade, out.shading);
        gpu::download(*rec, *g.ao, out.ao);
        gpu::download(*rec, *g.base_out, out.base);
    }
    if (!resident && read_back_) {
        if (!reuse_normals || g.normals_host.empty()) gpu::download(*rec, *g.normals, g.normals_host);
        gpu::download(*rec, *g.uv, g.uv_host);
    }
    g.blurred_radius = -1.0f;
    g.valid = false;  // until the submit succeeds
    const std::vector<gpu::PassTime> last = rec->submit();
    times.insert(times.end(), last.begin(), last.end());
    if (defer && !(st.normals.converged && st.rounding.converged)) {
        // A deferred solve stopped at its budget: the frame again, with solves that check back.
        stages.finish("composite", last.size());
        stages.attribute(last);
        defer_solves_ = false;
        try {
            render_gpu(in, plan, out, stages);
        } catch (...) {
            defer_solves_ = true;
            throw;
        }
        defer_solves_ = true;
        return;
    }
    g.blurred_radius = cp.occlusion_radius;
    g.valid = true;
    if (!resident) {
        g.nxy_valid = true;
        g.rounded_valid = rounded_any;
        if (rounding_built) g.rounding_domain_generation = g.surface_generation;
        g.gradient_valid = in.gradient.width() != 0;
        g.ink_host = in.ink;
        if (!read_back_) g.normals_host = g.uv_host = ImageF();
    }
    if (read_back_) {
        out.normals = g.normals_host;
        out.uv = g.uv_host;
    }
    stages.finish("composite", last.size());
    if (rec->submits() == 1) stages.attribute(last);
}

}  // namespace celkit::render
