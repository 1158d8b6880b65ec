// Region statistics (median colour, homogeneity) and classification (segment/classify.hpp).
#include <algorithm>
#include <set>
#include <cmath>
#include <string>

#include "celkit/segment/classify.hpp"

namespace celkit::segment {

namespace {

// Distinct significant peaks of one channel's samples (HomogeneityParams).
int significant_peaks(const std::vector<float>& values, const HomogeneityParams& p)
{
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    const int bins = static_cast<int>((*hi - *lo) / p.bin_width) + 3;  // a margin bin on each side
    std::vector<double> raw(static_cast<std::size_t>(bins), 0.0), hist(raw.size(), 0.0);
    for (float v : values) raw[static_cast<std::size_t>((v - *lo) / p.bin_width) + 1] += 1.0;
    for (int i = 0; i < bins; ++i)
        hist[i] = 0.5 * raw[i] + 0.25 * ((i > 0 ? raw[i - 1] : 0.0) + (i + 1 < bins ? raw[i + 1] : 0.0));
    const double min_mass = p.peak_mass * static_cast<double>(values.size());
    int peaks = 0;
    double last_peak = 0.0, valley = 0.0;  // height of the previous significant peak, lowest bin since
    for (int i = 0; i < bins; ++i) {
        valley = std::min(valley, hist[i]);
        const bool local_max = (i == 0 || hist[i] >= hist[i - 1]) && (i + 1 == bins || hist[i] > hist[i + 1]);
        if (!local_max) continue;
        const double mass = raw[i] + (i > 0 ? raw[i - 1] : 0.0) + (i + 1 < bins ? raw[i + 1] : 0.0);
        if (mass < min_mass) continue;
        if (peaks == 0 || valley <= p.valley * std::min(last_peak, hist[i])) {
            ++peaks;
            last_peak = hist[i];
        } else {
            last_peak = std::max(last_peak, hist[i]);  // the same peak, continued
        }
        valley = hist[i];
    }
    return peaks;
}

}  // namespace

const char* region_class_name(RegionClass c)
{
    return c == RegionClass::foreground ? "foreground" : "background";
}

std::vector<RegionStats> region_stats(const ImageI32& labels, int count, const ImageF& lab,
                                      const HomogeneityParams& params)
{
    const int w = labels.width(), h = labels.height();
    if (lab.width() != w || lab.height() != h || lab.channels() != 3)
        throw InvalidArgument("region_stats: the Lab image must match the label map");
    // Pixels grouped by region (counting sort), interior pixels first within each group.
    const std::int32_t* lab_of = labels.data().data();
    const std::size_t n = labels.plane_size();
    std::vector<std::uint8_t> inside(n, 0);
    std::vector<int> start(static_cast<std::size_t>(count) + 2, 0), interior(static_cast<std::size_t>(count) + 1, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * w + x;
            const std::int32_t l = lab_of[p];
            if (l <= 0) continue;
            if (l > count) throw InvalidArgument("region_stats: label " + std::to_string(l) + " over the count");
            ++start[l + 1];
            inside[p] = x > 0 && y > 0 && x + 1 < w && y + 1 < h && lab_of[p - 1] == l && lab_of[p + 1] == l &&
                        lab_of[p - w] == l && lab_of[p + w] == l;
            interior[l] += inside[p];
        }
    for (int l = 1; l <= count + 1; ++l) start[l] += start[l - 1];
    std::vector<int> order(static_cast<std::size_t>(start[count + 1]));
    std::vector<int> next_interior(start.begin(), start.end() - 1), next_rim(count + 1);
    for (int l = 1; l <= count; ++l) next_rim[l] = start[l] + interior[l];
    for (std::size_t p = 0; p < n; ++p) {
        const std::int32_t l = lab_of[p];
        if (l > 0)
            order[static_cast<std::size_t>(inside[p] ? next_interior[l]++ : next_rim[l]++)] = static_cast<int>(p);
    }
    std::vector<RegionStats> out(static_cast<std::size_t>(count));
    std::vector<float> values;
    for (int l = 1; l <= count; ++l) {
        RegionStats& s = out[l - 1];
        s.area = start[l + 1] - start[l];
        const int used = interior[l] > 0 ? interior[l] : s.area;
        for (int c = 0; c < 3; ++c) {
            values.clear();
            for (int i = start[l]; i < start[l] + used; ++i) values.push_back(lab.plane(c)[order[i]]);
            if (interior[l] >= params.min_samples && significant_peaks(values, params) >= 2) s.textured = true;
            const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
            std::nth_element(values.begin(), mid, values.end());
            s.median[c] = *mid;
        }
    }
    return out;
}

std::vector<bool> paper_regions(const ImageI32& labels, const std::vector<int>& cluster)
{
    const int w = labels.width(), h = labels.height();
    std::vector<long long> border_of_region(cluster.size() + 1, 0);
    auto count = [&](int x, int y) { ++border_of_region[static_cast<std::size_t>(labels.at(x, y))]; };
    for (int x = 0; x < w; ++x) count(x, 0), count(x, h - 1);
    for (int y = 1; y + 1 < h; ++y) count(0, y), count(w - 1, y);
    int clusters = 0;
    for (const int c : cluster) clusters = std::max(clusters, c + 1);
    std::vector<long long> border_of_cluster(static_cast<std::size_t>(clusters), 0);
    for (std::size_t i = 0; i < cluster.size(); ++i)
        border_of_cluster[static_cast<std::size_t>(cluster[i])] += border_of_region[i + 1];
    std::vector<bool> out(cluster.size(), false);
    if (clusters == 0) return out;
    const auto paper = std::max_element(border_of_cluster.begin(), border_of_cluster.end()) - border_of_cluster.begin();
    if (border_of_cluster[static_cast<std::size_t>(paper)] == 0) return out;  // only outline on the border
    for (std::size_t i = 0; i < cluster.size(); ++i)
        out[i] = cluster[i] == paper && border_of_region[i + 1] > 0;
    return out;
}

std::vector<bool> border_regions(const ImageI32& labels, int count)
{
    const int w = labels.width(), h = labels.height();
    std::vector<bool> out(static_cast<std::size_t>(std::max(count, 0)), false);
    auto mark = [&](int x, int y) {
        const std::int32_t l = labels.at(x, y);
        if (l > 0 && l <= count) out[static_cast<std::size_t>(l - 1)] = true;
    };
    for (int x = 0; x < w; ++x) mark(x, 0), mark(x, h - 1);
    for (int y = 0; y < h; ++y) mark(0, y), mark(w - 1, y);
    return out;
}

std::vector<RegionClass> classify_regions(const std::vector<RegionStats>& stats, long long image_area,
                                          const ClassifyParams& params, const std::vector<bool>& paper,
                                          const std::vector<bool>& border, const std::vector<int>& cluster)
{
    if (!paper.empty() && paper.size() != stats.size()) throw InvalidArgument("classify_regions: paper flags per region");
    if (!border.empty() && border.size() != stats.size()) throw InvalidArgument("classify_regions: border flags per region");
    if (!cluster.empty() && cluster.size() != stats.size()) throw InvalidArgument("classify_regions: a cluster per region");
    std::vector<RegionClass> out(stats.size());
    const double limit = params.background_area * static_cast<double>(image_area);
    // The colour clusters of what the frame's border shows behind the drawing: a textured region
    // enclosed by the drawing is background when it is of one of them (the scenery seen through a
    // hole), else part of the drawing (hair with its highlights, an iris with its glint).
    std::set<int> behind;
    for (std::size_t i = 0; i < stats.size(); ++i) {
        const bool is_paper = params.paper_from_border && !paper.empty() && paper[i];
        const bool large = stats[i].area > limit && (border.empty() || border[i]);
        const bool textured = stats[i].textured && (border.empty() || border[i]);
        if (large || textured || is_paper) {
            out[i] = RegionClass::background;
            if (!cluster.empty()) behind.insert(cluster[i]);
        } else {
            out[i] = RegionClass::foreground;
        }
    }
    for (std::size_t i = 0; i < stats.size(); ++i)
        if (out[i] == RegionClass::foreground && stats[i].textured && (cluster.empty() || behind.count(cluster[i])))
            out[i] = RegionClass::background;
    for (const auto& [id, c] : params.overrides) {
        if (id < 1 || id > static_cast<int>(stats.size()))
            throw InvalidArgument("class override: no region " + std::to_string(id) + " (regions are 1.." +
                                  std::to_string(stats.size()) + ")");
        out[id - 1] = c;
    }
    return out;
}

}  // namespace celkit::segment
