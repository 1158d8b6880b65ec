// The bundled character sample's scene (tools/make_sample.cpp): its labels, the scribbles and depth
// constraints on frame 1, shading and effects, as a celkit::Scene that save_scene writes.
#pragma once

#include <filesystem>

#include "celkit/core/scene.hpp"
#include "sample_raster.hpp"

namespace celkit::sample {

// The scene of the frames frame01.png .. frame12.png and the textures textures/*.png in `dir`.
Scene sample_scene(const std::filesystem::path& dir);

// Every scribble (but the sloppy one's overshoot) must lie inside its region of frame 1, away from ink,
// and every depth point inside a region: catches a scribble left behind by an edit of the drawing.
void check_scene_against(const Rendered& frame1);

}  // namespace celkit::sample
