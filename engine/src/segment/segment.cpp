// The segmentation pipeline (segment/segment.hpp): stages in order, each timed.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "celkit/core/image_io.hpp"
#include "celkit/core/pixel_budget.hpp"
#include "celkit/segment/colour_split.hpp"
#include "celkit/segment/regions.hpp"
#include "celkit/segment/segment.hpp"

namespace celkit::segment {

namespace {

class Stopwatch {
public:
    explicit Stopwatch(std::vector<StageTime>& times) : times_(times) {}
    void lap(const char* name)
    {
        const auto now = std::chrono::steady_clock::now();
        times_.push_back({name, std::chrono::duration<double, std::milli>(now - last_).count()});
        last_ = now;
    }

private:
    std::vector<StageTime>& times_;
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

Segmentation segment(const ImageF& image, const SegmentParams& params, const ops::Exec& exec,
                     const Progress& progress)
{
    const auto starting = [&](std::string_view stage) {
        if (progress) progress(stage);
    };
    if (params.supersample != 1 && params.supersample != 4)
        throw InvalidArgument("segmentation supersample must be 1 or 4 (got " + std::to_string(params.supersample) +
                              ")");
    // NaN or infinite pixels (float images) have no colour to cluster nor a level to threshold.
    std::size_t bad = 0;
    for (const float v : image.data()) bad += !std::isfinite(v);
    if (bad > 0)
        throw InvalidArgument("segmentation needs finite pixel values: " + std::to_string(bad) + " of " +
                              std::to_string(image.data().size()) + " values are NaN or infinite");
    // The dense grid is the largest allocation: refuse before any.
    check_pixel_budget("segmentation", image.width(), image.height(), params.supersample,
                       params.supersample > 1 ? "use --supersample 1 (16x fewer) or raise it with --max-pixels"
                                              : std::string());
    Segmentation out;
    out.supersample = params.supersample;
    Stopwatch clock(out.times);
    starting("sigma fit");
    const ImageF luminance = io::to_luminance(image);
    out.sigma = params.sigma > 0.0f ? params.sigma : fit_sigma(luminance, params.sigma_fit, exec);
    clock.lap("sigma fit");
    starting("log4x, mask, sharpen");
    const OutlineInputs inputs =
        outline_inputs(luminance, {out.sigma, params.supersample, params.negative_threshold}, exec);
    clock.lap("log4x, mask, sharpen");
    starting("outline detection");
    Outlines outlines = detect_outlines(inputs, params.outline);
    clock.lap("outline detection");
    if (params.outline.authenticate) authenticate_outlines(inputs, outlines);
    clock.lap("authentication");
    starting("labelling, trimming");
    const int s2 = params.supersample * params.supersample;
    DenseRegions dense = label_regions(outlines.mask, params.min_region_area > 0 ? params.min_region_area : s2);
    // Ink level: the lower quartile of the outline's intensity (its cores; the median of the seeds let
    // a crowd of small faint components outvote the line network).
    std::vector<float> ink;
    for (std::size_t p = 0; p < outlines.mask.plane_size(); ++p)
        if (outlines.mask.data()[p]) ink.push_back(inputs.intensity.data()[p]);
    if (!ink.empty()) {
        std::nth_element(ink.begin(), ink.begin() + static_cast<std::ptrdiff_t>(ink.size() / 4), ink.end());
        // Paper: the light end of the drawing (the upper decile of its luminance).
        std::vector<float> light(luminance.data().begin(), luminance.data().end());
        const auto decile = light.begin() + static_cast<std::ptrdiff_t>((light.size() - 1) * 9 / 10);
        std::nth_element(light.begin(), decile, light.end());
        merge_stroke_cores(dense, inputs.intensity, ink[ink.size() / 4], *decile, params.supersample, params.strokes);
        // The LoG-negative band reaches ~3 sigma past a step edge (response below the threshold).
        const int reach =
            static_cast<int>(std::ceil(3.0f * out.sigma * static_cast<float>(params.supersample))) + params.supersample;
        trim_outlines(dense, inputs.intensity, ink[ink.size() / 4], reach);
    }
    Regions regions = downsample_regions(std::move(dense), params.supersample);
    clock.lap("labelling, trimming");
    starting("colour splitting");
    const ImageF lab = to_lab(image);
    split_colour_regions(regions, lab, params.supersample, params.colour_split);
    if (regions.count > 65535)
        throw InvalidArgument("segmentation found " + std::to_string(regions.count) +
                              " regions, more than a 16-bit label map holds");
    clock.lap("colour splitting");
    starting("colour clustering");
    const std::vector<RegionStats> stats =
        region_stats(regions.labels, regions.count, lab, params.classify.homogeneity);
    std::vector<Lab> points(stats.size());
    std::vector<float> weights(stats.size());
    for (std::size_t i = 0; i < stats.size(); ++i) {
        points[i] = stats[i].median;
        weights[i] = static_cast<float>(stats[i].area);
    }
    const Clusters clusters = mean_shift(points, weights, params.colour);
    clock.lap("colour clustering");
    starting("classification");
    // Paper by colour needs the clusters; the area and texture rules do not.
    const std::vector<RegionClass> classes =
        classify_regions(stats, static_cast<long long>(image.width()) * image.height(), params.classify,
                         paper_regions(regions.labels, clusters.of_point), border_regions(regions.labels, regions.count),
                         clusters.of_point);
    clock.lap("classification");
    out.regions.resize(stats.size());
    for (std::size_t i = 0; i < stats.size(); ++i) {
        Region& r = out.regions[i];
        r.area = stats[i].area;
        r.median = stats[i].median;
        r.textured = stats[i].textured;
        r.region_class = classes[i];
        r.cluster = clusters.of_point[i];
        r.colour = lab_to_srgb(clusters.modes[r.cluster]);
    }
    out.palette = clusters.modes;
    out.labels = std::move(regions.labels);
    out.dense_labels = std::move(regions.dense);
    out.dense_outline = ImageU8(out.dense_labels.width(), out.dense_labels.height(), 1);
    for (std::size_t p = 0; p < out.dense_outline.plane_size(); ++p)
        out.dense_outline.data()[p] = out.dense_labels.data()[p] == 0 ? 1 : 0;
    return out;
}

ImageF render_preview(const Segmentation& s)
{
    ImageF out(s.labels.width(), s.labels.height(), 3);
    for (std::size_t p = 0; p < s.labels.plane_size(); ++p) {
        const std::int32_t l = s.labels.data()[p];
        for (int c = 0; c < 3; ++c) out.plane(c)[p] = l > 0 ? s.regions[l - 1].colour[c] : 0.0f;
    }
    return out;
}

std::string palette_json(const Segmentation& s)
{
    nlohmann::ordered_json regions = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < s.regions.size(); ++i) {
        const Region& r = s.regions[i];
        nlohmann::ordered_json colour = nlohmann::ordered_json::array();
        for (float v : r.colour) colour.push_back(static_cast<int>(std::lround(v * 255.0f)));
        regions.push_back({{"id", i + 1},
                           {"color", colour},
                           {"class", region_class_name(r.region_class)},
                           {"area", r.area},
                           {"cluster", r.cluster}});
    }
    const nlohmann::ordered_json doc{{"width", s.labels.width()},
                                     {"height", s.labels.height()},
                                     {"sigma", s.sigma},
                                     {"supersample", s.supersample},
                                     {"regions", regions}};
    return doc.dump(2) + "\n";
}

}  // namespace celkit::segment
