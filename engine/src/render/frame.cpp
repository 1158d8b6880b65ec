// FrameRenderer (render/frame.hpp): the stages every backend shares (depth layers, the gradient
// problem, styles and compositing parameters), the reuse plan decided once per render, and the state
// kept for the next render. The stages themselves: frame_cpu.cpp (the reference) and frame_gpu.cpp.
#include "celkit/render/frame.hpp"

#include <algorithm>

#include "celkit/core/image_io.hpp"
#include "celkit/render/gradient.hpp"
#include "frame_plan.hpp"

namespace celkit::render {

namespace {

ops::MipChain read_chain(const std::filesystem::path& file, const std::string& json_path)
{
    try {
        return ops::build_mip_chain(io::linear_pixels(io::read_image(file)));  // mips filtered in linear light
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

template <typename T>
bool same(const Image<T>* a, const Image<T>& b)
{
    return a ? std::equal(a->data().begin(), a->data().end(), b.data().begin(), b.data().end()) : b.empty();
}

}  // namespace

void FrameRenderer::Stages::finish(const char* name, std::size_t recorded)
{
    const double wall = std::chrono::duration<double, std::milli>(Clock::now() - t0_).count();
    stats_.stages.push_back({name, wall, exec_.backend == ops::Backend::gpu ? gpu_sum(times_) : -1.0});
    if (exec_.pass_times) exec_.pass_times->insert(exec_.pass_times->end(), times_.begin(), times_.end());
    times_.clear();
    if (first_ != kNone && recorded != kNone && recorded >= first_)
        marks_.push_back({stats_.stages.size() - 1, first_, recorded});
    first_ = kNone;
}

void FrameRenderer::Stages::attribute(const std::vector<gpu::PassTime>& one_submit)
{
    for (const Mark& m : marks_) {
        const auto from = one_submit.begin() + static_cast<std::ptrdiff_t>(std::min(m.first, one_submit.size()));
        const auto to = one_submit.begin() + static_cast<std::ptrdiff_t>(std::min(m.last, one_submit.size()));
        stats_.stages[m.stage].gpu_ms = gpu_sum(std::vector<gpu::PassTime>(from, to));
    }
    marks_.clear();
}

ImageF lineart_of(const ImageF& pixels)
{
    if (pixels.channels() == 1 || pixels.channels() == 3) return pixels;
    return io::to_luminance(pixels);
}

ImageF lineart_of(const io::LoadedImage& file)
{
    return lineart_of(io::linear_pixels(file));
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

FramePasses FrameRenderer::render(int frame_key, const ImageF& lineart, const ImageI32& labels,
                                  const std::vector<DepthConstraint>& depth, const RenderSettings& settings,
                                  FrameStats* stats, const std::function<void(std::string_view)>& progress,
                                  const ImageF* coords)
{
    if (coords && (coords->width() != labels.width() || coords->height() != labels.height() || coords->channels() != 2))
        throw InvalidArgument("render: the coordinate map must have 2 channels and the frame's size");
    const int w = labels.width(), h = labels.height();
    if (lineart.width() != w || lineart.height() != h)
        throw InvalidArgument("render: the label pass must match the frame's size");
    FrameStats local;
    FrameStats& st = stats ? *stats : local;
    st = {};
    Stages stages(st, exec_, progress);

    const Layers& layers_on = settings.layers;
    Plan plan;
    plan.same_frame = frame_key == key_ && last_labels_.width() == w && last_labels_.height() == h;
    plan.same_surface = plan.same_frame && last_depth_ == depth && same(coords, last_coords_) &&
                        std::equal(labels.data().begin(), labels.data().end(), last_labels_.data().begin());
    plan.strength = layers_on.rounding ? settings.rounding.strength : 0.0f;
    plan.same_strength = plan.strength == last_strength_;

    FramePasses out;
    out.labels = labels;
    stages.start("depth");
    Inputs in{frame_key, w,  h, lineart_of(lineart), labels, coords, resolve_depth(labels, labels_, depth), {}, {},
              {},        {}, {}};
    out.depth = depth_map(in.layers);
    // The gradient problem checks its stops: build it before any work so a bad stop leaves nothing done.
    in.gradient = gradient_problem(in.layers, labels_);
    stages.finish("depth");

    in.params.tolerance = settings.tolerance;
    // Stops are single pixels, so the gradient system is ill-conditioned (a small residual can still
    // leave a visible colour error): its solve runs 100x tighter than the others (mixed precision on the GPU).
    in.gradient_params = in.params;
    in.gradient_params.tolerance = settings.tolerance * 0.01;
    in.styles = label_styles(labels_);
    for (std::size_t l = 0; l < labels_.size(); ++l) {
        LabelStyle& s = in.styles[l];
        if (labels_[l].kind == LabelKind::color && !layers_on.color) s = {1, {1.0f, 1.0f, 1.0f}};
        if (labels_[l].kind == LabelKind::texture && !layers_on.texture) {
            const ImageF& mean = assets_.textures[l].levels.back();  // the 1x1 level
            s = {1, {mean.at(0, 0, 0), mean.at(0, 0, 1), mean.at(0, 0, 2)}};
        }
    }
    CompositeParams& cp = in.composite;
    cp.light = settings.shading.light;
    cp.ambient = settings.shading.ambient;
    cp.occlusion_radius = settings.occlusion.radius;
    cp.occlusion_strength = layers_on.occlusion ? settings.occlusion.strength : 0.0f;
    cp.shading = layers_on.shading;
    cp.lines = layers_on.lines;
    cp.envmap = assets_.envmap ? &*assets_.envmap : nullptr;

    if (exec_.backend == ops::Backend::cpu)
        render_cpu(in, plan, out, stages);
    else
        render_gpu(in, plan, out, stages);

    key_ = frame_key;
    last_labels_ = labels;
    last_depth_ = depth;
    last_strength_ = plan.strength;
    last_coords_ = coords ? *coords : ImageF();
    return out;
}

}  // namespace celkit::render
