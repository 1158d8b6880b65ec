// Foreground / background classification of segmented regions (Sykora et al. 2005, section 2.3) and
// the per-region colour statistics it shares with the colour clustering. CPU: per-region histograms.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/segment/colour.hpp"

namespace celkit::segment {

enum class RegionClass : std::uint8_t { background = 0, foreground = 1 };
const char* region_class_name(RegionClass c);  // "background" | "foreground"

// Homogeneity test: the region's interior pixels (all four neighbours in the region: anti-aliased
// outline fringes stay out) are histogrammed per Lab channel in bins of bin_width; after a [1 2 1]
// smoothing, a peak is a local maximum holding >= peak_mass of the samples in its bin and the two
// beside it, and two peaks are distinct when the histogram between them dips to valley * the lower
// one (0.75: the soft transitions between the tones of a texture fill the valley). Two or more distinct peaks in any
// channel: textured. Fewer than min_samples interior pixels: homogeneous (too little evidence).
struct HomogeneityParams {
    float bin_width = 4.0f;  // Lab units: noise of ~2 delta E spreads over a bin or two
    float peak_mass = 0.1f;
    float valley = 0.75f;
    int min_samples = 32;
};

struct RegionStats {
    int area = 0;  // input pixels
    Lab median{};  // per-channel median of the interior pixels (all pixels when none is interior)
    bool textured = false;
};
// One entry per region id 1..count (index id - 1).
std::vector<RegionStats> region_stats(const ImageI32& labels, int count, const ImageF& lab,
                                      const HomogeneityParams& params);

// Background is the page and what lies behind the drawing (Sykora et al. 2005, section 2.3): textured
// regions, the paper (below), and regions larger than background_area * image area that touch the image
// border (a wall or a sky the character stands before; 0.25). A region enclosed by outline, not touching
// the border, is part of the drawing however large: a seal's body that fills half the frame stays
// foreground. A textured region enclosed by the drawing is background when its colour cluster is one of
// the background's along the border (the textured scenery seen through a hole), else part of the
// drawing (hair drawn with highlights, an iris with its glint). Everything else is foreground.
// overrides (region id -> class) win over every rule.
//
// Paper: a character drawn on plain paper often cuts the paper into several regions, each under the
// area limit (the paper left and right of a head whose hair reaches the top edge). The colour cluster
// that holds the most pixels along the image border is the paper's colour; its regions that touch the
// border are background (paper_from_border). Same-coloured regions inside the drawing (eye whites, a
// collar) do not touch the border and stay foreground.
struct ClassifyParams {
    float background_area = 0.25f;
    bool paper_from_border = true;
    HomogeneityParams homogeneity;
    std::map<int, RegionClass> overrides;
};
// labels: input resolution, 0 outline; cluster: per region (index id - 1) its colour cluster. Per region:
// whether it is paper by the rule above.
std::vector<bool> paper_regions(const ImageI32& labels, const std::vector<int>& cluster);
// Per region (index id - 1): whether it has a pixel on the image border.
std::vector<bool> border_regions(const ImageI32& labels, int count);
// paper, border, cluster: per region (paper may be empty: none; border empty: every region may be
// background by area or texture, the rules without the border test; cluster empty: every textured
// region is background).
std::vector<RegionClass> classify_regions(const std::vector<RegionStats>& stats, long long image_area,
                                          const ClassifyParams& params, const std::vector<bool>& paper = {},
                                          const std::vector<bool>& border = {}, const std::vector<int>& cluster = {});

}  // namespace celkit::segment
