// The animation chain as one object (track/chain.hpp) on the bundled sample's first frames: its
// states are exactly the steps' (first_frame, next_frame), an edit recomputes from its frame on and
// keeps the frames before, a released state is recomputed from the last kept one, and a second chain
// on the same cache directory reads every state back instead of computing it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "celkit/core/image_io.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/track/chain.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;

const fs::path kScene = fs::path(CELKIT_ASSETS_DIR) / "samples/character/scene.json";

ImageF grey_of(const Scene& scene, int k)
{
    return io::to_luminance(io::read_image(scene.frames[static_cast<std::size_t>(k - 1)]).pixels);
}

// Frames 1..k by the steps themselves.
std::vector<track::FrameState> reference(const Scene& scene, int k)
{
    std::vector<track::FrameState> out{track::first_frame(scene, grey_of(scene, 1), {}, ops::Exec::cpu())};
    for (int j = 2; j <= k; ++j) out.push_back(track::next_frame(scene, out.back(), grey_of(scene, j), {}, ops::Exec::cpu()));
    return out;
}

void expect_same(const track::FrameState& a, const track::FrameState& b)
{
    EXPECT_EQ(a.frame, b.frame);
    EXPECT_TRUE(std::equal(a.labels.data().begin(), a.labels.data().end(), b.labels.data().begin(), b.labels.data().end()));
    EXPECT_TRUE(std::equal(a.coords.data().begin(), a.coords.data().end(), b.coords.data().begin(), b.coords.data().end()));
    EXPECT_EQ(a.scribbles, b.scribbles);
    EXPECT_EQ(a.depth, b.depth);
}

TEST(Chain, StatesAreTheStepsAndEditsRecomputeFromTheirFrame)
{
    const Scene scene = load_scene(kScene);
    const std::vector<track::FrameState> ref = reference(scene, 3);
    track::Chain chain(scene, {}, ops::Exec::cpu());
    EXPECT_EQ(chain.first_missing(3), 1);
    expect_same(chain.state(3), ref[2]);
    EXPECT_EQ(chain.first_missing(3), 4);
    for (int k = 1; k <= 3; ++k) expect_same(chain.state(k), ref[static_cast<std::size_t>(k - 1)]);
    const track::ChainTimes& t = chain.times(2);
    EXPECT_FALSE(t.cached);
    EXPECT_EQ(t.stages.region_count, 5);  // the sample's textured regions with enough line pixels
    EXPECT_GE(t.total_ms, t.stages.registration + t.stages.regions + t.stages.carry + t.stages.paint + t.stages.coords);

    // A correction scribble on frame 2: frame 1 stays, frames 2 and 3 follow the edited scene.
    Scene edited = scene;
    Scribble s = edited.scribbles[7];  // a shirt scribble, drawn on frame 2 now
    s.frame = 2;
    edited.scribbles.push_back(s);
    const std::vector<track::FrameState> ref_edited = reference(edited, 3);
    const track::FrameState* first = &chain.state(1);
    chain.edit(edited, 2);
    EXPECT_EQ(chain.first_missing(3), 2);
    expect_same(chain.state(3), ref_edited[2]);
    EXPECT_EQ(&chain.state(1), first);  // not recomputed
    EXPECT_EQ(chain.state(2).scribbles.size(), ref[1].scribbles.size() + 1);

    // Released states come back from the last one kept.
    chain.release_before(3);
    EXPECT_EQ(chain.first_missing(3), 4);
    EXPECT_EQ(chain.first_missing(2), 1);
    expect_same(chain.state(2), ref_edited[1]);
}

TEST(Chain, ASecondChainReadsTheCache)
{
    const fs::path dir = fs::path(::testing::TempDir()) / ("celkit_chain_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const Scene scene = load_scene(kScene);
    std::vector<std::string> warnings;
    auto warn = [&](const std::string& w) { warnings.push_back(w); };
    track::Chain writer(scene, {}, ops::Exec::cpu());
    writer.use_cache(dir, kScene, "extrapolation=harmonic", 2, warn);
    const track::FrameState computed = writer.state(2);
    EXPECT_FALSE(writer.times(2).cached);

    track::Chain reader(scene, {}, ops::Exec::cpu());
    reader.use_cache(dir, kScene, "extrapolation=harmonic", 2, warn);
    expect_same(reader.state(2), computed);
    EXPECT_TRUE(reader.times(1).cached);
    EXPECT_TRUE(reader.times(2).cached);
    EXPECT_EQ(reader.times(2).stages.registration, 0.0);

    // Other options are another key: computed, not read.
    track::Chain other(scene, {}, ops::Exec::cpu());
    other.use_cache(dir, kScene, "extrapolation=thin-plate", 1, warn);
    (void)other.state(1);
    EXPECT_FALSE(other.times(1).cached);
    EXPECT_TRUE(warnings.empty());
    EXPECT_THROW(other.use_cache(dir, kScene, "x", 13, warn), InvalidArgument);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace celkit::test
