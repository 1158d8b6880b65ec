// Scene values that a later stage would refuse, or that would overflow an index or a size, are refused
// by the loader with their JSON path (issue 21): the occlusion radius (once a crash at 1e30 and a hang
// at 1e6), a light too short or too long to normalise in floats, a rounding strength whose heights
// overflow, a texture placement beyond fp32's sub-pixel range; and the values at the edges of each range
// still load.
#include <gtest/gtest.h>

#include <string>

#include "celkit/core/error.hpp"
#include "celkit/core/scene.hpp"

namespace celkit::test {
namespace {

std::string scene_with(const std::string& members)
{
    return R"({"frames": ["a.png"], "labels": [{"name": "ink", "color": "#000000"}])" + members + "}";
}

std::string error_of(const std::string& text)
{
    try {
        parse_scene(text, "base");
    } catch (const InvalidArgument& e) {
        return e.what();
    }
    return "";
}

TEST(SceneLimits, OcclusionRadiusIsTheBlurRange)
{
    for (const char* bad : {"1e30", "3e38", "1000000", "200.5", "0.01", "0.19"}) {
        const std::string e = error_of(scene_with(std::string(R"(, "occlusion": {"radius": )") + bad + "}"));
        EXPECT_NE(e.find("occlusion.radius: must be in [0.2, 200]"), std::string::npos) << bad << ": " << e;
    }
    for (const char* good : {"0.2", "10", "200"})
        EXPECT_EQ(error_of(scene_with(std::string(R"(, "occlusion": {"radius": )") + good + "}")), "") << good;
}

TEST(SceneLimits, LightMustNormaliseInFloats)
{
    for (const char* bad : {"[1e-30, 0, 0]", "[0, 1e-7, 0]", "[3e38, 3e38, 3e38]", "[1e7, 0, 0]"}) {
        const std::string e = error_of(scene_with(std::string(R"(, "shading": {"light": )") + bad + "}"));
        EXPECT_NE(e.find("shading.light: length"), std::string::npos) << bad << ": " << e;
    }
    for (const char* good : {"[1e-6, 0, 0]", "[0.4, 0.5, 0.77]", "[0, 0, 1e6]"})
        EXPECT_EQ(error_of(scene_with(std::string(R"(, "shading": {"light": )") + good + "}")), "") << good;
}

TEST(SceneLimits, RoundingStrengthIsBounded)
{
    for (const char* bad : {"3e38", "1000.5", "-1"}) {
        const std::string e = error_of(scene_with(std::string(R"(, "rounding": {"strength": )") + bad + "}"));
        EXPECT_NE(e.find("rounding.strength: must be in [0, 1000]"), std::string::npos) << bad << ": " << e;
    }
    EXPECT_EQ(error_of(scene_with(R"(, "rounding": {"strength": 1000})")), "");
}

std::string texture_with(const std::string& members)
{
    return R"({"frames": ["a.png"], "labels": [{"name": "t", "texture": "t.png")" + members + "}]}";
}

TEST(SceneLimits, TexturePlacementIsBounded)
{
    for (const char* bad : {"1e-30", "1e30", "0.0009", "1025"}) {
        const std::string e = error_of(texture_with(std::string(R"(, "scale": )") + bad));
        EXPECT_NE(e.find("labels[0].scale: must be in [0.0009765625, 1024]"), std::string::npos) << bad << ": " << e;
    }
    for (const char* good : {"0.0009765625", "0.75", "1024"})
        EXPECT_EQ(error_of(texture_with(std::string(R"(, "scale": )") + good)), "") << good;
    EXPECT_NE(error_of(texture_with(R"(, "offset": [1e30, 0])")).find("labels[0].offset[0]: must be in [-65536, 65536]"),
              std::string::npos);
    EXPECT_NE(error_of(texture_with(R"(, "offset": [0, -65537])")).find("labels[0].offset[1]: must be in"),
              std::string::npos);
    EXPECT_NE(error_of(texture_with(R"(, "offset": [1, 2, 3])")).find("labels[0].offset: expected [x, y]"),
              std::string::npos);
    EXPECT_EQ(error_of(texture_with(R"(, "offset": [-65536, 65536], "rotation": 1e30)")), "");
}

}  // namespace
}  // namespace celkit::test
