// One frame of the TexToons look (sections 3.3 and 4), from a painted frame (line art + label pass):
// depth layers from the scene's constraints -> Lumo normals (Laplace solve) -> texture rounding
// (weighted Laplace solve) -> colour gradients (Laplace solve, only for labels with stops) -> textures
// sampled -> shading, ambient occlusion and line art composited.
// The solves run on exec's backend (GPU: multigrid; CPU: the direct reference). On the GPU the frame
// stays resident from the upload of its labels, depth and line art to the readback of its passes: the
// solves write into device images, the passes between them (render/surface_gpu.hpp) read them there,
// and texturing, depth blur and composite end the frame in one submit (the solves submit between
// their residual checks, reading back only their scalars).
//
// The renderer keeps the last frame's solutions: re-rendering the same frame (same key) with the same
// labels and depth reuses the normals, and a changed rounding strength warm-starts its solve from the
// last coordinates. On the GPU the passes and textures stay resident between renders, so changing
// light, ambient or occlusion costs one composite dispatch (and the depth blur) and its readback.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/ops/backend.hpp"
#include "celkit/ops/laplace.hpp"
#include "celkit/ops/texture_sample.hpp"

namespace celkit::render {

// The scene's images a render needs: one mip chain per label (empty unless a texture label) and the
// optional matcap. IoError / InvalidArgument naming the scene path of the file that cannot be read,
// e.g. `labels[2].texture: textures/cloth.png: no such file`.
struct SceneAssets {
    std::vector<ops::MipChain> textures;
    std::optional<ops::MipChain> envmap;
};
SceneAssets load_scene_assets(const Scene& scene);

// The layers a frame shows (the viewer's toggles; all on for `celkit render`). Off: colour labels
// white; texture labels their texture's mean colour, flat; shade 1; no rounding (strength 0); no
// occlusion (AO 1); no line art multiplied on.
struct Layers {
    bool color = true, texture = true, shading = true, rounding = true, occlusion = true, lines = true;
    bool operator==(const Layers&) const = default;
};

struct RenderSettings {
    Shading shading;
    Rounding rounding;
    Occlusion occlusion;
    double tolerance = 1e-5;  // relative residual (2-norm) of both solves
    Layers layers;
    static RenderSettings of(const Scene& scene) { return {scene.shading, scene.rounding, scene.occlusion, 1e-5, {}}; }
    bool operator==(const RenderSettings&) const = default;
};

struct FramePasses {
    ImageI32 labels;  // the label pass given
    ImageF depth;     // 1 channel: depth level, larger = nearer, paper 0
    ImageF normals;   // 3 channels: unit normals in shaded regions, 0 elsewhere
    ImageF uv;        // 2 channels: texture coordinates in pixels (rounded in textured regions; identity elsewhere)
    // Colours are scene-linear (Rec.709 primaries; core/color_space.hpp): encode for a PNG.
    ImageF base;      // 4 channels: flat colours / sampled textures, paper white
    ImageF shading;   // 3 channels: shade factor (linear)
    ImageF ao;        // 1 channel in [0, 1], 1 = unoccluded
    ImageF color;     // 3 channels: the frame
};

struct StageTime {
    std::string stage;
    double wall_ms = 0.0;  // host wall time of the stage
    double gpu_ms = -1.0;  // sum of its GPU pass timestamps (-1: CPU stage or no timestamps)
};

struct FrameStats {
    std::vector<StageTime> stages;
    ops::LaplaceReport normals, rounding;  // iterations 0 and converged when reused
    bool normals_reused = false, rounding_reused = false;
};

// The line art a frame composites: grey or RGB as given; grey+alpha or RGBA as luminance on white paper.
ImageF lineart_of(const ImageF& pixels);
// The same of an image file, in linear light (a PNG/JPEG scan decoded from sRGB: io::linear_pixels).
ImageF lineart_of(const io::LoadedImage& file);

// The last GPU render's resident passes (FrameRenderer::gpu_passes), valid until the next render.
struct GpuFramePasses {
    const gpu::GpuImage* color = nullptr;    // 3 channels
    const gpu::GpuImage* shading = nullptr;  // 3 channels
    const gpu::GpuImage* ao = nullptr;       // 1 channel
    const gpu::GpuImage* depth = nullptr;    // 1 channel
    const gpu::GpuImage* normals = nullptr;  // 3 channels
    const gpu::GpuImage* uv = nullptr;       // 2 channels
    const gpu::GpuImage* base = nullptr;     // 4 channels (color.png)
    const gpu::Buffer* labels = nullptr;     // int32 per pixel
};

class FrameRenderer {
public:
    FrameRenderer(std::vector<Label> labels, SceneAssets assets, const ops::Exec& exec);
    ~FrameRenderer();
    FrameRenderer(FrameRenderer&&) noexcept;

    // frame_key identifies the frame for warm starts (e.g. its index). lineart: 1-4 channels in [0, 1],
    // linear light (RGBA composited on white by the caller: lineart_of(LoadedImage)); labels: the label pass, lineart's size; depth: the
    // frame's depth constraints (InvalidArgument on contradictions). progress (optional) is told each
    // stage's name before it runs. coords (optional, 2 channels): per pixel of a textured region the
    // frame-1 pixel coordinates its texture comes from (the animation's carried coordinates); the
    // rounded coordinates are looked up in it (bilinear among pixels of the same label). Absent: the
    // identity (frame 1).
    FramePasses render(int frame_key, const ImageF& lineart, const ImageI32& labels,
                       const std::vector<DepthConstraint>& depth, const RenderSettings& settings,
                       FrameStats* stats = nullptr, const std::function<void(std::string_view)>& progress = {},
                       const ImageF* coords = nullptr);

    // GPU backend: whether render() reads the passes back into FramePasses (default true). Without,
    // FramePasses holds only the host-side labels and depth; the frame stays in gpu_passes().
    void set_read_back(bool read_back) { read_back_ = read_back; }
    // GPU backend: solve the normal and rounding problems on the host (Eigen's direct solves, as the
    // CPU backend does) and upload the solutions; every other pass stays on the device, so the passes
    // remain resident for re-shading. For devices where the host solves faster (a CPU implementation
    // of Vulkan: the viewer's choice, see its --solves). Default false.
    void set_host_solves(bool host) { host_solves_ = host; }
    // The passes of the last successful GPU render; all null on the CPU backend or before a render.
    GpuFramePasses gpu_passes() const;

    // What a render recomputes and the inputs its stages share (render/frame_plan.hpp).
    struct Plan;
    struct Inputs;
    class Stages;

private:
    void render_cpu(const Inputs& in, const Plan& plan, FramePasses& out, Stages& stages);  // frame_cpu.cpp
    void render_gpu(const Inputs& in, const Plan& plan, FramePasses& out, Stages& stages);  // frame_gpu.cpp

    bool read_back_ = true;
    bool host_solves_ = false;
    bool defer_solves_ = true;  // GPU: solves in the frame's one submit (off for a frame's second try)
    std::vector<Label> labels_;
    SceneAssets assets_;
    ops::Exec exec_;
    // Last frame, for reuse and warm starts.
    int key_ = -1;
    ImageI32 last_labels_;
    std::vector<DepthConstraint> last_depth_;
    ImageF last_nxy_, last_uv_, last_gradient_, last_coords_;
    float last_strength_ = -1.0f;
    struct GpuResident;
    std::unique_ptr<GpuResident> gpu_;
};

}  // namespace celkit::render
