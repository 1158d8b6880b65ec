// Composition of new drawings from fragments of existing cartoons (Sykora, Buriánek, Žára, "Sketching
// Cartoons by Example", 2005, section 2.7): each fragment is cut out of its source (segment/extract.hpp)
// and placed on a canvas by composition scribbles (compose/scribbles.hpp) or rigid tools; fragments
// later in the list lie on top.
//
// Modes:
//  - warp: the fragment follows the target scribble's positions and directions (Beier-Neely with the
//    corresponding chord pairs, ops/morph.hpp): along the scribble it stretches with it, across it
//    distances stay in pixels (non-uniform scaling).
//  - uniform (the paper's "uniform warp"): the fragment is first scaled uniformly about the source
//    scribble so that the scribble has the target's length, then warped: a short target shrinks the
//    fragment instead of squashing it. In the metamorphosis this is the perpendicular scale
//    (source length / target length).
//  - rigid: translate, rotate (degrees, clockwise on screen as in SVG, y down), scale, flip (upside
//    down) and mirror (left-right), about the centre of the fragment's bounding box in its source.
// Canvas coordinates are source pixel coordinates: a fragment whose scribbles coincide, or whose
// transform is the identity, stays where it was in its source.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "celkit/compose/scribbles.hpp"
#include "celkit/core/image.hpp"
#include "celkit/ops/backend.hpp"
#include "celkit/ops/morph.hpp"
#include "celkit/segment/select.hpp"
#include "celkit/vector/fit.hpp"

namespace celkit::compose {

enum class Mode { uniform, warp, rigid };

struct RigidTransform {
    std::array<float, 2> translate{0.0f, 0.0f};  // pixels
    float rotate = 0.0f;                         // degrees, clockwise on screen
    float scale = 1.0f;                          // > 0
    bool flip = false;                           // upside down
    bool mirror = false;                         // left-right
};

struct FragmentSpec {
    std::string source_name;         // as written in the file
    std::filesystem::path source;    // resolved against the composition's folder
    segment::Selection select;
    Mode mode = Mode::uniform;
    Strip scribble_source, scribble_target;  // warp and uniform
    RigidTransform transform;                // rigid
};

struct Composition {
    int width = 0, height = 0;
    std::array<float, 3> background{1.0f, 1.0f, 1.0f};
    std::vector<FragmentSpec> fragments;
};

// Composition files (JSON):
//   {"canvas": {"size": [w, h], "background": "#rrggbb"},
//    "fragments": [{"source": "cartoon.png", "select": {...as celkit extract...},
//                   "mode": "uniform" | "warp" | "rigid",
//                   "scribbles": {"source": [[x, y], ...], "target": [[x, y], ...]},   (uniform, warp)
//                   "transform": {"translate": [x, y], "rotate": deg, "scale": s,
//                                 "flip": bool, "mirror": bool}}, ...]}                (rigid, optional)
// canvas.background defaults to white, mode to uniform. Errors name the JSON path
// (core/json_read.hpp); unknown keys and keys of another mode are errors. load_composition prefixes
// the file name and checks that each source exists.
Composition parse_composition(std::string_view json_text, const std::filesystem::path& base_dir);
Composition load_composition(const std::filesystem::path& file);

// The file parse_composition reads back as `c` (celkit's canonical JSON writer, as for scenes: every
// fragment's mode written, keys of the other modes left out, sources as written in source_name).
std::string composition_to_json(const Composition& c);
// composition_to_json written through io::write_file_atomic.
void save_composition(const Composition& c, const std::filesystem::path& file);

struct ComposeParams {
    ops::MorphParams morph;
    CorrespondParams correspond;
    // Also the drawing as vectors (ComposeResult::svg): each fragment vectorized (vector/vectorize.hpp,
    // the selected regions and their outline) and its curves' control points moved by the warp's
    // forward map (ops/morph.hpp; curves split in halves first where the warp is not affine).
    bool svg = false;
    vector::FitParams fit;
    // Non-empty: the sources' segmentations are kept in this directory (segment/cache.hpp).
    std::filesystem::path segment_cache;
};

// What became of each fragment.
struct PlacedFragment {
    std::vector<int> regions;          // selected region ids of its source (after its selection's cuts)
    std::array<float, 4> bounds{};     // source bounding box x0, y0, x1, y1 (pixels, exclusive max)
    ops::InverseWarp warp;             // canvas -> source
    std::size_t source_index = 0;      // into ComposeResult::sources
};

struct ComposeResult {
    ImageF image;  // RGB over the background, canvas size
    ImageF alpha;  // 1 channel: coverage by the fragments (0 where only the background shows)
    std::vector<PlacedFragment> fragments;
    std::vector<std::filesystem::path> sources;  // distinct sources, in first use
    int sources_cached = 0;                      // of them, segmentations taken from segment_cache
    std::vector<std::string> warnings;           // segment_cache entries found invalid (and redone)
    std::string svg;                             // with ComposeParams::svg: SVG 1.1 of the drawing
};

// Loads, segments (segment/segment.hpp with `segment_params`, once per distinct source), selects and
// extracts each fragment and draws them in order; GPU: one submit for all morph passes.
// progress: each source's segmentation stages ("NAME: outline detection") and each fragment's
// extraction and warp ("fragments[i]: extracting", "fragments[i]: warping") as they start.
ComposeResult render_composition(const Composition& c, const segment::SegmentParams& segment_params,
                                 const ComposeParams& params, const ops::Exec& exec,
                                 const segment::Progress& progress = {});

// The canvas -> source map of a fragment (bounds: its source bounding box).
ops::InverseWarp fragment_warp(const FragmentSpec& f, const std::array<float, 4>& bounds, const ComposeParams& params);

}  // namespace celkit::compose
