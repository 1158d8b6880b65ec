// The pixel budget (core/pixel_budget.hpp): parsing, the message, and the refusals before allocation
// of a decoded input, segmentation's 4x grid and a composition canvas (issue 21: an 8192^2 PNG took
// 4.6 GB in segmentation, a 16384^2 canvas 4.3 GB before refusing).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

#include "celkit/compose/composition.hpp"
#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/pixel_budget.hpp"
#include "celkit/segment/segment.hpp"

namespace celkit::test {
namespace {

// Sets the budget for one test and restores the one before.
class Budget {
public:
    explicit Budget(std::int64_t pixels) : before_(max_pixels()) { set_max_pixels(pixels); }
    ~Budget() { set_max_pixels(before_); }

private:
    std::int64_t before_;
};

std::string message_of(const std::function<void()>& f)
{
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(PixelBudget, ParsesCountsWithBinaryMultiples)
{
    EXPECT_EQ(parse_pixel_count("67108864", "x"), kDefaultMaxPixels);
    EXPECT_EQ(parse_pixel_count("64M", "x"), kDefaultMaxPixels);
    EXPECT_EQ(parse_pixel_count("1G", "x"), std::int64_t{1} << 30);
    EXPECT_EQ(parse_pixel_count("3k", "x"), 3072);
    for (const char* bad : {"", "0", "-5", "12x", "1.5M", "M", "99999999999999999999", "4G5"})
        EXPECT_THROW(parse_pixel_count(bad, "--max-pixels"), InvalidArgument) << bad;
    EXPECT_THROW(set_max_pixels(0), InvalidArgument);
}

TEST(PixelBudget, MessageSaysWhatWouldBeNeeded)
{
    const std::string m = message_of([] { check_pixel_budget("segment", 8192, 8192, 4, "use --supersample 1"); });
    EXPECT_EQ(m, "segment: 8192x8192 at 4x is 1.07 Gpx (limit 67.1 Mpx); use --supersample 1");
    EXPECT_EQ(message_of([] { check_pixel_budget("in.png", 8192, 8192); }), "");  // exactly 64 Mi: allowed
    EXPECT_NE(message_of([] { check_pixel_budget("in.png", 8193, 8192); }).find("(limit 67.1 Mpx); raise it"),
              std::string::npos);
    EXPECT_NE(message_of([] { check_pixel_budget("h", std::int64_t{1} << 40, std::int64_t{1} << 40, 4); }), "");
}

TEST(PixelBudget, RefusedBeforeAllocating)
{
    const std::filesystem::path png =
        std::filesystem::path(::testing::TempDir()) / ("celkit_budget_" + std::to_string(::getpid()) + ".png");
    ImageF image(61, 47, 1, 0.5f);  // 2867 px, 45872 at 4x
    io::write_png(png, image, 8);
    {
        const Budget small(2000);
        EXPECT_NE(message_of([&] { io::read_image(png); }).find("61x47 is 2867 px (limit 2000 px)"), std::string::npos);
    }
    {
        const Budget small(40000);
        const ImageF loaded = io::read_image(png).pixels;
        const std::string m = message_of([&] { segment::segment(loaded, {}, {}); });
        EXPECT_NE(m.find("segmentation: 61x47 at 4x is 45872 px (limit 40000 px); use --supersample 1"), std::string::npos)
            << m;
        segment::SegmentParams one;
        one.supersample = 1;
        EXPECT_EQ(message_of([&] { segment::segment(loaded, one, {}); }), "");
        const std::string c = message_of([] {
            compose::parse_composition(R"({"canvas": {"size": [300, 200]}, "fragments": []})", ".");
        });
        EXPECT_NE(c.find("canvas.size: 300x200 is 60000 px (limit 40000 px)"), std::string::npos) << c;
    }
    std::filesystem::remove(png);
}

}  // namespace
}  // namespace celkit::test
