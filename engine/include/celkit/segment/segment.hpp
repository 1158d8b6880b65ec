// Cartoon segmentation (Sykora, Burianek, Zara, "Sketching Cartoons by Example", 2005, sections 2.2 and
// 2.3): outlines from the 4x LoG (segment/outline.hpp), regions between them (segment/regions.hpp),
// foreground/background classes (segment/classify.hpp) and clustered region colours
// (segment/colour.hpp). The backend runs the data-parallel steps (sigma fit LoGs, the dense outline
// inputs); fills, labelling, statistics and mean shift run on the CPU (see each header).
#pragma once

#include <functional>
#include <string_view>

#include <string>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/ops/backend.hpp"
#include "celkit/segment/classify.hpp"
#include "celkit/segment/colour.hpp"
#include "celkit/segment/colour_split.hpp"
#include "celkit/segment/outline.hpp"
#include "celkit/segment/regions.hpp"

namespace celkit::segment {

struct SegmentParams {
    float sigma = 0.0f;  // LoG sigma in input pixels; 0 = fit_sigma
    SigmaFitParams sigma_fit;
    int supersample = 4;
    float negative_threshold = 0.02f;  // OutlineInputParams::threshold
    OutlineParams outline;
    int min_region_area = 0;  // dense pixels; 0 = supersample^2 (one input pixel)
    StrokeCoreParams strokes;  // the dark cores of thick strokes join the outline
    ColourSplitParams colour_split;  // regions split along colour steps without a line
    ClassifyParams classify;
    MeanShiftParams colour;
};

struct Region {
    int area = 0;  // input pixels
    RegionClass region_class = RegionClass::foreground;
    int cluster = 0;                // index into Segmentation::palette
    std::array<float, 3> colour{};  // sRGB [0,1] of the cluster (equal for every region of a cluster)
    Lab median{};                   // the region's own median colour
    bool textured = false;
};

struct StageTime {
    std::string name;
    double ms;
};

struct Segmentation {
    float sigma = 0.0f;  // the sigma used (fitted or given)
    int supersample = 4;
    ImageI32 labels;              // input resolution: 0 outline, regions 1..regions.size()
    ImageI32 dense_labels;        // supersample x input resolution, same ids
    ImageU8 dense_outline;        // 1 = outline (authenticated, trimmed: dense_labels == 0)
    std::vector<Region> regions;  // index id - 1
    std::vector<Lab> palette;     // cluster modes
    std::vector<StageTime> times;
};

// Called with the name of each stage as it starts ("sigma fit", "outline detection", ...), for a
// progress display.
using Progress = std::function<void(std::string_view stage)>;

// image: 1-4 channels in [0,1] (grey, grey+alpha, RGB, RGBA; alpha over white paper).
Segmentation segment(const ImageF& image, const SegmentParams& params, const ops::Exec& exec,
                     const Progress& progress = {});

// Output products (celkit segment): flat colours with black outlines (input resolution, RGB), and the
// palette as JSON text: {"width", "height", "sigma", "supersample", "regions": [{"id", "color" [r,g,b]
// 0-255, "class", "area", "cluster"}]}.
ImageF render_preview(const Segmentation& s);
std::string palette_json(const Segmentation& s);

}  // namespace celkit::segment
