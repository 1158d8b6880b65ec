// compose::Composer (compose/composer.hpp), held between renders as the viewer's composition mode holds
// it: every render, after edits of the top fragment, of the one under it, a new top fragment, and a render
// that failed, draws what a fresh render_composition draws, to the bit, on the CPU and on the GPU.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "celkit/compose/composer.hpp"
#include "celkit/compose/composition.hpp"
#include "celkit/core/error.hpp"
#include "compose_test_util.hpp"
#include "gpu_test.hpp"

namespace celkit::test {
namespace {

namespace fs = std::filesystem;
using compose::Composition;
using compose::FragmentSpec;
using compose::Mode;

TEST(Composer, HeldSourcesAndFragmentsDrawWhatAFreshRenderDraws)
{
    // One Composer for a session of edits (the viewer's): after the first render, a moved target
    // scribble reuses the source's segmentation and the fragment's extraction, and a changed top
    // fragment the canvas under it; every picture must be the one a fresh render_composition draws.
    compose::Composer composer({}, {}, ops::Exec::cpu());
    Composition c = bent_and_turned(320, 240, 1.0f, false);
    for (int step = 0; step < 5; ++step) {
        SCOPED_TRACE("step " + std::to_string(step));
        if (step == 1 || step == 3) c.fragments[1].transform.rotate += 10.0f;            // the top one alone
        if (step == 2) c.fragments[0].scribble_target[1][1] += 7.0f;                      // the one under it
        if (step == 4) c.fragments.push_back(c.fragments[0]), c.fragments[2].mode = Mode::warp;  // a new top one
        const compose::ComposeResult held = composer.render(c, false);
        const compose::ComposeResult fresh = compose::render_composition(c, {}, {}, ops::Exec::cpu());
        ASSERT_EQ(held.image.plane_size(), fresh.image.plane_size());
        EXPECT_TRUE(std::equal(held.image.data().begin(), held.image.data().end(), fresh.image.data().begin()));
        EXPECT_TRUE(std::equal(held.alpha.data().begin(), held.alpha.data().end(), fresh.alpha.data().begin()));
    }
    EXPECT_TRUE(composer.has_source(source_file()));
    // The same selection is one extraction, whoever asks.
    EXPECT_EQ(composer.extract(c.fragments[0]).get(), composer.extract(c.fragments[0]).get());
    try {
        FragmentSpec miss = c.fragments[0];
        miss.select.points = {{5000.0f, 5.0f}};
        composer.extract(miss);
        ADD_FAILURE() << "a point outside the source was accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_EQ(std::string(e.what()).rfind("select: points[0]", 0), 0u) << e.what();
    }
}


class ComposerConformance : public GpuTest {};

TEST_F(ComposerConformance, HeldFragmentsOnTheDeviceDrawWhatAFreshRenderDraws)
{
    // The GPU backend holds the fragments' images and the canvas under the top fragment on the device.
    compose::Composer composer({}, {}, ops::Exec::gpu(context()));
    Composition c = bent_and_turned(301, 223, 1.0f, false);
    for (int step = 0; step < 4; ++step) {
        SCOPED_TRACE("step " + std::to_string(step));
        if (step == 1 || step == 3) c.fragments[1].transform.rotate += 10.0f;  // the top one alone
        if (step == 2) c.fragments[0].scribble_target[1][1] += 7.0f;            // the one under it
        const compose::ComposeResult held = composer.render(c, false);
        const compose::ComposeResult fresh = compose::render_composition(c, {}, {}, ops::Exec::gpu(context()));
        EXPECT_TRUE(std::equal(held.image.data().begin(), held.image.data().end(), fresh.image.data().begin()));
        EXPECT_TRUE(std::equal(held.alpha.data().begin(), held.alpha.data().end(), fresh.alpha.data().begin()));
    }
    // A render that fails above the kept canvas keeps nothing of it: the next one is still right.
    Composition bad = c;
    bad.fragments.push_back(c.fragments[1]);
    bad.fragments.push_back(c.fragments[1]);
    bad.fragments.back().select.points = {{1.0f, 1.0f}};  // the textured paper: background
    EXPECT_THROW(composer.render(bad, false), InvalidArgument);
    c.fragments.push_back(c.fragments[1]);
    c.fragments.back().transform.rotate = -20.0f;
    const compose::ComposeResult held = composer.render(c, false);
    const compose::ComposeResult fresh = compose::render_composition(c, {}, {}, ops::Exec::gpu(context()));
    EXPECT_TRUE(std::equal(held.image.data().begin(), held.image.data().end(), fresh.image.data().begin()));
}

// Values only the source image or the fragment can judge are refused by the render, naming the path
// (issue 21: 1e30 and 1e9 were accepted and composed nothing).

}  // namespace
}  // namespace celkit::test
