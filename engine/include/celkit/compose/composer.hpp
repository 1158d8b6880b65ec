// A composition's sources and fragments held between renders (compose/composition.hpp): each source is
// read and segmented once, each fragment's selection and extraction computed once per (source,
// selection); a render after that only warps and draws. render_composition is one Composer's render;
// the viewer's composition mode keeps one for the whole session, so an edited target scribble or
// transform costs the warps alone, and both give the same pixels.
//
// A render also keeps the canvas under its top fragment: the next render with the same fragments
// under a changed top one draws the top one alone.
//
// Not thread-safe: one thread at a time (the viewer's composition worker). What it hands out
// (shared_ptr<const ...>) stays valid and unchanged after it is forgotten.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "celkit/compose/composition.hpp"
#include "celkit/gpu/gpu_image.hpp"
#include "celkit/segment/extract.hpp"

namespace celkit::compose {

class Composer {
public:
    struct Source {
        std::filesystem::path path;
        ImageF image;                // as segmented (linear, 1-4 channels)
        segment::Segmentation seg;
        bool from_cache = false;     // the segmentation came from ComposeParams::segment_cache
    };
    struct Extracted {
        std::shared_ptr<const Source> source;
        std::optional<segment::Segmentation> cut;  // the source's segmentation after the selection's cuts
        std::vector<int> regions;                  // selected region ids (of `segmentation()`)
        segment::Fragment fragment;
        std::array<float, 4> bounds{};             // source bounding box x0, y0, x1, y1 (pixels, exclusive max)
        // The dense fragment image of `bounds` (premultiplied RGBA), made by the first render that draws
        // it (a selection shown is not drawn yet): on the host, or on the device for the GPU backend
        // (uploaded once, then held there). Only the Composer's thread touches them.
        mutable std::shared_ptr<const ImageF> crop;
        mutable std::shared_ptr<gpu::GpuImage> gpu_crop;
        const segment::Segmentation& segmentation() const { return cut ? *cut : source->seg; }
    };

    Composer(const segment::SegmentParams& segment_params, const ComposeParams& params, const ops::Exec& exec);

    // The source, read and segmented on first use; progress: "NAME: stage". InvalidArgument names the file.
    std::shared_ptr<const Source> source(const std::filesystem::path& file, const segment::Progress& progress = {});
    // Whether `file` is held already (no segmentation to wait for).
    bool has_source(const std::filesystem::path& file) const { return sources_.count(file) > 0; }
    // The fragment's selection and extraction; InvalidArgument from the selection as select_regions says it.
    std::shared_ptr<const Extracted> extract(const FragmentSpec& spec, const segment::Progress& progress = {});
    // The whole composition (compose/composition.hpp render_composition); svg as ComposeParams::svg.
    ComposeResult render(const Composition& c, bool svg, const segment::Progress& progress = {});

    // segment_cache entries found invalid (and redone) so far.
    const std::vector<std::string>& warnings() const { return warnings_; }

private:
    std::shared_ptr<const Source> segment_source(const std::filesystem::path& file, ImageF image,
                                                 const segment::Progress& progress);
    // `path`: the fragment's JSON path in the messages and progress ("" for extract()).
    std::shared_ptr<const Extracted> extract_at(const FragmentSpec& spec, const std::string& path,
                                                const segment::Progress& progress);

    segment::SegmentParams segment_params_;
    ComposeParams params_;
    ops::Exec exec_;
    std::map<std::filesystem::path, std::shared_ptr<const Source>> sources_;
    // Extractions by their key (source path and selection); the ones a render did not use are
    // forgotten once there are more than kKeep.
    static constexpr std::size_t kKeep = 4;
    std::map<std::string, std::shared_ptr<const Extracted>> extracted_;
    std::vector<std::string> warnings_;
    // The canvas after all but the top fragment of the last render (host or device), with those
    // fragments' keys; a render whose bottom fragments are the same starts from it (the viewer's draft
    // lies on top). The same operations in the same order: the same bits as drawing them again.
    std::vector<std::string> under_keys_;
    ImageF under_canvas_;
    std::unique_ptr<gpu::GpuImage> under_gpu_;
};

}  // namespace celkit::compose
