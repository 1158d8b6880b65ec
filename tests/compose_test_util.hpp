// The composition tests' shared inputs (test_compose.cpp, test_composer.cpp, test_composition_file.cpp):
// the generated cartoon (tools/segment_cartoon.hpp, no noise) written once per process, its shirt as a
// fragment, and a two-fragment composition.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "celkit/compose/composition.hpp"
#include "celkit/core/image_io.hpp"
#include "segment_cartoon.hpp"

namespace celkit::test {

inline const std::filesystem::path& source_file()
{
    static const std::filesystem::path path = [] {
        const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("celkit_compose_" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir);
        sample::CartoonOptions o;
        o.noise = 0.0f;
        io::write_png(dir / "cartoon.png", sample::make_cartoon(o, sample::default_cartoon_shapes()).image);
        return dir / "cartoon.png";
    }();
    return path;
}

// The shirt (a 108 x 38 box centred at (128, 182.4) with a 4 px outline) and its axis.
inline compose::FragmentSpec shirt(compose::Mode mode)
{
    compose::FragmentSpec f;
    f.source = source_file();
    f.source_name = "cartoon.png";
    f.select.points = {{128.0f, 190.0f}};
    f.mode = mode;
    f.scribble_source = f.scribble_target = {{80.0f, 182.0f}, {176.0f, 182.0f}};
    return f;
}

// Two shirts: one bent along a curved target, one rigidly turned 30 degrees (and then `scale`d and
// mirrored as asked) to the right.
inline compose::Composition bent_and_turned(int width, int height, float scale, bool mirror)
{
    compose::FragmentSpec bent = shirt(compose::Mode::uniform);
    bent.scribble_target = {{60.0f, 100.0f}, {110.0f, 80.0f}, {150.0f, 110.0f}};
    compose::FragmentSpec turned = shirt(compose::Mode::rigid);
    turned.select.points = {{250.0f, 60.0f}};
    turned.transform.rotate = 30.0f;
    turned.transform.scale = scale;
    turned.transform.mirror = mirror;
    compose::Composition c;
    c.width = width, c.height = height;
    c.fragments = {bent, turned};
    return c;
}

}  // namespace celkit::test
