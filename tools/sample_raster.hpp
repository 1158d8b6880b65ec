// The bundled character sample's rasteriser (sample_character.hpp's parts into frame images): ink from
// each part's outline, strokes and blobs, back to front, and the ground-truth label of every pixel.
#pragma once

#include <cstddef>
#include <vector>

#include "celkit/core/image.hpp"
#include "sample_character.hpp"

namespace celkit::sample {

// A pose's parts and, for each 16x16 tile of the frame, the parts that can reach it: a part farther than
// 12 px from every pixel centre of a tile changes none of its pixels (see render), so it is left out.
struct Frame {
    static constexpr int tile = 16;
    static constexpr int tiles_x = (frame_width + tile - 1) / tile, tiles_y = (frame_height + tile - 1) / tile;

    std::vector<Part> parts;
    std::vector<std::vector<std::size_t>> tile_parts;
    std::vector<std::size_t> all_parts;

    explicit Frame(std::vector<Part> parts_in);

    // The parts that can reach p, back to front.
    const std::vector<std::size_t>& candidates(Vec2 p) const
    {
        if (p.x < 0.0 || p.y < 0.0 || p.x >= frame_width || p.y >= frame_height) return all_parts;
        return tile_parts[static_cast<std::size_t>(static_cast<int>(p.y) / tile * tiles_x +
                                                   static_cast<int>(p.x) / tile)];
    }

    // Whether a part drawn after part `behind` holds p inside.
    bool covered(Vec2 p, std::size_t behind) const
    {
        for (const std::size_t i : candidates(p))
            if (i > behind && parts[i].distance(parts[i].rest_point(p)) < 0.0) return true;
        return false;
    }
};

struct Rendered {
    ImageF art;              // grey, paper 1
    ImageF truth;            // label of the topmost part whose inside holds the pixel centre (0: paper)
    std::vector<int> owner;  // index of that part (-1: paper), row-major
};

Rendered render(const Frame& frame);

}  // namespace celkit::sample
