// The animation chain's disk cache (track/cache.hpp): the key covers the options and every input byte,
// an entry round-trips, and an entry whose images another run replaced (killed between its renames,
// or writing the same frame at once) or whose manifest is corrupt is reported and never used.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "celkit/track/cache.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;

class Cache : public ::testing::Test {
protected:
    void SetUp() override
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::path(::testing::TempDir()) / ("celkit_cache_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path put(const std::string& name, const std::string& bytes)
    {
        std::ofstream(dir_ / name, std::ios::binary) << bytes;
        return dir_ / name;
    }

    // A frame-2 state of 37x23 (not a multiple of anything) whose labels and coordinates depend on `seed`.
    static track::FrameState state(int seed)
    {
        track::FrameState s;
        s.frame = 2;
        s.labels = ImageI32(37, 23, 1);
        s.coords = ImageF(37, 23, 2);
        for (int y = 0; y < 23; ++y)
            for (int x = 0; x < 37; ++x) {
                s.labels.at(x, y) = (x + y * seed) % 3;
                s.coords.at(x, y, 0) = static_cast<float>(x) + 0.25f * static_cast<float>(seed);
                s.coords.at(x, y, 1) = static_cast<float>(y) - 0.5f;
            }
        Scribble sc;
        sc.label = seed % 3;
        sc.points = {{1.5f, 2.5f}, {10.0f, 4.0f}};
        s.scribbles = {sc};
        s.pin_points = {{3.0f, 4.0f}};
        return s;
    }

    fs::path dir_;
};

TEST_F(Cache, KeyCoversOptionsFramesAndScene)
{
    const fs::path scene = put("scene.json", "{}"), f1 = put("f1.png", "one"), f2 = put("f2.png", "two");
    const auto a = track::chain_keys(scene, {f1, f2}, 2, "extrapolation=harmonic");
    EXPECT_EQ(a, track::chain_keys(scene, {f1, f2}, 2, "extrapolation=harmonic"));
    EXPECT_NE(a, track::chain_keys(scene, {f1, f2}, 2, "extrapolation=thin-plate"));
    put("f2.png", "tw0");
    const auto b = track::chain_keys(scene, {f1, f2}, 2, "extrapolation=harmonic");
    EXPECT_EQ(a[0], b[0]);  // frame 1's key depends on frame 1 only
    EXPECT_NE(a[1], b[1]);
    put("scene.json", "{ }");
    EXPECT_NE(a[0], track::chain_keys(scene, {f1, f2}, 2, "extrapolation=harmonic")[0]);
}

TEST_F(Cache, EntryRoundTrips)
{
    const track::FrameState s = state(5);
    track::save_state(dir_, s, 42);
    std::string problem;
    const auto back = track::load_state(dir_, 2, 42, 3, &problem);
    ASSERT_TRUE(back) << problem;
    EXPECT_EQ(problem, "");
    EXPECT_TRUE(std::ranges::equal(back->labels.data(), s.labels.data()));
    EXPECT_TRUE(std::ranges::equal(back->coords.data(), s.coords.data()));
    ASSERT_EQ(back->scribbles.size(), 1u);
    EXPECT_EQ(back->scribbles[0].label, s.scribbles[0].label);
    EXPECT_FALSE(track::load_state(dir_, 2, 43, 3, &problem));  // another key: silently not used
    EXPECT_EQ(problem, "");
}

// Scene A's entry, then a run of scene B killed after renaming its images but before its manifest:
// A's manifest is still there with A's key, beside B's images. The entry must not be used.
TEST_F(Cache, ImagesOfAnotherRunAreNotTrusted)
{
    track::save_state(dir_, state(5), 42);
    const fs::path other = dir_ / "other";
    track::save_state(other, state(7), 99);
    for (const char* name : {"labels_002.png", "coords_002.exr"}) {
        track::save_state(dir_, state(5), 42);
        fs::copy_file(other / name, dir_ / name, fs::copy_options::overwrite_existing);
        std::string problem;
        EXPECT_FALSE(track::load_state(dir_, 2, 42, 3, &problem)) << name;
        EXPECT_NE(problem.find(name), std::string::npos) << problem;
        EXPECT_NE(problem.find("state_002.json"), std::string::npos) << problem;
    }
}

TEST_F(Cache, CorruptManifestIsReported)
{
    track::save_state(dir_, state(5), 42);
    std::string text;
    {
        std::ifstream in(dir_ / "state_002.json", std::ios::binary);
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    put("state_002.json", text.substr(0, text.size() / 2));
    std::string problem;
    EXPECT_FALSE(track::load_state(dir_, 2, 42, 3, &problem));
    EXPECT_NE(problem.find("unreadable"), std::string::npos) << problem;
}

}  // namespace
}  // namespace celkit::test
