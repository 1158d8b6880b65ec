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
//    while I <= T_C, T_C = median of I at the outer zero crossings of C (mask pixels with a brighter
//    4-neighbour outside the mask), so the threshold adapts to the outline's own contrast. Only outer
//    ones: a stroke wider than the LoG lobe, or a dark fill beside a light one, has a second zero
//    crossing inside the ink, and counting it drags T_C down to the ink (on real clipart the band
//    then fails min_contrast and a black hair region merges with its neighbours). C counts as an
//    outline when |C| >= min_area and its contrast Q_C - min I (Q_C: upper quartile of I at the outer
//    zero crossings; an ink line between a dark fill and a light one has only part of them on the
//    light side) is >= min_contrast, or >= min_dark_contrast and >= Q_C / 2: black ink beside a dark
//    brown fill has little absolute contrast but a large relative one, a faint texture the opposite
//    (rejects noise and faint texture).
// 4. authenticate_outlines: the fill repeated on the sharpened image. Sharpening darkens the outline
//    side of an edge and lightens the other, so a dark background across the zero crossing stays out.
//    Keyed by inverted sharpened intensity p = 1 - S, the fill from each seed (the component's
//    highest-p detected pixel) stops at pixels with p below its stop: the median p at the outer zero
//    crossings of its component, T_C's own sample on the sharpened image. (Per component: one global
//    median let the thin black lines on white, the majority, veto the outlines of grey or dark-fill
//    edges. All of C's zero crossings, not only those the step-3 fill reached: those are its darker
//    half, and their median stopped the fill inside black ink where R fades.) Every pixel ever
//    queued is outline.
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
// whose most negative response R over the candidates is below -min_response and is a minimum across
// rows or columns, strict on one side (a ridge: line centres), the candidate giving that response
// votes, if the luminance 1.5 sigma + 1 px away on both sides of it (across the same direction) is
// brighter by >= line_contrast * |R| (a line has paper on both sides; the peak |R| of a line is about
// half its contrast). The sigma is the `quantile` of the votes below the largest candidate; votes at
// the largest only bound the width from below and decide only when the others are fewer than
// min_measured of all. No ridges (a blank page): `fallback`. One width: sigma = w / 2.
// Why, on real clipart (outlines of 3 to 20 px in one drawing): without the two-sided test the dark
// side of every step edge (a black or dark brown fill beside a light one) voted, and its best
// response is the same at every scale, so it pushed the median to the largest candidate; and the
// thin outlines decide the segmentation (they close the small regions: eyes, gaps), while a thick
// one stays one outline at a smaller sigma (the negative band reaches ~3 sigma from each edge), so a
// low quantile, not the median of a distribution dominated by long thick silhouettes.
struct SigmaFitParams {
    // increasing, in input pixels
    std::vector<float> candidates{0.5f, 0.7f, 1.0f, 1.4f, 2.0f, 2.8f, 4.0f};
    float min_response = 0.1f;
    float line_contrast = 1.0f;
    float quantile = 0.25f;
    float min_measured = 0.1f;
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
    float min_contrast = 0.1f;          // Q_C - darkest intensity of a component, intensity units
    float min_dark_contrast = 0.05f;    // the same where it is also >= Q_C / 2
    int min_area = 16;                  // dense pixels of a component (one input pixel at 4x)
    float zero_crossing_step = 0.005f;  // outer zero crossing: the neighbour outside is brighter by more
    bool authenticate = true;           // false: the detection fill is the result (for comparisons)
};

struct Outlines {
    ImageU8 mask;  // dense: 1 = outline
    // Per accepted component: the dense pixel of lowest S in its detected outline (where
    // authentication starts; the darkest pixel, where detection starts, can lie where R ~ 0, inside
    // a black fill, and stop authentication before it starts).
    std::vector<int> seeds;
    std::vector<float> stops;    // per seed: median 1 - S at its component's outer zero crossings
    float stop_priority = 0.0f;  // median of the stops (a summary; authentication uses each seed's)
};
// Step 3 (mask = detected outlines, seeds and stops for step 4).
Outlines detect_outlines(const OutlineInputs& inputs, const OutlineParams& params);
// Step 4: replaces detected.mask with the authenticated outlines.
void authenticate_outlines(const OutlineInputs& inputs, Outlines& detected);

}  // namespace celkit::segment
