// FrameRenderer's CPU stages (render/frame.hpp): the reference, with Eigen's direct solves. The last
// frame's solutions are kept for reuse (same surface) and warm starts (same frame).
#include "celkit/render/gradient.hpp"
#include "celkit/render/normals.hpp"
#include "celkit/render/rounding.hpp"
#include "frame_plan.hpp"

namespace celkit::render {

void FrameRenderer::render_cpu(const Inputs& in, const Plan& plan, FramePasses& out, Stages& stages)
{
    FrameStats& stats = stages.stats();
    const ops::Exec exec = stages.exec();
    ops::LaplaceParams params = in.params;
    stages.start("normals");
    ImageF nxy;
    if (plan.same_surface && !last_nxy_.empty()) {
        nxy = last_nxy_;
        stats.normals_reused = true;
        stats.normals.converged = true;
    } else {
        params.initial = plan.same_frame && !last_nxy_.empty() ? &last_nxy_ : nullptr;
        ops::LaplaceResult r = ops::solve_laplace(normal_problem(in.layers, labels_), params, exec);
        nxy = std::move(r.solution);
        stats.normals = r.report;
    }
    out.normals = complete_normals(nxy, shaded_mask(in.layers, labels_));
    stages.finish("normals");

    stages.start("rounding");
    // Reuse before building the problem (its height scale needs a distance transform).
    const bool reuse_rounding = plan.same_surface && plan.same_strength && !last_uv_.empty();
    RoundingDomain domain = reuse_rounding ? RoundingDomain{} : rounding_domain(in.layers, labels_, plan.strength);
    const bool rounded_any = reuse_rounding || domain.problem.width() != 0;
    ImageF rounded = ops::identity_coords(in.width, in.height);
    if (reuse_rounding) {
        rounded = last_uv_;
        stats.rounding_reused = true;
        stats.rounding.converged = true;
    } else if (!rounded_any) {
        stats.rounding.converged = true;
    } else {
        domain.problem.weights = rounding_weights(domain, out.normals);
        // Cold: start from the flat coordinates (the solution at strength 0), which the rounded ones
        // stay close to; warm: from the last ones.
        const ImageF flat = ops::identity_coords(in.width, in.height);
        params.initial = plan.same_frame && last_uv_.width() == in.width ? &last_uv_ : &flat;
        ops::LaplaceResult r = ops::solve_laplace(domain.problem, params, exec);
        stats.rounding = r.report;
        // Outside the textured regions the solution is 0: the identity stays there.
        for (int c = 0; c < 2; ++c)
            for (std::size_t i = 0; i < domain.problem.kind.plane_size(); ++i)
                if (domain.problem.kind.data()[i] != static_cast<std::uint8_t>(ops::PixelKind::outside))
                    rounded.plane(c)[i] = r.solution.plane(c)[i];
    }
    out.uv = in.coords ? compose_coords(rounded, *in.coords, in.labels, labels_) : rounded;
    stages.finish("rounding");

    ImageF base = ImageF(in.width, in.height, 4, 0.0f);
    if (in.gradient.width() != 0) {
        stages.start("gradients");
        if (plan.same_surface && !last_gradient_.empty()) {
            base = last_gradient_;
        } else {
            base = gradient_base(in.layers, labels_, in.gradient,
                                 ops::solve_laplace(in.gradient, in.gradient_params, exec).solution);
        }
        stages.finish("gradients");
    }
    last_gradient_ = in.gradient.width() != 0 ? base : ImageF();

    stages.start("composite");
    for (std::size_t l = 0; l < labels_.size(); ++l)
        if (labels_[l].kind == LabelKind::texture)
            ops::sample_texture_cpu(assets_.textures[l], out.uv, in.labels, static_cast<int>(l),
                                    ops::Affine2::placement(labels_[l].scale, labels_[l].rotation, labels_[l].offset),
                                    base, ops::label_bounds(in.labels, static_cast<int>(l)));
    CompositeResult c = composite_cpu(in.ink, in.labels, in.styles, base, out.depth, out.normals, in.composite);
    out.base = std::move(c.base);
    out.shading = std::move(c.shading);
    out.ao = std::move(c.ao);
    out.color = std::move(c.color);
    stages.finish("composite");
    last_nxy_ = std::move(nxy);
    last_uv_ = rounded_any ? std::move(rounded) : ImageF();
}

}  // namespace celkit::render
