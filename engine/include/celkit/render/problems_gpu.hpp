// The render's Laplace problems built on the device, from the frame's resident labels and its depth
// layers, so a GPU frame builds and uploads no problem on the host. Each mirrors its CPU reference
// followed by the gauge (ops/laplace.hpp apply_gauge): the kinds and weights are the same, the values
// agree to float rounding. The host keeps only what is per region or per frame: the region table and
// the problems' bounding boxes.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/recorder.hpp"
#include "celkit/render/depth.hpp"

namespace celkit::render {

// The depth layers on the device (per pixel its region, per region its group and level) and the
// builders' scratch. upload() records the region image and table; the builders record their passes.
class GpuProblemBuilder {
public:
    explicit GpuProblemBuilder(gpu::Context& context);
    // The layers of the frame the next builds are for; `labels` and `flags` (surface_flags()) are
    // the frame's resident label image (int32 per pixel) and label flags.
    void upload(gpu::Recorder& rec, const DepthLayers& layers);

    // normal_problem() gauged without an initial guess (anchors at 0): kinds (PixelKind bytes, 4 per
    // word), unit weights (2 channels) and values (2 channels).
    void normal_problem(gpu::Recorder& rec, const gpu::Buffer& labels, const gpu::Buffer& flags,
                        const gpu::Buffer& kinds, const gpu::GpuImage& weights, const gpu::GpuImage& values);

    // rounding_domain() at `strength`, gauged with the identity coordinates as the initial guess:
    // kinds, values (the identity coordinates) and scale (strength * the region's inradius, 1 channel,
    // through the GPU exact distance transform). The weights come from rounding_weights_gpu().
    void rounding_problem(gpu::Recorder& rec, const gpu::Buffer& labels, const gpu::Buffer& flags, float strength,
                          const gpu::Buffer& kinds, const gpu::GpuImage& values, const gpu::GpuImage& scale);

    // The scale of the last rounding_problem() at another strength: its domain (kinds, values, the
    // regions' inradius) stands while the layers do.
    void rounding_scale(gpu::Recorder& rec, float strength, const gpu::Buffer& kinds, const gpu::GpuImage& scale);

private:
    void anchor(gpu::Recorder& rec, int mode, float strength, const gpu::Buffer& kinds, const gpu::Buffer& scale);
    // Refuses a builder with no layers, and a per-pixel image of another size or channel count.
    void check(const gpu::GpuImage& image, int channels, const char* what) const;
    // A problem's first pass: no region has its Dirichlet value or first pixel yet.
    void clear_regions(gpu::Recorder& rec);

    gpu::Context& context_;
    int width_ = 0, height_ = 0, regions_ = 0;
    gpu::Buffer region_, table_, keys_, dirichlet_, first_, radius_, rim_, args_, features_;
    std::unique_ptr<gpu::GpuImage> distance_;
};

// The bounding box of the pixels whose label is shaded (`textured` false) or a texture label
// (`textured` true), as {x0, y0, width, height}; width 0 when there is none.
std::array<int, 4> label_box(const ImageI32& labels, const std::vector<Label>& scene_labels, bool textured);

}  // namespace celkit::render
