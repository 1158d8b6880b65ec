// The bundled character sample's rig (tools/make_sample.cpp): the character's parts as signed distance
// fields in their rest coordinates and the pose of each frame.
//
// Drawing model: every part (head, hair, shirt, sleeves, ...) is a signed distance field in its own rest
// coordinates (frame 1), placed in the frame by a smooth bend (sleeve, trousers; see Bend) and a rigid
// transform. Parts are drawn back to front, each erasing what lies behind it (its fill is paper) and then
// inking its outline, so a part in front hides the outline of the part behind it, as in a drawing with
// overlapping parts (what the depth constraints order). Ink coverage is computed from the distance to the
// outline with a smooth 1-px falloff; the stroke width varies with fixed-seed noise along the stroke and is
// thicker on the character's outer contour. A point of a part is a material point: its rest coordinates
// say where it is in every frame, which is the ground truth of the motion.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "sample_geometry.hpp"

namespace celkit::sample {

inline constexpr int frame_width = 720;
inline constexpr int frame_height = 576;
inline constexpr int frame_count = 12;

enum LabelIndex { paper, skin, hair, shirt, sleeve, trousers, shoes, ball, label_count };

// An open stroke inside a part (mouth, nose, creases): a polyline whose width tapers towards its ends.
struct Stroke {
    std::vector<Vec2> points;
    double width = 2.5;
};

// A smooth non-rigid change of a part's shape, in part coordinates: `forward` takes a point of the rest
// shape (frame 1) to where it lies in this pose, `inverse` undoes it. Empty for a rigid part.
struct Bend {
    std::function<Vec2(Vec2)> forward, inverse;
};

struct Part {
    int label = 0;  // index into the scene's labels (also the ground truth written by --truth)
    Rigid to_frame;
    Bend bend;
    Shape shape;             // rest coordinates (part coordinates before the bend)
    std::vector<Vec2> gaps;  // rest coordinates near the outline: the ink breaks there (1-2 px)
    std::vector<Stroke> strokes;
    std::vector<Shape> blobs;  // solid ink (eyes, buttons)
    std::uint32_t seed = 1;

    Rigid to_part;                                    // filled in by prepare()
    std::vector<std::pair<Vec2, Vec2>> gap_frames;    // gap centre on the outline, outline tangent
    std::vector<std::array<double, 4>> stroke_boxes;  // x0, y0, x1, y1 beyond which a stroke has no ink

    // A frame point in rest coordinates (the material point under it), and back.
    Vec2 rest_point(Vec2 frame_point) const
    {
        const Vec2 local = to_part.apply(frame_point);
        return bend.inverse ? bend.inverse(local) : local;
    }
    Vec2 frame_point(Vec2 rest) const { return to_frame.apply(bend.forward ? bend.forward(rest) : rest); }

    // Signed distance with a slight hand-drawn wobble (noise in part coordinates, so it moves with the part).
    double distance(Vec2 local) const
    {
        return shape(local) + 0.45 * value_noise(local.x / 19.0, local.y / 19.0, seed);
    }

    Vec2 gradient(Vec2 q) const
    {
        const double e = 0.25;
        return {(distance(q + Vec2{e, 0}) - distance(q - Vec2{e, 0})) / (2 * e),
                (distance(q + Vec2{0, e}) - distance(q - Vec2{0, e})) / (2 * e)};
    }

    void prepare()
    {
        to_part = to_frame.inverse();
        for (Vec2 g : gaps) {
            for (int i = 0; i < 6; ++i) {  // Newton steps onto the outline
                const Vec2 n = gradient(g);
                g = g - n * (distance(g) / std::max(dot(n, n), 1e-6));
            }
            const Vec2 n = gradient(g);
            const double len = std::max(length(n), 1e-6);
            gap_frames.push_back({g, Vec2{-n.y / len, n.x / len}});
        }
        for (const Stroke& s : strokes) {  // coverage is 0 beyond half the widest width + 0.5 px
            const double r = (s.width + 0.3) * 0.5 + 1.0;
            std::array<double, 4> box{1e30, 1e30, -1e30, -1e30};
            for (const Vec2 v : s.points)
                box = {std::min(box[0], v.x - r), std::min(box[1], v.y - r), std::max(box[2], v.x + r),
                       std::max(box[3], v.y + r)};
            stroke_boxes.push_back(box);
        }
    }
};

struct Pose {
    Vec2 body;             // upper body offset, pixels
    double head_tilt = 0;  // degrees about the neck
    double front_swing = 0, front_bend = 0, back_swing = 0;
};

// Frame k (0-based): smooth, small changes between consecutive frames (under 7 px anywhere). Per frame the
// body drifts 2 px right (and bobs), the head tilts 1.1 degrees, the back arm swings out 0.9 degrees; the
// front arm swings out 0.8 degrees at the shoulder while the forearm bends in 5.5 degrees at the elbow, so
// the hand comes to the hip across the shirt's edge (hiding the shirt there), the upper arm uncovers shirt
// near the armpit, and from frame 5 on the arm and the body enclose a hole of paper. Frame 1 is the rest
// pose: every transform is the identity (and frame01.png stays as it was drawn before there was motion).
Pose pose_for_frame(int k);

// The parts of a pose, back to front, prepared.
std::vector<Part> build_character(const Pose& pose);

}  // namespace celkit::sample
