// Texture sampling of one region (TexToons, Sykora et al. 2011, step 5 of issue 6): at the pixels of
// one label, the region's texture sampled through its texture-coordinate map with bilinear filtering,
// trilinear (linear between mip levels) where the map minifies.
//
// Conventions shared by both backends:
// - Texture coordinates are level-0 texel units with the pixel-centre convention (texel i covers
//   [i, i+1), its centre is i + 0.5); an affine map takes the coordinate map to them, so a label's
//   scale, rotation and offset need no second coordinate map. Addressing repeats in both axes.
// - Textures are linear values (no sRGB decoding, as paint/flat.cpp), stored as 8-bit RGBA: every
//   level of the mip chain is quantised to k/255, the texels the GPU's R8G8B8A8_UNORM image holds.
// - The level of detail is computed, not left to the sampler: per pixel, the screen-space derivatives
//   dT/dx, dT/dy of the texel coordinates by a forward difference to the right / lower neighbour, the
//   backward difference where that neighbour is outside the image or of another label, zero where
//   neither neighbour has the label; rho = max(|dT/dx|, |dT/dy|), lod = clamp(log2 rho, 0, levels - 1).
// - Level k (max(1, W >> k) x max(1, H >> k)) is sampled as Vulkan does: normalised s = T / W (level-0
//   size), u = s * W_k - 1/2, bilinear between floor(u) and floor(u) + 1 wrapped; trilinear = lerp of
//   levels floor(lod) and floor(lod) + 1 (clamped to the last) by fract(lod).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/gpu/memory.hpp"
#include "celkit/ops/backend.hpp"

namespace celkit::ops {

// A texture's mip chain: RGBA levels (4 channels, planar), level 0 the texture itself, each next level
// max(1, floor(n / 2)) per axis down to 1 x 1, values multiples of 1/255.
struct MipChain {
    std::vector<ImageF> levels;

    int width() const { return levels.empty() ? 0 : levels.front().width(); }
    int height() const { return levels.empty() ? 0 : levels.front().height(); }
    int level_count() const { return static_cast<int>(levels.size()); }
};

// 1 channel: grey (alpha 1); 2: grey + alpha; 3: RGB (alpha 1); 4: RGBA. Values clamped to [0, 1].
// Level k + 1 is the area average of level k (unquantised): output texel i covers input texels
// [i n / m, (i + 1) n / m), a 2-tap box for even n, 3 taps with a partial weight at the ends for odd n
// (so the mean is kept and no row or column is dropped); then each level is quantised.
MipChain build_mip_chain(const ImageF& texture);

// Identity texture coordinates: the pixel centres (x + 0.5, y + 0.5), 2 channels (frame 1's coordinates
// in the animation chain, and flat regions' in the render).
ImageF identity_coords(int width, int height);

// Coordinate map -> level-0 texel coordinates: texel = (m[0] x + m[1] y + m[2], m[3] x + m[4] y + m[5]).
struct Affine2 {
    std::array<float, 6> m{1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f};

    static Affine2 identity() { return {}; }
    static Affine2 scaling(float s) { return {{s, 0.0f, 0.0f, 0.0f, s, 0.0f}}; }
    // A texture placed at `offset`, rotated by `rotation_degrees` and scaled by `scale` (texels per
    // coordinate unit 1 / scale): the inverse of that placement, the label mapping of paint/flat.cpp
    // when the coordinate map holds pixel centres.
    static Affine2 placement(float scale, float rotation_degrees, std::array<float, 2> offset);
};

// A rectangle of pixels: x .. x + width - 1, y .. y + height - 1.
struct PixelRect {
    int x = 0, y = 0, width = 0, height = 0;
    bool empty() const { return width <= 0 || height <= 0; }
    // The part inside a width x height image (empty if none).
    PixelRect clipped(int image_width, int image_height) const;
};

// The bounding box of the pixels of `label` (empty when there are none).
PixelRect label_bounds(const ImageI32& labels, int label);

// CPU reference. coords: 2 channels; labels: 1 channel of the same size; rgba_out: 4 channels of that
// size (an empty image is allocated, zero). Writes RGBA at the pixels whose label is `label` inside
// `region` (default: the whole image; clipped to it), leaves every other pixel untouched. The region
// only limits what is written: differences for the level of detail still reach neighbours outside it.
void sample_texture_cpu(const MipChain& texture, const ImageF& coords, const ImageI32& labels, int label,
                        const Affine2& map, ImageF& rgba_out, std::optional<PixelRect> region = std::nullopt);

// Pieces of the reference, for tests and callers that need them: the level of detail at pixel (x, y)
// (of label labels(x, y)) and one trilinear sample at level-0 texel coordinates (tx, ty).
float texture_lod(const MipChain& texture, const ImageF& coords, const ImageI32& labels, const Affine2& map, int x,
                  int y);
std::array<float, 4> sample_trilinear(const MipChain& texture, float tx, float ty, float lod);

// A mip chain resident on the GPU: an R8G8B8A8_UNORM image with every level and its repeat, trilinear
// sampler. The constructor records the one upload of all levels into `recorder`: sample with it in
// dispatches recorded after that, keep it alive until they have been submitted.
class GpuTexture {
public:
    GpuTexture(gpu::Recorder& recorder, const MipChain& chain);

    int width() const { return static_cast<int>(image_.width()); }
    int height() const { return static_cast<int>(image_.height()); }
    int level_count() const { return static_cast<int>(image_.mip_levels()); }
    gpu::Image2D& image() { return image_; }
    const gpu::Sampler& sampler() const { return sampler_; }

private:
    gpu::Image2D image_;
    gpu::Sampler sampler_;
};

// GPU path: one dispatch over `region` (as in the CPU reference). coords: 2 channels; labels: one int32
// per pixel (coords' size, row-major); rgba_out: 4 channels of coords' size, written at the pixels of
// `label` only. Pass the label's bounds when known: the dispatch costs its area whatever the label
// covers (lavapipe runs every instruction under the lane mask, even where no lane is active). Non-const
// texture: the recorder keeps the image's layout state.
void sample_texture_gpu(gpu::Recorder& recorder, GpuTexture& texture, const gpu::GpuImage& coords,
                        const gpu::Buffer& labels, int label, const Affine2& map, const gpu::GpuImage& rgba_out,
                        std::optional<PixelRect> region = std::nullopt);

// Either backend, host images in and out (on the GPU: uploads, one dispatch over the label's bounds,
// one submit, one readback). Returns rgba_in (4 channels, coords' size) with the pixels of `label`
// sampled.
ImageF sample_texture(const MipChain& texture, const ImageF& coords, const ImageI32& labels, int label,
                      const Affine2& map, const ImageF& rgba_in, const Exec& exec);

}  // namespace celkit::ops
