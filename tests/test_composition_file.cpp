// Composition files (compose/composition.hpp): the documented example parses, written files read back
// as the same composition (and are canonical), and bad files are refused naming the JSON path.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "celkit/compose/composer.hpp"
#include "celkit/compose/composition.hpp"
#include "celkit/core/error.hpp"
#include "compose_test_util.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;
using compose::Composition;
using compose::FragmentSpec;
using compose::Mode;

std::string parse_error(const std::string& text)
{
    try {
        compose::parse_composition(text, ".");
    } catch (const InvalidArgument& e) {
        return e.what();
    }
    return "accepted";
}

TEST(CompositionFile, ParsesTheDocumentedExample)
{
    const Composition c = compose::parse_composition(R"({
      "canvas": {"size": [720, 576], "background": "#ffffff"},
      "fragments": [
        {"source": "cartoon.png",
         "select": {"curve": [[100, 80], [300, 90], [280, 300], [90, 290]], "closed": true},
         "scribbles": {"source": [[120, 150], [260, 160]], "target": [[400, 300], [470, 280]]},
         "mode": "uniform"},
        {"source": "cartoon.png", "select": {"points": [[200, 200]]},
         "mode": "rigid", "transform": {"translate": [40, 0], "rotate": 15, "scale": 0.8, "flip": false, "mirror": true}}
      ]})",
                                                     "/data");
    EXPECT_EQ(c.width, 720);
    ASSERT_EQ(c.fragments.size(), 2u);
    EXPECT_EQ(c.fragments[0].source, fs::path("/data/cartoon.png"));
    EXPECT_TRUE(c.fragments[0].select.closed);
    EXPECT_EQ(c.fragments[0].scribble_target[1][0], 470.0f);
    EXPECT_EQ(c.fragments[1].mode, Mode::rigid);
    EXPECT_EQ(c.fragments[1].transform.rotate, 15.0f);
    EXPECT_TRUE(c.fragments[1].transform.mirror);
}

// Every field of the specs the parser fills, for the writer's round trip.
void expect_same_specs(const Composition& a, const Composition& b)
{
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    EXPECT_EQ(a.background, b.background);
    ASSERT_EQ(a.fragments.size(), b.fragments.size());
    for (std::size_t i = 0; i < a.fragments.size(); ++i) {
        SCOPED_TRACE("fragment " + std::to_string(i));
        const FragmentSpec &f = a.fragments[i], &g = b.fragments[i];
        EXPECT_EQ(f.source_name, g.source_name);
        EXPECT_EQ(f.source, g.source);
        EXPECT_EQ(f.select.points, g.select.points);
        EXPECT_EQ(f.select.scribbles, g.select.scribbles);
        EXPECT_EQ(f.select.curve, g.select.curve);
        EXPECT_EQ(f.select.closed, g.select.closed);
        EXPECT_EQ(f.select.force, g.select.force);
        EXPECT_EQ(f.select.cuts, g.select.cuts);
        EXPECT_EQ(f.mode, g.mode);
        if (f.mode != Mode::rigid) {  // a mode's file holds its own placement only
            EXPECT_EQ(f.scribble_source, g.scribble_source);
            EXPECT_EQ(f.scribble_target, g.scribble_target);
            continue;
        }
        EXPECT_EQ(f.transform.translate, g.transform.translate);
        EXPECT_EQ(f.transform.rotate, g.transform.rotate);
        EXPECT_EQ(f.transform.scale, g.transform.scale);
        EXPECT_EQ(f.transform.flip, g.transform.flip);
        EXPECT_EQ(f.transform.mirror, g.transform.mirror);
    }
}

TEST(CompositionFile, WrittenFilesReadBackAsTheSameComposition)
{
    Composition c = bent_and_turned(321, 243, 0.7f, true);
    c.background = {1.0f, 248.0f / 255.0f, 232.0f / 255.0f};
    c.fragments[0].select.scribbles = {{{10.25f, 20.5f}, {30.1f, 40.0f}}};
    c.fragments[0].select.cuts = {{{1.0f, 2.0f}, {3.3f, 4.4f}}};
    c.fragments[0].select.force = true;
    c.fragments[1].select.curve = {{1, 1}, {90.7f, 3}, {50, 70}};
    c.fragments[1].select.closed = true;
    c.fragments[1].transform.translate = {-12.5f, 0.1f};
    c.fragments[1].transform.flip = true;
    FragmentSpec warp = shirt(Mode::warp);
    warp.scribble_target = {{0.3f, 1e-3f}, {300.0f, 200.0f}};
    c.fragments.push_back(warp);
    const std::string text = compose::composition_to_json(c);
    const Composition back = compose::parse_composition(text, source_file().parent_path());
    expect_same_specs(c, back);
    EXPECT_EQ(compose::composition_to_json(back), text);  // canonical: a fixed point
    // Through the file, atomically.
    const fs::path file = source_file().parent_path() / "written.json";
    compose::save_composition(c, file);
    expect_same_specs(c, compose::load_composition(file));
}

TEST(CompositionFile, RejectsBadCompositionsNamingThePath)
{
    const std::string canvas = R"("canvas": {"size": [64, 48]})";
    const std::string ok = R"("source": "a.png", "select": {"points": [[1, 2]]})";
    const std::string scribbles = R"("scribbles": {"source": [[0, 0], [10, 0]], "target": [[0, 0], [5, 0]]})";
    const auto doc = [&](const std::string& fragment) { return "{" + canvas + R"(, "fragments": [{)" + fragment + "}]}"; };
    EXPECT_EQ(parse_error("{" + canvas + R"(, "fragmnts": []})").rfind("fragmnts: unknown key", 0), 0u);
    EXPECT_NE(parse_error(R"({"fragments": [{}]})").find("canvas: missing"), std::string::npos);
    EXPECT_NE(parse_error(R"({"canvas": {"size": [0, 48]}, "fragments": [{}]})").find("canvas.size: must be 1-16384"),
              std::string::npos);
    EXPECT_NE(parse_error(R"({"canvas": {"size": [64, 48], "background": "white"}, "fragments": [{}]})")
                  .find("canvas.background: expected a string like \"#rrggbb\""),
              std::string::npos);
    EXPECT_NE(parse_error("{" + canvas + R"(, "fragments": []})").find("fragments: must not be empty"), std::string::npos);
    EXPECT_NE(parse_error(doc(ok)).find("fragments[0].scribbles: missing"), std::string::npos);
    EXPECT_NE(parse_error(doc(ok + R"(, "mode": "bend")")).find("fragments[0].mode: expected \"uniform\", \"warp\" or \"rigid\""),
              std::string::npos);
    EXPECT_NE(parse_error(doc(ok + R"(, "mode": "rigid", )" + scribbles)).find("fragments[0].scribbles: only for modes"),
              std::string::npos);
    EXPECT_NE(parse_error(doc(ok + ", " + scribbles + R"(, "transform": {"rotate": 5})")).find("fragments[0].transform: only for mode"),
              std::string::npos);
    EXPECT_NE(parse_error(doc(ok + R"(, "mode": "rigid", "transform": {"scale": -1})")).find("fragments[0].transform.scale: must be in [0.015625, 64] (got -1)"),
              std::string::npos);
    EXPECT_NE(parse_error(doc(ok + R"(, "mode": "rigid", "transform": {"scale": 1e30})")).find("fragments[0].transform.scale: must be in"),
              std::string::npos);
    // Targets are canvas coordinates: at most 4 canvas sizes outside it (64 x 48: x in [-256, 320]).
    EXPECT_EQ(parse_error(doc(ok + R"(, "scribbles": {"source": [[0, 0], [1, 0]], "target": [[-256, -192], [320, 240]]})")),
              "accepted");
    EXPECT_EQ(parse_error(doc(ok + R"(, "scribbles": {"source": [[0, 0], [1, 0]], "target": [[0, 0], [1e9, 5]]})")),
              "fragments[0].scribbles.target[1]: (1e+09, 5) lies more than 4 image sizes outside the canvas (64x48)");
    EXPECT_NE(parse_error(doc(ok + R"(, "scribbles": {"source": [[0, 0], [1, 0]], "target": [[0, -193], [5, 0]]})"))
                  .find("fragments[0].scribbles.target[0]: (0, -193) lies more than 4 image sizes"),
              std::string::npos);
    EXPECT_NE(parse_error(doc(ok + R"(, "mode": "rigid", "transform": {"skew": 1})")).find("fragments[0].transform.skew: unknown key"),
              std::string::npos);
    EXPECT_NE(parse_error(doc(ok + R"(, "scribbles": {"source": [[0, 0], [0, 0]], "target": [[0, 0], [5, 0]]})"))
                  .find("fragments[0].scribbles.source: has zero length"),
              std::string::npos);
    EXPECT_NE(parse_error(doc(ok + R"(, "scribbles": {"source": [[0, 0], [1, 0]]})")).find("fragments[0].scribbles.target: missing"),
              std::string::npos);
    EXPECT_NE(parse_error(doc(R"("source": "a.png", "select": {"dots": []}, )" + scribbles)).find("fragments[0].select.dots: unknown key"),
              std::string::npos);
    EXPECT_NE(parse_error(doc(R"("select": {"points": [[1, 2]]}, )" + scribbles)).find("fragments[0].source: missing"),
              std::string::npos);
}

}  // namespace
}  // namespace celkit::test
