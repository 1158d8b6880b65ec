// Outline detection of cartoon segmentation (Sykora, Burianek, Zara: "Sketching Cartoons by Example",
// 2005, section 2.2; "Segmentation of Black and White Cartoons", 2003), on the dense grid of the 4x LoG
// (ops/log_filter.hpp, Huertas-Medioni sub-pixel accuracy).
//
// 1. fit_sigma: sigma of the LoG fitted to the outline thickness (criterion below).
// 2. outline_inputs: per dense pixel the upsampled intensity I, the LoG-negative mask (R < -threshold)
//    and the sharpened intensity S = I + R. Data-parallel: GPU backend (shaders/segment_outline_inputs.comp
//    after upsample4x and the LoG passes) with this CPU reference.
// 3. detect_outlines: adaptive flood fill (CPU: a queue walk over connected pixels is inherently
//    sequential). Each 4-connected component C of the mask is grown from its darkest pixel through C
//    while I <= T_C, T_C = median of I at the zero crossings of C (mask pixels with a 4-neighbour
//    outside the mask), so the threshold adapts to the outline's own contrast. C counts as an outline
//    when T_C - min I >= min_contrast and |C| >= min_area (rejects noise and faint texture).
// 4. authenticate_outlines: the fill repeated on the sharpened image. Sharpening darkens the outline
//    side of an edge and lightens the other, so a dark background across the zero crossing stays out.
//    Keyed by inverted sharpened intensity p = 1 - S, the fill from the same seeds stops at pixels with
//    p below the median p at the zero crossings reached by step 3; every pixel ever queued is outline.
//    A darkest-first priority queue and a FIFO queue the same set (a pixel is expanded iff it is
//    connected through the mask to a seed by pixels with p >= stop), so the FIFO is used: linear time.
#pragma once

#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/ops/backend.hpp"

namespace celkit::segment {

// Scale selection (Lindeberg): the scale-normalised LoG of a dark line of width w peaks at its centre
// at sigma = w / 2. fit_sigma evaluates the LoG at input resolution for each candidate; at every pixel
// whose most negative response over the candidates is below -min_response and is a minimum across
// rows or columns, strict on one side (a ridge: line centres), the candidate giving that response votes; the median
// vote is the sigma. No ridges (a blank page): `fallback`.
struct SigmaFitParams {
    // increasing, in input pixels
    std::vector<float> candidates{0.5f, 0.7f, 1.0f, 1.4f, 2.0f, 2.8f, 4.0f};
    float min_response = 0.1f;
    float fallback = 1.0f;
};
float fit_sigma(const ImageF& luminance, const SigmaFitParams& params, const ops::Exec& exec);

struct OutlineInputParams {
    float sigma = 1.0f;       // input pixels
    int supersample = 4;      // 4 (the paper) or 1 (huge images: 16x less memory and time)
    float threshold = 0.02f;  // LoG-negative: response < -threshold (above the noise of scanned art)
    int gpu_band_rows = 0;    // GPU: input rows per band (0 = as many as one storage binding holds)
};

// Dense grid: supersample * input size.
struct OutlineInputs {
    ImageF intensity;  // upsampled luminance I
    ImageF sharpened;  // S = I + R
    ImageU8 negative;  // 1 where R < -threshold
};
OutlineInputs outline_inputs_cpu(const ImageF& luminance, const OutlineInputParams& params);
OutlineInputs outline_inputs(const ImageF& luminance, const OutlineInputParams& params, const ops::Exec& exec);
// GPU form: rows [row0, row0 + rows) of the dense band images intensity and response (same shape) ->
// sharpened (width x rows) and mask (width x rows bytes, packed four per uint).
void sharpen_and_mask_gpu(gpu::Recorder& recorder, const gpu::GpuImage& intensity, const gpu::GpuImage& response,
                          int row0, int rows, const gpu::GpuImage& sharpened, const gpu::Buffer& mask, float threshold);

struct OutlineParams {
    float min_contrast = 0.1f;  // T_C - darkest intensity of a component, intensity units
    int min_area = 16;          // dense pixels of a component (one input pixel at 4x)
    bool authenticate = true;   // false: the detection fill is the result (for comparisons)
};

struct Outlines {
    ImageU8 mask;                // dense: 1 = outline
    std::vector<int> seeds;      // dense pixel index of each accepted component's darkest pixel
    float stop_priority = 0.0f;  // median 1 - S at the detected zero crossings (authentication)
};
// Step 3 (mask = detected outlines, seeds, stop_priority for step 4).
Outlines detect_outlines(const OutlineInputs& inputs, const OutlineParams& params);
// Step 4: replaces detected.mask with the authenticated outlines.
void authenticate_outlines(const OutlineInputs& inputs, Outlines& detected);

}  // namespace celkit::segment
