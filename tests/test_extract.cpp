// Fragment selection and extraction (segment/select.hpp, segment/extract.hpp) on the generated cartoon
// of tools/segment_cartoon.hpp, whose shapes and outline widths are known: each selection form picks the
// intended regions (sloppy curves included), the fragment keeps the whole outline around the selection
// and none of a neighbour's fill, CPU and GPU distance fields give the same fragment, and
// `celkit extract` writes it (or fails cleanly).
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/segment/cut.hpp"
#include "celkit/segment/extract.hpp"
#include "celkit/segment/select.hpp"
#include "cli_test_util.hpp"
#include "gpu_test.hpp"
#include "segment_test_util.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;
using segment::Selection;

// Shape indices of default_cartoon_shapes() (ids = index + 1).
enum Shape { body = 1, eye_left, eye_right, pupil_left, pupil_right, shirt, ball, box, hole };

struct Cartoon {
    sample::CartoonArt art;
    segment::Segmentation seg;
    std::vector<TruthRegion> truth;
    int segment_of(int shape) const
    {
        int best = 0, area = 0;
        for (const TruthRegion& r : truth)
            if (r.shape == shape && r.area > area) area = r.area, best = r.segment;
        return best;
    }
    std::vector<int> segments_of(std::initializer_list<int> shapes) const
    {
        std::vector<int> ids;
        for (int s : shapes) ids.push_back(segment_of(s));
        std::sort(ids.begin(), ids.end());
        return ids;
    }
};

const Cartoon& cartoon()
{
    static const Cartoon made = [] {
        Cartoon c{sample::make_cartoon({}, sample::default_cartoon_shapes()), {}, {}};
        c.seg = segment::segment(c.art.image, {}, ops::Exec::cpu());
        c.truth = match_regions(c.art, c.seg.labels);
        return c;
    }();
    return made;
}

// Signed distance in pixels to the boundary of shape `index` (negative inside), as the generator draws it.
float shape_distance(const sample::CartoonShape& s, int w, int h, float px, float py)
{
    const float ux = px - s.cx * float(w), uy = py - s.cy * float(h), rx = s.rx * float(w), ry = s.ry * float(h);
    if (s.box) return std::max(std::abs(ux) - rx, std::abs(uy) - ry);
    const float f = std::hypot(ux / rx, uy / ry);
    const float g = std::hypot(ux / (rx * rx), uy / (ry * ry)) / std::max(f, 1e-6f);
    return (f - 1.0f) / std::max(g, 1e-6f);
}

Selection parse(const char* text)
{
    return segment::parse_selection(text);
}

TEST(SelectionFile, ParsesEveryForm)
{
    const Selection s = parse(R"({"points": [[1, 2.5]], "scribbles": [[[0, 0], [3, 4]], [[5, 5]]],
                                   "curve": [[0, 0], [10, 0], [10, 10]], "closed": true})");
    ASSERT_EQ(s.points.size(), 1u);
    EXPECT_EQ(s.points[0][1], 2.5f);
    ASSERT_EQ(s.scribbles.size(), 2u);
    EXPECT_EQ(s.scribbles[0][1][0], 3.0f);
    EXPECT_EQ(s.curve.size(), 3u);
    EXPECT_TRUE(s.closed);
    EXPECT_FALSE(parse(R"({"curve": [[0, 0], [1, 1]]})").closed);
}

TEST(SelectionFile, RejectsMalformedSelectionsNamingThePath)
{
    auto message = [](const char* text) {
        try {
            segment::parse_selection(text);
        } catch (const InvalidArgument& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_EQ(message(R"({"point": [[1, 2]]})").rfind("point: unknown key", 0), 0u) << message(R"({"point": [[1, 2]]})");
    EXPECT_NE(message(R"({"points": [[1, "2"]]})").find("points[0][1]: expected a number"), std::string::npos);
    EXPECT_NE(message(R"({"points": [[1, 2, 3]]})").find("points[0]: expected [x, y]"), std::string::npos);
    EXPECT_NE(message(R"({"scribbles": [[]]})").find("scribbles[0]: needs at least 1 point"), std::string::npos);
    EXPECT_NE(message(R"({"curve": [[1, 2]]})").find("curve: needs at least 2 points"), std::string::npos);
    EXPECT_NE(message(R"({"points": [[1, 2]], "closed": true})").find("closed: only applies"), std::string::npos);
    EXPECT_NE(message(R"({"curve": [[1, 2], [3, 4]], "closed": 1})").find("closed: expected true or false"),
              std::string::npos);
    EXPECT_NE(message("{}").find("selects nothing"), std::string::npos);
    EXPECT_NE(message("[1, 2]").find("expected an object"), std::string::npos);
    EXPECT_NE(message(R"({"points": [[1, 2]], "points": [[3, 4]]})").find("duplicate key"), std::string::npos);
    EXPECT_NE(message(R"({"points": [[1, 2e999]]})").find("finite"), std::string::npos);
    EXPECT_NE(message(R"({"points": [[1, 2])").find("invalid JSON"), std::string::npos);
    EXPECT_THROW(segment::load_selection("/nonexistent/sel.json"), IoError);
}

TEST(Select, PointsPickTheRegionUnderThemAndSnapFromOutlines)
{
    const Cartoon& c = cartoon();
    Selection s;
    s.points = {{128.0f, 150.0f}};  // the body, below the eyes
    EXPECT_EQ(segment::select_regions(c.seg, s), c.segments_of({body}));
    // On the ball's 2.5 px outline, 0.5 px outside its fill and 2 px from the paper: snaps to the ball.
    const sample::CartoonShape ball_shape = sample::default_cartoon_shapes()[ball - 1];
    const float rim = ball_shape.cx * 320.0f + ball_shape.rx * 320.0f;
    ASSERT_EQ(c.seg.labels.at(static_cast<int>(rim - 1.2f), 60), 0) << "not on the outline";
    s.points = {{rim - 1.2f, 60.0f}};
    EXPECT_EQ(segment::select_regions(c.seg, s), c.segments_of({ball}));
    s.points = {{5.0f, 5.0f}};  // paper: background only
    EXPECT_THROW(segment::select_regions(c.seg, s), InvalidArgument);
    s.points = {{128.0f, 150.0f}, {320.0f, 10.0f}};
    try {
        segment::select_regions(c.seg, s);
        ADD_FAILURE() << "a point outside the image was accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_EQ(std::string(e.what()), "points[1]: (320, 10) is outside the image (320x240)");
    }
}

TEST(Select, ScribblesAndOpenCurvesPickTheRegionsTheyCross)
{
    const Cartoon& c = cartoon();
    Selection s;
    s.scribbles = {{{95.0f, 80.0f}, {160.0f, 80.0f}}};  // across both eyes above the pupils, over the body
    EXPECT_EQ(segment::select_regions(c.seg, s), c.segments_of({body, eye_left, eye_right}));
    s = {};
    s.curve = {{250.0f, 40.0f}, {262.0f, 100.0f}, {250.0f, 150.0f}};  // ball, paper (dropped), box
    EXPECT_EQ(segment::select_regions(c.seg, s), c.segments_of({ball, box}));
}

TEST(Select, SloppyClosedCurvesPickTheRegionsMostlyInside)
{
    const Cartoon& c = cartoon();
    Selection s;
    s.closed = true;
    // Around the blue box (x 214-285, y 132-204): cuts off its top-left corner, ends 14 px from its start.
    s.curve = {{225.0f, 126.0f}, {292.0f, 128.0f}, {290.0f, 210.0f}, {212.0f, 208.0f}, {210.0f, 140.0f}};
    EXPECT_EQ(segment::select_regions(c.seg, s), c.segments_of({box}));  // its hole is background
    // Around the head (body, eyes, pupils), wobbling and dipping 7 px into the shirt (x 74-182, y 163-201).
    s.curve = {{128.0f, 36.0f}, {170.0f, 50.0f}, {198.0f, 100.0f}, {190.0f, 170.0f}, {128.0f, 168.0f},
               {66.0f, 171.0f}, {58.0f, 110.0f}, {90.0f, 48.0f}, {126.0f, 42.0f}};
    EXPECT_EQ(segment::select_regions(c.seg, s), c.segments_of({body, eye_left, eye_right, pupil_left, pupil_right}));
    // A small loop inside the ball selects the region it lies in.
    s.curve = {{245.0f, 55.0f}, {255.0f, 55.0f}, {250.0f, 65.0f}};
    EXPECT_EQ(segment::select_regions(c.seg, s), c.segments_of({ball}));
}

// Pixels of the fragment at input resolution, judged against the generator's geometry: fully inked
// outline pixels of the selected shape's rim are in (alpha >= 0.75, 0.98 on average), its fill too
// (alpha 1); pixels of the neighbours'
// fill clear of ink (>= 1 px beyond the outline's anti-aliased edge) are out (alpha 0).
void expect_whole_outline_and_no_neighbour(const Cartoon& c, const segment::Fragment& f, int shape)
{
    const auto& shapes = sample::default_cartoon_shapes();
    const auto& sh = shapes[static_cast<std::size_t>(shape - 1)];
    const ImageF rgba = segment::fragment_image(c.art.image, c.seg, f, 1);
    const int w = rgba.width(), h = rgba.height();
    int rim = 0, fill = 0, outside = 0;
    double rim_alpha = 0.0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float d = shape_distance(sh, w, h, float(x) + 0.5f, float(y) + 0.5f);
            // Only where this shape is on top (no later shape covers the pixel or its ink).
            bool covered = false;
            for (std::size_t k = static_cast<std::size_t>(shape); k < shapes.size(); ++k)
                covered |= shape_distance(shapes[k], w, h, float(x) + 0.5f, float(y) + 0.5f) < shapes[k].outline_width + 2;
            if (covered) continue;
            const float a = rgba.at(x, y, 3);
            if (std::abs(d) <= sh.outline_width / 2 - 0.5f) {
                // Fully inked; its outer sub-pixels may lie past the stroke's half-coverage edge.
                EXPECT_GE(a, 0.75f) << "outline pixel (" << x << ", " << y << ") d " << d;
                rim_alpha += a;
                ++rim;
            } else if (d < -sh.outline_width / 2 - 1.0f) {
                EXPECT_EQ(a, 1.0f) << "fill pixel (" << x << ", " << y << ")";
                ++fill;
            } else if (d > sh.outline_width / 2 + 1.5f) {
                EXPECT_EQ(a, 0.0f) << "neighbour pixel (" << x << ", " << y << ") d " << d;
                ++outside;
            }
        }
    EXPECT_GT(rim, 20);
    EXPECT_GE(rim_alpha / rim, 0.98);
    EXPECT_GT(fill, 20);
    EXPECT_GT(outside, 100);
    // Structurally: no dense pixel of another region is in the fragment.
    std::set<int> ids(f.regions.begin(), f.regions.end());
    for (std::size_t p = 0; p < f.dense_mask.plane_size(); ++p) {
        const int l = c.seg.dense_labels.data()[p];
        if (f.dense_mask.data()[p] && l != 0) {
            ASSERT_TRUE(ids.count(l)) << "region " << l << " at dense pixel " << p;
        }
    }
}

// "force": the regions hit are taken whatever their class: the paper, which is background, is selected
// and extracted, with the foreground regions the selection also hits.
TEST(Select, ForceTakesBackgroundRegions)
{
    const Cartoon& c = cartoon();
    segment::Selection sel;
    sel.points = {{5.0f, 5.0f}};
    EXPECT_THROW(segment::select_regions(c.seg, sel), InvalidArgument);
    sel.force = true;
    const std::vector<int> ids = segment::select_regions(c.seg, sel);
    ASSERT_EQ(ids.size(), 1u);
    EXPECT_EQ(c.seg.regions[ids[0] - 1].region_class, segment::RegionClass::background);
    EXPECT_EQ(ids[0], c.seg.labels.at(5, 5));
    sel.points.push_back({c.art.image.width() * 0.40f, c.art.image.height() * 0.50f});  // the body
    EXPECT_EQ(segment::select_regions(c.seg, sel).size(), 2u);
    EXPECT_EQ(segment::parse_selection(R"({"points": [[5, 5]], "force": true})").force, true);
    EXPECT_EQ(segment::parse_selection(R"({"points": [[5, 5]]})").force, false);
}

// Coordinates far outside the image (up to the float range) are refused (points) or clipped
// (scribbles, curves), never turned into an index: they crashed before.
TEST(Select, HugeCoordinatesAreRefusedOrClipped)
{
    const Cartoon& c = cartoon();
    segment::Selection point;
    point.points = {{1e9f, 10.0f}};
    EXPECT_THROW(segment::select_regions(c.seg, point), InvalidArgument);
    point.points = {{3e38f, 3e38f}};
    EXPECT_THROW(segment::select_regions(c.seg, point), InvalidArgument);
    segment::Selection away;
    away.scribbles = {{{1e9f, 1e9f}, {2e9f, 1e9f}}};
    EXPECT_THROW(segment::select_regions(c.seg, away), InvalidArgument);
    // From the body to the edge of the float range: the regions it crosses inside the image.
    segment::Selection into;
    into.scribbles = {{{128.0f, 140.0f}, {3e38f, 140.0f}}};
    const std::vector<int> crossed = segment::select_regions(c.seg, into);
    EXPECT_GE(crossed.size(), 2u);
    // A closed curve around everything at +-3e38: every foreground region is inside.
    segment::Selection all;
    all.curve = {{-3e38f, -3e38f}, {3e38f, -3e38f}, {3e38f, 3e38f}, {-3e38f, 3e38f}};
    all.closed = true;
    std::size_t foreground = 0;
    for (const segment::Region& r : c.seg.regions) foreground += r.region_class == segment::RegionClass::foreground;
    EXPECT_EQ(segment::select_regions(c.seg, all).size(), foreground);
}

// Segmentation scribbles: a cut across the body splits it in two where the user wants; the selection
// then picks one half, and its fragment stops at the cut. Cuts far outside the image cost nothing.
TEST(Select, CutsSplitTheRegionsTheyCross)
{
    const Cartoon& c = cartoon();
    const float x = 0.40f * 320.0f;  // the body's middle, between the eyes
    const std::vector<std::vector<segment::SelectionPoint>> cut{{{x, 30.0f}, {x, 175.0f}}};
    segment::Selection left, right;
    left.points = {{100.0f, 140.0f}};
    right.points = {{156.0f, 140.0f}};
    EXPECT_EQ(segment::select_regions(c.seg, left), segment::select_regions(c.seg, right));
    const segment::Segmentation s = segment::apply_cuts(c.seg, cut);
    EXPECT_EQ(s.regions.size(), c.seg.regions.size() + 1);
    const std::vector<int> a = segment::select_regions(s, left), b = segment::select_regions(s, right);
    ASSERT_EQ(a.size(), 1u);
    ASSERT_EQ(b.size(), 1u);
    EXPECT_NE(a[0], b[0]);
    // Both halves keep the body's class and colour, and their areas add up to the body's less the cut.
    const segment::Region& body = c.seg.regions[segment::select_regions(c.seg, left)[0] - 1];
    const segment::Region &ra = s.regions[a[0] - 1], &rb = s.regions[b[0] - 1];
    EXPECT_EQ(ra.colour, body.colour);
    EXPECT_EQ(rb.region_class, body.region_class);
    EXPECT_NEAR(ra.area + rb.area, body.area, 0.01 * body.area + 160);
    const segment::Fragment f = segment::extract_fragment(s, a, ops::Exec::cpu());
    const int ss = s.supersample;
    EXPECT_EQ(f.dense_mask.at(100 * ss, 140 * ss), 1);
    EXPECT_EQ(f.dense_mask.at(156 * ss, 140 * ss), 0);
    for (int y = 60 * ss; y < 150 * ss; ++y)
        for (int u = static_cast<int>(x * ss) + 2; u < static_cast<int>(x * ss) + 40; ++u)
            if (s.dense_labels.at(u, y) == b[0]) {
                ASSERT_EQ(f.dense_mask.at(u, y), 0) << u << "," << y;
            }
    // Far-off and empty cuts.
    const segment::Segmentation far = segment::apply_cuts(c.seg, {{{-1e30f, 5.0f}, {3e38f, 5.0f}}, {{1e9f, 1e9f}, {2e9f, 1e9f}}});
    EXPECT_GE(far.regions.size(), c.seg.regions.size());
    EXPECT_EQ(segment::apply_cuts(c.seg, {}).regions.size(), c.seg.regions.size());
    // The file form.
    const segment::Selection parsed = segment::parse_selection(R"({"points": [[1, 2]], "cuts": [[[1, 2], [3, 4]]]})");
    ASSERT_EQ(parsed.cuts.size(), 1u);
    EXPECT_EQ(parsed.cuts[0].size(), 2u);
    try {
        segment::parse_selection(R"({"points": [[1, 2]], "cuts": [[[1, 2]]]})");
        ADD_FAILURE() << "a one-point cut was accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("cuts[0]"), std::string::npos) << e.what();
    }
}

TEST(Extract, FragmentKeepsTheWholeOutlineAndNoNeighbourFill)
{
    const Cartoon& c = cartoon();
    // The ball borders the textured paper; the left eye borders the body.
    for (const int shape : {int(ball), int(eye_left)}) {
        SCOPED_TRACE("shape " + std::to_string(shape));
        const segment::Fragment f = segment::extract_fragment(c.seg, {c.segment_of(shape)}, ops::Exec::cpu());
        const float width = sample::default_cartoon_shapes()[static_cast<std::size_t>(shape - 1)].outline_width;
        // The thickness on the medial axis: the stroke's width, plus up to one pixel of anti-aliasing.
        EXPECT_GE(f.outline_thickness, width - 0.5f);
        EXPECT_LE(f.outline_thickness, width + 1.0f);
        EXPECT_GT(f.medial_pixels, 100);
        expect_whole_outline_and_no_neighbour(c, f, shape);
    }
}

TEST(Extract, ImagesAndRegionMapsAtBothScalesAgree)
{
    const Cartoon& c = cartoon();
    const int eye = c.segment_of(eye_left);
    const segment::Fragment f = segment::extract_fragment(c.seg, {eye, eye}, ops::Exec::cpu());
    EXPECT_EQ(f.regions, std::vector<int>{eye});
    const ImageF one = segment::fragment_image(c.art.image, c.seg, f, 1);
    const ImageF four = segment::fragment_image(c.art.image, c.seg, f, 4);
    ASSERT_EQ(four.width(), 4 * one.width());
    const ImageI32 map1 = segment::fragment_regions(c.seg, f, 1), map4 = segment::fragment_regions(c.seg, f, 4);
    for (int y = 0; y < one.height(); ++y)
        for (int x = 0; x < one.width(); ++x) {
            float alpha = 0.0f;
            for (int k = 0; k < 16; ++k) alpha += four.at(4 * x + k % 4, 4 * y + k / 4, 3) / 16.0f;
            ASSERT_NEAR(one.at(x, y, 3), alpha, 1e-6f);
            const int id = map1.at(x, y);
            ASSERT_TRUE(id == 0 || id == eye || id == segment::fragment_outline_id) << id;
            EXPECT_EQ(id != 0, one.at(x, y, 3) >= 0.5f);
            if (one.at(x, y, 3) > 0.0f) {  // straight alpha: the input's colour
                for (int k = 0; k < 3; ++k) ASSERT_EQ(one.at(x, y, k), c.art.image.at(x, y, k));
            }
        }
    for (int y = 0; y < four.height(); ++y)
        for (int x = 0; x < four.width(); ++x) ASSERT_EQ(map4.at(x, y) != 0, four.at(x, y, 3) == 1.0f);
    EXPECT_THROW(segment::fragment_image(c.art.image, c.seg, f, 2), InvalidArgument);
    EXPECT_THROW(segment::extract_fragment(c.seg, {}, ops::Exec::cpu()), InvalidArgument);
    EXPECT_THROW(segment::extract_fragment(c.seg, {0}, ops::Exec::cpu()), InvalidArgument);
}

class ExtractConformance : public GpuTest {};

TEST_F(ExtractConformance, GpuDistanceFieldsGiveTheCpuFragment)
{
    // 301 x 217: the dense grid (1204 x 868) is no multiple of any workgroup size.
    sample::CartoonOptions options;
    options.width = 301;
    options.height = 217;
    const sample::CartoonArt art = sample::make_cartoon(options, sample::default_cartoon_shapes());
    const segment::Segmentation seg = segment::segment(art.image, {}, ops::Exec::cpu());
    std::vector<int> ids;
    for (int id = 1; id <= static_cast<int>(seg.regions.size()); id += 2) ids.push_back(id);
    const segment::Fragment cpu = segment::extract_fragment(seg, ids, ops::Exec::cpu());
    const segment::Fragment gpu = segment::extract_fragment(seg, ids, ops::Exec::gpu(context()));
    EXPECT_NEAR(gpu.outline_thickness, cpu.outline_thickness, 1e-4f);
    EXPECT_EQ(gpu.medial_pixels, cpu.medial_pixels);
    std::size_t differ = 0;
    for (std::size_t p = 0; p < cpu.dense_mask.plane_size(); ++p) differ += cpu.dense_mask.data()[p] != gpu.dense_mask.data()[p];
    EXPECT_EQ(differ, 0u);
}

TEST(ExtractCli, WritesTheFragmentAndItsRegionMap)
{
    const Cartoon& c = cartoon();
    const fs::path dir = fresh_dir("celkit_extract_cli");
    io::write_png(dir / "in.png", c.art.image);
    std::ofstream(dir / "sel.json") << R"({"points": [[250, 60]]})";
    const std::string command = std::string(CELKIT_CLI_PATH) + " extract --backend cpu " + (dir / "in.png").string() +
                                " --select " + (dir / "sel.json").string() + " -o " + (dir / "ball.png").string() +
                                " --regions " + (dir / "regions.png").string() + " > " + (dir / "log.txt").string() +
                                " 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << read_text(dir / "log.txt");
    // The command reads the 8-bit file: the reference segments the same pixels.
    const ImageF in = io::read_image(dir / "in.png").pixels;
    const segment::Segmentation seg = segment::segment(in, {}, ops::Exec::cpu());
    Selection s;
    s.points = {{250.0f, 60.0f}};
    const segment::Fragment f = segment::extract_fragment(seg, segment::select_regions(seg, s), ops::Exec::cpu());
    const ImageF expected = segment::fragment_image(in, seg, f, 1);
    const io::LoadedImage written = io::read_image(dir / "ball.png");
    ASSERT_EQ(written.pixels.channels(), 4);
    for (std::size_t i = 0; i < expected.data().size(); ++i)
        ASSERT_NEAR(written.pixels.data()[i], expected.data()[i], 0.5f / 255.0f + 1e-6f);
    const io::LoadedImage regions = io::read_image(dir / "regions.png");
    EXPECT_EQ(regions.bit_depth, 16);
    const ImageI32 map = segment::fragment_regions(seg, f, 1);
    for (std::size_t p = 0; p < map.plane_size(); ++p)
        ASSERT_EQ(std::lround(regions.pixels.data()[p] * 65535.0f), map.data()[p]);
    EXPECT_NE(read_text(dir / "log.txt").find("1 of"), std::string::npos);
    // With --cache, twice: the same bytes, the second from the cache (it says so).
    for (const char* run : {"first", "second"}) {
        const std::string cached = std::string(CELKIT_CLI_PATH) + " extract --backend cpu " + (dir / "in.png").string() +
                                   " --select " + (dir / "sel.json").string() + " -o " + (dir / run).string() +
                                   ".png --cache " + (dir / "cache").string() + " > " + (dir / "log.txt").string() + " 2>&1";
        ASSERT_EQ(std::system(cached.c_str()), 0) << read_text(dir / "log.txt");
        EXPECT_EQ(read_text(dir / "log.txt").find("from the cache") != std::string::npos, std::string(run) == "second")
            << run << ": " << read_text(dir / "log.txt");
        EXPECT_EQ(read_text(dir / (std::string(run) + ".png")), read_text(dir / "ball.png")) << run;
    }
    fs::remove_all(dir);
}

TEST(ExtractCli, BadSelectionFailsWithOneLineAndNoFile)
{
    const Cartoon& c = cartoon();
    const fs::path dir = fresh_dir("celkit_extract_cli_bad");
    io::write_png(dir / "in.png", c.art.image);
    const auto run = [&](const std::string& selection) {
        std::ofstream(dir / "sel.json") << selection;
        const std::string command = std::string(CELKIT_CLI_PATH) + " extract --backend cpu " +
                                    (dir / "in.png").string() + " --select " + (dir / "sel.json").string() + " -o " +
                                    (dir / "out.png").string() + " > " + (dir / "log.txt").string() + " 2>&1";
        EXPECT_NE(std::system(command.c_str()), 0);
        EXPECT_FALSE(fs::exists(dir / "out.png"));
        const std::string log = read_text(dir / "log.txt");
        EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
        EXPECT_NE(log.find("sel.json"), std::string::npos) << log;
        return log;
    };
    EXPECT_NE(run(R"({"points": [[5, 5]]})").find("selects no foreground region (it hits 1 background region; add "
                                                  "\"force\": true"),
              std::string::npos);
    EXPECT_NE(run(R"({"points": [[5, 5]], "force": 1})").find("force: expected true or false"), std::string::npos);
    EXPECT_NE(run(R"({"curve": [[5, 5]], "closed": true})").find("curve: needs at least 2 points"), std::string::npos);
    EXPECT_NE(run(R"({"points": [[500, 5]]})").find("points[0]: (500, 5) is outside"), std::string::npos);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace celkit::test
