// `celkit-make-sample [OUT_DIR] [--truth DIR]`: writes the bundled character sample (default
// assets/samples/character): frame01..12.png, 720x576 grey inked line art of a small cartoon character in a
// slowly changing pose (the front arm swings in to the hip across the shirt, the body drifts, the head
// tilts), four small tileable RGB textures, and scene.json, which paints the frames (labels, scribbles,
// depth, shading). --truth writes the ground truth for tests: labels and the motion of every drawn point.
// The same bytes on every run: all randomness is fixed-seed hash noise.
//
// Drawing model: every part (head, hair, shirt, sleeves, ...) is a signed distance field in its own rest
// coordinates (frame 1), placed in the frame by a smooth bend (sleeve, trousers; see Bend) and a rigid
// transform. Parts are drawn back to front, each erasing what lies behind it (its fill is paper) and then
// inking its outline, so a part in front hides the outline of the part behind it, as in a drawing with
// overlapping parts (what the depth constraints order). Ink coverage is computed from the distance to the
// outline with a smooth 1-px falloff; the stroke width varies with fixed-seed noise along the stroke and is
// thicker on the character's outer contour. A point of a part is a material point: its rest coordinates
// say where it is in every frame, which is the ground truth of the motion.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "celkit/core/error.hpp"
#include "celkit/core/image.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/scene.hpp"
#include "sample_geometry.hpp"
#include "sample_textures.hpp"

namespace {

using namespace celkit::sample;
using celkit::ImageF;
namespace fs = std::filesystem;

constexpr int frame_width = 720;
constexpr int frame_height = 576;
constexpr int frame_count = 12;

// ---- strokes and parts --------------------------------------------------------------------------------

// An open stroke inside a part (mouth, nose, creases): a polyline whose width tapers towards its ends.
struct Stroke {
    std::vector<Vec2> points;
    double width = 2.5;
};

Vec2 bezier(Vec2 a, Vec2 b, Vec2 c, Vec2 d, double t)
{
    const double u = 1.0 - t;
    return a * (u * u * u) + b * (3.0 * u * u * t) + c * (3.0 * u * t * t) + d * (t * t * t);
}

Stroke curve(Vec2 a, Vec2 b, Vec2 c, Vec2 d, double width)
{
    Stroke s{{}, width};
    for (int i = 0; i <= 24; ++i) s.points.push_back(bezier(a, b, c, d, i / 24.0));
    return s;
}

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

// Ink coverage of a stroke of `width` at distance `d` from its centre line: a smooth 1-px edge.
double stroke_coverage(double d, double width)
{
    return smooth(clamp01(width * 0.5 - d + 0.5));
}

// Distance to a polyline and the normalised arc length of the nearest point.
std::pair<double, double> polyline_distance(Vec2 p, const std::vector<Vec2>& pts)
{
    double total = 0.0;
    for (std::size_t i = 1; i < pts.size(); ++i) total += length(pts[i] - pts[i - 1]);
    double best = 1e30, best_s = 0.0, run = 0.0;
    for (std::size_t i = 1; i < pts.size(); ++i) {
        const Vec2 e = pts[i] - pts[i - 1];
        const double seg = length(e);
        const double h = seg > 0.0 ? clamp01(dot(p - pts[i - 1], e) / (seg * seg)) : 0.0;
        const double d = length(p - pts[i - 1] - e * h);
        if (d < best) {
            best = d;
            best_s = total > 0.0 ? (run + h * seg) / total : 0.5;
        }
        run += seg;
    }
    return {best, best_s};
}

// ---- the character ------------------------------------------------------------------------------------

enum LabelIndex { paper, skin, hair, shirt, sleeve, trousers, shoes, ball, label_count };

// Rest pose (frame 1) joints, frame pixels.
const Vec2 neck{360, 195};
const Vec2 back_shoulder{315, 221}, back_elbow{262, 284}, back_wrist{246, 336}, back_hand{240, 357};
const Vec2 front_shoulder{408, 216}, front_elbow{458, 284}, front_wrist{474, 336}, front_hand{480, 357};
const Vec2 ball_centre{222, 400};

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
Pose pose_for_frame(int k)
{
    const double t = k;
    return {{2.0 * t, 1.2 * std::sin(0.8 * t)}, 1.1 * t, -0.8 * t, 5.5 * t, 0.9 * t};
}

// A joint of a bending part: rest points turn about `pivot` by `degrees` times a weight that goes
// smoothly from 0 to 1 as the point's offset from the pivot along `axis` goes from `start` to `end`.
struct Joint {
    Vec2 pivot, axis;
    double degrees = 0, start = 0, end = 1;
    Rigid turn(Vec2 rest, double sign) const
    {
        return rotation_about(pivot,
                              sign * degrees * smooth(clamp01((dot(rest - pivot, axis) - start) / (end - start))));
    }
};

// A limb bending at its joints (listed from the body outwards): the rest point q goes to
// J1(q) J2(q) ... q, each joint turning by its weight at q, so a point past every band moves rigidly with the
// last bone. The inverse is a fixed-point iteration, a contraction as long as the weights change slowly for
// the limb's radius.
Bend limb_bend(std::vector<Joint> joints)
{
    return {[=](Vec2 q) {
                Vec2 p = q;
                for (auto j = joints.rbegin(); j != joints.rend(); ++j) p = j->turn(q, 1.0).apply(p);
                return p;
            },
            [=](Vec2 p) {
                Vec2 q = p;
                for (int i = 0; i < 40; ++i) {
                    Vec2 next = p;
                    for (const Joint& j : joints) next = j.turn(q, -1.0).apply(next);
                    const bool done = length(next - q) < 1e-9;
                    q = next;
                    if (done) break;
                }
                return q;
            }};
}

// The front sleeve: it turns about the shoulder below the cap (the cap stays on the shirt's shoulder)
// and bends at the elbow across a 60-px band along the bisector of the two arm directions.
Bend sleeve_bend(Vec2 shoulder, Vec2 elbow, Vec2 wrist, double swing, double bend)
{
    const Vec2 upper = (elbow - shoulder) * (1.0 / length(elbow - shoulder));
    const Vec2 lower = (wrist - elbow) * (1.0 / length(wrist - elbow));
    const Vec2 axis = (upper + lower) * (1.0 / length(upper + lower));
    return limb_bend({{shoulder, upper, swing, -6.0, 30.0}, {elbow, axis, bend, -30.0, 30.0}});
}

// The trousers shear with the upper body: the waistband (y <= 340) moves by `waist`, the hems (y = 500)
// stay with the feet, smoothly in between.
Bend waist_shear(Vec2 waist)
{
    auto weight = [](double y) { return smooth(clamp01((500.0 - y) / 160.0)); };
    return {[=](Vec2 q) { return q + waist * weight(q.y); },
            [=](Vec2 p) {
                double y = p.y;  // solves y + waist.y * weight(y) = p.y (|waist.y| < 1: a strong contraction)
                for (int i = 0; i < 8; ++i) y = p.y - waist.y * weight(y);
                return Vec2{p.x - waist.x * weight(y), y};
            }};
}

Shape ellipse(Vec2 c, double rx, double ry)
{
    return [=](Vec2 p) { return sd_ellipse(p, c, rx, ry); };
}

Shape hand_shape(Vec2 centre, Vec2 thumb)
{
    return [=](Vec2 p) { return smooth_union(sd_ellipse(p, centre, 18, 17), sd_ellipse(p, thumb, 7, 9), 5.0); };
}

Shape arm_shape(Vec2 s, Vec2 e, Vec2 w)
{
    return [=](Vec2 p) { return smooth_union(sd_capsule(p, s, e, 23, 19), sd_capsule(p, e, w, 19, 17), 6.0); };
}

std::vector<Part> build_character(const Pose& pose)
{
    std::vector<Part> parts;
    parts.reserve(16);  // `add` hands out references
    auto add = [&](int label, Rigid to_frame, Shape shape, std::uint32_t seed) -> Part& {
        Part p;
        p.label = label;
        p.to_frame = to_frame;
        p.shape = std::move(shape);
        p.seed = seed;
        parts.push_back(std::move(p));
        return parts.back();
    };
    const Rigid body = translation(pose.body);
    const Rigid legs = translation(pose.body * 0.5);
    const Rigid head = compose(body, rotation_about(neck, pose.head_tilt));
    const Rigid back_arm = compose(body, rotation_about(back_shoulder, pose.back_swing));
    const Rigid front_arm = compose(body, rotation_about(front_shoulder, pose.front_swing));
    const Rigid front_forearm = compose(front_arm, rotation_about(front_elbow, pose.front_bend));

    // Back to front.
    add(ball, back_arm, ellipse(ball_centre, 38, 38), 11).gaps = {{ball_centre.x - 37, ball_centre.y + 10}};

    Part& bhand = add(skin, back_arm, hand_shape(back_hand, back_hand + Vec2{17, -1}), 12);
    bhand.strokes = {
        curve(back_hand + Vec2{-8, 8}, back_hand + Vec2{-3, 12}, back_hand + Vec2{3, 12}, back_hand + Vec2{8, 9}, 1.8)};

    add(sleeve, back_arm, arm_shape(back_shoulder, back_elbow, back_wrist), 13);

    {
        // Waist follows the upper body, the hems stay with the feet (the legs lean a little).
        static const std::vector<Vec2> outline{{304, 340}, {416, 340}, {424, 500}, {374, 500},
                                               {360, 416}, {346, 500}, {296, 500}};
        Part& t = add(
            trousers, legs, [](Vec2 p) { return sd_polygon(p, outline) - 4.0; }, 14);
        t.strokes = {curve({360, 373}, {360.5, 385}, {360, 395}, {359, 404}, 2.0),
                     curve({318, 452}, {322, 462}, {323, 472}, {321, 482}, 1.8),
                     curve({402, 452}, {398, 462}, {397, 472}, {399, 482}, 1.8)};
        t.gaps = {{296.5, 470}};
        const Vec2 waist = pose.body * 0.5;
        if (waist.x != 0.0 || waist.y != 0.0) t.bend = waist_shear(waist);
    }

    for (const double side : {-1.0, 1.0}) {
        const Vec2 c{360 + side * 52, 508};
        Part& s = add(
            shoes, legs,
            [c, side](Vec2 p) {
                return std::max(sd_ellipse(p, c + Vec2{side * 4, 0}, 40, 19), p.y - (c.y + 13));
            },
            side < 0 ? 15u : 16u);
        s.strokes = {curve(c + Vec2{-side * 14, -12}, c + Vec2{-side * 8, -7}, c + Vec2{-side * 2, -7},
                           c + Vec2{side * 3, -11}, 1.8)};
    }

    {
        static const std::vector<Vec2> outline{{320, 208}, {400, 208}, {414, 352}, {306, 352}};
        Part& s = add(
            shirt, body, [](Vec2 p) { return sd_polygon(p, outline) - 18.0; }, 17);
        s.blobs = {ellipse({360, 262}, 3.2, 3.2), ellipse({360, 306}, 3.2, 3.2)};
        s.gaps = {{289, 330}};
    }

    for (const double side : {-1.0, 1.0}) {
        const Vec2 c{360 + side * 70, 148};
        Part& e = add(skin, head, ellipse(c, 15, 19), side < 0 ? 18u : 19u);
        e.strokes = {
            curve(c + Vec2{side * 1, -7}, c + Vec2{side * 6, -5}, c + Vec2{side * 6, 4}, c + Vec2{side * 1, 7}, 1.8)};
    }

    {
        Part& h = add(skin, head, ellipse({360, 122}, 68, 74), 20);
        h.blobs = {ellipse({336, 128}, 6.5, 10), ellipse({384, 128}, 6.5, 10)};
        h.strokes = {curve({334, 163}, {346, 178}, {374, 178}, {386, 163}, 2.6),
                     curve({358, 136}, {366, 144}, {366, 151}, {357, 152}, 2.0),
                     curve({324, 110}, {330, 105}, {340, 104}, {347, 107}, 2.2),
                     curve({373, 107}, {380, 104}, {390, 105}, {396, 110}, 2.2)};
    }

    {
        // Hair: a cap over the head whose lower edge is a wavy fringe, with a tuft on top.
        auto fringe = [](double x) {
            const double u = x - 360.0;
            return 84.0 + 0.0095 * u * u + 5.0 * std::sin(u * 0.21);
        };
        auto hair_shape = [fringe](Vec2 p) {
            const double slope = (fringe(p.x + 0.5) - fringe(p.x - 0.5));
            const double below_fringe = (p.y - fringe(p.x)) / std::sqrt(1.0 + slope * slope);
            const double cap = std::max(sd_ellipse(p, {360, 106}, 79, 70), below_fringe);
            return smooth_union(cap, sd_capsule(p, {352, 42}, {380, 18}, 10, 3), 8.0);
        };
        Part& h = add(hair, head, hair_shape, 21);
        h.strokes = {curve({330, 70}, {338, 58}, {350, 50}, {364, 47}, 1.8),
                     curve({390, 62}, {396, 70}, {402, 78}, {404, 90}, 1.8)};
        h.gaps = {{372, fringe(372)}};
    }

    Part& fhand = add(skin, front_forearm, hand_shape(front_hand, front_hand + Vec2{-17, -1}), 22);
    fhand.strokes = {curve(front_hand + Vec2{8, 8}, front_hand + Vec2{3, 12}, front_hand + Vec2{-3, 12},
                           front_hand + Vec2{-8, 9}, 1.8)};

    {
        Part& a = add(sleeve, body, arm_shape(front_shoulder, front_elbow, front_wrist), 23);
        a.gaps = {{416, 244}};
        if (pose.front_swing != 0.0 || pose.front_bend != 0.0)
            a.bend = sleeve_bend(front_shoulder, front_elbow, front_wrist, pose.front_swing, pose.front_bend);
    }

    for (Part& p : parts) p.prepare();
    return parts;
}

// A pose's parts and, for each 16x16 tile of the frame, the parts that can reach it: a part farther than
// 12 px from every pixel centre of a tile changes none of its pixels (see render), so it is left out.
struct Frame {
    static constexpr int tile = 16;
    static constexpr int tiles_x = (frame_width + tile - 1) / tile, tiles_y = (frame_height + tile - 1) / tile;

    std::vector<Part> parts;
    std::vector<std::vector<std::size_t>> tile_parts;
    std::vector<std::size_t> all_parts;

    explicit Frame(std::vector<Part> parts_in) : parts(std::move(parts_in))
    {
        for (std::size_t i = 0; i < parts.size(); ++i) all_parts.push_back(i);
        // Cut-off at the tile centre: 12 px plus the half diagonal (11.3 px) twice over, as the wobbled,
        // bent distances change by up to ~1.3 px per px (the shape distances are 1-Lipschitz or close).
        const double reach = 12.0 + 2.0 * tile * std::numbers::sqrt2 / 2.0;
        for (int ty = 0; ty < tiles_y; ++ty)
            for (int tx = 0; tx < tiles_x; ++tx) {
                const Vec2 centre{(tx + 0.5) * tile, (ty + 0.5) * tile};
                auto& list = tile_parts.emplace_back();
                for (std::size_t i = 0; i < parts.size(); ++i)
                    if (parts[i].distance(parts[i].rest_point(centre)) <= reach) list.push_back(i);
            }
    }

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

Rendered render(const Frame& frame)
{
    Rendered out{ImageF(frame_width, frame_height, 1, 1.0f), ImageF(frame_width, frame_height, 1, 0.0f),
                 std::vector<int>(static_cast<std::size_t>(frame_width) * frame_height, -1)};
    std::vector<double> d(frame.parts.size());
    std::vector<Vec2> local(frame.parts.size());
    for (int y = 0; y < frame_height; ++y)
        for (int x = 0; x < frame_width; ++x) {
            const Vec2 p{x + 0.5, y + 0.5};
            const auto& candidates = frame.candidates(p);
            double all = 1e30;
            for (const std::size_t i : candidates) {
                local[i] = frame.parts[i].rest_point(p);
                d[i] = frame.parts[i].distance(local[i]);
                all = std::min(all, d[i]);
            }
            if (all > 12.0) continue;  // far from the character: paper
            double ink = 0.0;
            int top = -1;
            for (const std::size_t i : candidates) {
                const Part& part = frame.parts[i];
                if (d[i] > 8.0) continue;
                const Vec2 q = local[i];
                ink *= 1.0 - clamp01(0.5 - d[i]);  // the part's paper hides what lies behind it
                if (d[i] < 0.0) top = static_cast<int>(i);
                // Outer contour (no other part around) 4-5 px, inner contours 2-3 px, +-14% noise.
                const double outer = clamp01(1.0 + (all - d[i]) / 6.0);
                const double noise = value_noise(q.x / 23.0, q.y / 23.0, part.seed + 100);
                const double width = std::clamp(mix(2.4, 4.5, outer) * (1.0 + 0.14 * noise), 2.0, 5.0);
                double cover = stroke_coverage(std::abs(d[i]), width);
                for (const auto& [g, tangent] : part.gap_frames) {
                    const Vec2 r = q - g;
                    if (std::abs(dot(r, Vec2{-tangent.y, tangent.x})) < 8.0)
                        cover *= smooth(clamp01(std::abs(dot(r, tangent)) - 1.25 + 0.5));
                }
                ink = std::max(ink, cover);
                for (std::size_t k = 0; k < part.strokes.size(); ++k) {
                    const auto& box = part.stroke_boxes[k];
                    if (q.x < box[0] || q.y < box[1] || q.x > box[2] || q.y > box[3]) continue;
                    const Stroke& s = part.strokes[k];
                    const auto [dist, along] = polyline_distance(q, s.points);
                    const double taper = 0.35 + 0.65 * std::sin(std::numbers::pi * along);
                    ink = std::max(ink, stroke_coverage(dist, s.width * taper + 0.3));
                }
                for (const Shape& b : part.blobs) ink = std::max(ink, smooth(clamp01(0.5 - b(q))));
            }
            out.art.at(x, y) = static_cast<float>(1.0 - ink);
            out.truth.at(x, y) = static_cast<float>(top < 0 ? paper : frame.parts[static_cast<std::size_t>(top)].label);
            out.owner[static_cast<std::size_t>(y) * frame_width + x] = top;
        }
    return out;
}

// ---- the scene ----------------------------------------------------------------------------------------

const char* const label_names[label_count] = {"paper", "skin", "hair", "shirt", "sleeve", "trousers", "shoes", "ball"};

struct SampleScribble {
    int label;
    std::vector<Vec2> points;
    double width;
    bool sloppy = false;  // crosses a line on purpose (LazyBrush cuts it off there)
};

// Frame 1 coordinates (the rest pose).
std::vector<SampleScribble> sample_scribbles()
{
    return {
        {paper, {{30, 12}, {690, 12}, {690, 560}, {30, 560}, {30, 60}}, 4},
        {hair, {{352, 66}, {384, 63}}, 4},
        {skin, {{318, 140}, {322, 168}}, 4},  // face
        {skin, {{291, 154}, {292, 160}}, 3},  // ears
        {skin, {{434, 154}, {433, 160}}, 3},
        {skin, {{229, 356}, {236, 358}}, 3},  // hands
        {skin, {{484, 358}, {491, 356}}, 3},
        {shirt, {{340, 236}, {348, 296}}, 5},
        {shirt, {{328, 318}, {346, 342}}, 4},
        {sleeve, {{286, 240}, {266, 286}, {254, 318}}, 4},
        {sleeve, {{418, 232}, {456, 288}, {467, 322}}, 4},
        {trousers, {{330, 400}, {332, 440}}, 4},
        {trousers, {{392, 400}, {390, 440}}, 4},
        {trousers, {{340, 398}, {344, 362}}, 3, true},  // sloppy: runs 8 px up into the shirt
        {shoes, {{290, 506}, {312, 508}}, 4},
        {shoes, {{398, 508}, {420, 506}}, 4},
        {ball, {{208, 396}, {230, 412}}, 5},
    };
}

struct SampleDepth {
    std::vector<Vec2> points;  // front, back; or the equal points
    std::vector<int> labels;   // the label of each point's region (checked against the drawing)
    bool equal = false;
};

std::vector<SampleDepth> sample_depth()
{
    return {
        {{{440, 262}, {372, 250}}, {sleeve, shirt}},    // front sleeve in front of the shirt
        {{{345, 186}, {360, 225}}, {skin, shirt}},      // head in front of the shirt
        {{{306, 272}, {272, 270}}, {shirt, sleeve}},    // shirt in front of the back sleeve
        {{{232, 356}, {218, 410}}, {skin, ball}},       // back hand in front of the ball
        {{{468, 326}, {487, 358}}, {sleeve, skin}},     // front sleeve in front of the front hand
        {{{300, 506}, {330, 470}}, {shoes, trousers}},  // shoe in front of the trousers
        {{{369, 64}, {321, 150}}, {hair, skin}, true},  // hair and face at one depth
    };
}

std::string number(double v)
{
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", std::round(v * 10.0) / 10.0);
    return buffer;
}

std::string point_text(Vec2 p)
{
    return "[" + number(p.x) + ", " + number(p.y) + "]";
}

std::string points_text(const std::vector<Vec2>& points)
{
    std::string s = "[";
    for (std::size_t i = 0; i < points.size(); ++i) s += (i ? ", " : "") + point_text(points[i]);
    return s + "]";
}

std::string scene_json()
{
    std::string s = "{\n  \"frames\": [";
    for (int k = 1; k <= frame_count; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "%s\"frame%02d.png\"", k > 1 ? ", " : "", k);
        s += name;
    }
    s += "],\n  \"labels\": [\n";
    const char* const label_lines[label_count] = {
        R"({"name": "paper", "transparent": true})",
        R"({"name": "skin", "color": "#f4c7a1"})",
        R"({"name": "hair", "color": "#a5522e"})",
        R"({"name": "shirt", "texture": "textures/cloth.png"})",
        R"({"name": "sleeve", "texture": "textures/stripes.png"})",
        R"({"name": "trousers", "texture": "textures/noise.png"})",
        R"({"name": "shoes", "color": "#5a3a2e"})",
        R"({"name": "ball", "texture": "textures/dots.png", "scale": 0.75})",
    };
    for (int i = 0; i < label_count; ++i)
        s += std::string("    ") + label_lines[i] + (i + 1 < label_count ? ",\n" : "\n");
    s += "  ],\n  \"scribbles\": [\n";
    const auto scribbles = sample_scribbles();
    for (std::size_t i = 0; i < scribbles.size(); ++i)
        s += std::string("    {\"label\": \"") + label_names[scribbles[i].label] +
             "\", \"points\": " + points_text(scribbles[i].points) + ", \"width\": " + number(scribbles[i].width) +
             "}" + (i + 1 < scribbles.size() ? ",\n" : "\n");
    s += "  ],\n  \"depth\": [\n";
    const auto depth = sample_depth();
    for (std::size_t i = 0; i < depth.size(); ++i) {
        s += depth[i].equal ? "    {\"equal\": " + points_text(depth[i].points) + "}"
                            : "    {\"front\": " + point_text(depth[i].points[0]) +
                                  ", \"back\": " + point_text(depth[i].points[1]) + "}";
        s += i + 1 < depth.size() ? ",\n" : "\n";
    }
    s += "  ],\n"
         "  \"shading\": {\"light\": [-0.4, -0.5, 0.77], \"ambient\": 0.25},\n"
         "  \"rounding\": {\"strength\": 0.5},\n"
         "  \"occlusion\": {\"radius\": 10, \"strength\": 0.5},\n"
         "  \"fps\": 12\n"
         "}\n";
    return s;
}

// Every scribble (but the sloppy one's overshoot) must lie inside its region of frame 1, away from ink,
// and every depth point inside a region: catches a scribble left behind by an edit of the drawing.
void check_scene_against(const Rendered& frame1)
{
    auto label_at = [&](Vec2 p) {
        return static_cast<int>(frame1.truth.at(static_cast<int>(p.x), static_cast<int>(p.y)));
    };
    for (const SampleScribble& s : sample_scribbles()) {
        if (s.sloppy) continue;
        for (std::size_t i = 0; i + 1 < s.points.size(); ++i)
            for (int k = 0; k <= 20; ++k) {
                const Vec2 p = s.points[i] + (s.points[i + 1] - s.points[i]) * (k / 20.0);
                if (label_at(p) != s.label || frame1.art.at(static_cast<int>(p.x), static_cast<int>(p.y)) < 0.9f)
                    throw celkit::InvalidArgument("scribble for " + std::string(label_names[s.label]) + " at " +
                                                  point_text(p) + " is not inside its region (found " +
                                                  label_names[label_at(p)] + ")");
            }
    }
    for (const SampleDepth& d : sample_depth())
        for (std::size_t i = 0; i < d.points.size(); ++i) {
            const Vec2 p = d.points[i];
            if (label_at(p) != d.labels[i] || frame1.art.at(static_cast<int>(p.x), static_cast<int>(p.y)) < 0.9f)
                throw celkit::InvalidArgument("depth point " + point_text(p) + " is not inside a " +
                                              label_names[d.labels[i]] + " region (found " + label_names[label_at(p)] +
                                              ")");
        }
}

std::string frame_name(const char* stem, int k, const char* extension = ".png")
{
    char name[32];
    std::snprintf(name, sizeof name, "%s%02d%s", stem, k, extension);
    return name;
}

// Ground truth of the motion (--truth). For every pixel centre p of frame K inside a part (the part whose
// label truthKK.png holds), q = the rest point of that part under p, and:
//   flowKK_LL.exr (L = K + 1), channels R, G: where q lies in frame L, in pixel coordinates (pixel (x, y)
//     has its centre at (x + 0.5, y + 0.5)); NaN where a part in front hides q in frame L, and on paper;
//   originKK.exr, channels R, G, B: where q lies in frame 1 (what drift-free texture coordinates give it,
//     in frame-1 pixels; the identity in frame 1) and B = 1 where q is visible in frame 1, 0 where a part in
//     front hides it there; NaN on paper.
enum class MotionMap { next_frame, frame1 };

struct MotionStats {
    double max_motion = 0.0;  // px per frame, over the part pixels visible in the next frame
    std::size_t moved = 0;    // part pixels of frames 1..11 visible in the next frame
    std::size_t hidden = 0;   // part pixels of frames 1..11 hidden in the next frame
    std::size_t unseen = 0;   // part pixels of frames 2..12 hidden in frame 1
};

ImageF motion_map(MotionMap kind, const Frame& from, const std::vector<int>& owner, const Frame& to, MotionStats& stats)
{
    const bool next = kind == MotionMap::next_frame;
    ImageF map(frame_width, frame_height, next ? 2 : 3, std::numeric_limits<float>::quiet_NaN());
    for (int y = 0; y < frame_height; ++y)
        for (int x = 0; x < frame_width; ++x) {
            const int owner_index = owner[static_cast<std::size_t>(y) * frame_width + x];
            if (owner_index < 0) continue;
            const auto part = static_cast<std::size_t>(owner_index);
            const Vec2 p{x + 0.5, y + 0.5};
            const Vec2 there = to.parts[part].frame_point(from.parts[part].rest_point(p));
            const bool visible = !to.covered(there, part);
            if (next) {
                ++(visible ? stats.moved : stats.hidden);
                if (!visible) continue;
                stats.max_motion = std::max(stats.max_motion, length(there - p));
            } else {
                stats.unseen += visible ? 0 : 1;
                map.at(x, y, 2) = visible ? 1.0f : 0.0f;
            }
            map.at(x, y, 0) = static_cast<float>(there.x);
            map.at(x, y, 1) = static_cast<float>(there.y);
        }
    return map;
}

int run(const fs::path& out_dir, const std::string& truth_dir)
{
    fs::create_directories(out_dir / "textures");
    if (!truth_dir.empty()) fs::create_directories(truth_dir);
    std::vector<Frame> frames;
    Rendered first, previous;
    MotionStats stats;
    for (int k = 1; k <= frame_count; ++k) {
        frames.emplace_back(build_character(pose_for_frame(k - 1)));
        Rendered frame = render(frames.back());
        celkit::io::write_png(out_dir / frame_name("frame", k), frame.art);
        if (!truth_dir.empty()) {
            const fs::path dir(truth_dir);
            ImageF pass = frame.truth;
            for (float& v : pass.data()) v /= 65535.0f;
            celkit::io::write_png(dir / frame_name("truth", k), pass, 16);
            celkit::io::write_exr(dir / frame_name("origin", k, ".exr"),
                                  motion_map(MotionMap::frame1, frames.back(), frame.owner, frames.front(), stats));
            if (k > 1)
                celkit::io::write_exr(
                    dir / (frame_name("flow", k - 1, "_") + frame_name("", k, ".exr")),
                    motion_map(MotionMap::next_frame, frames[frames.size() - 2], previous.owner, frames.back(), stats));
        }
        if (k == 1) first = frame;
        previous = std::move(frame);
    }
    celkit::io::write_png(out_dir / "textures/cloth.png", cloth_texture());
    celkit::io::write_png(out_dir / "textures/noise.png", noise_texture());
    celkit::io::write_png(out_dir / "textures/stripes.png", stripes_texture());
    celkit::io::write_png(out_dir / "textures/dots.png", dots_texture());

    check_scene_against(first);
    const std::string json = scene_json();
    const celkit::Scene scene = celkit::parse_scene(json, out_dir);  // refuse to write an invalid scene
    celkit::check_points_inside(scene, frame_width, frame_height);
    celkit::io::write_file_atomic(out_dir / "scene.json", std::as_bytes(std::span(json.data(), json.size())));
    std::printf("%s: %d frames %dx%d, 4 textures, scene.json (%zu labels, %zu scribbles, %zu depth constraints)\n",
                out_dir.string().c_str(), frame_count, frame_width, frame_height, scene.labels.size(),
                scene.scribbles.size(), scene.depth.size());
    if (!truth_dir.empty())
        std::printf(
            "%s: labels, motion (max %.2f px per frame; %zu part pixels move on, %zu are hidden in the next "
            "frame, %zu in frame 1)\n",
            truth_dir.c_str(), stats.max_motion, stats.moved, stats.hidden, stats.unseen);
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"celkit-make-sample - writes the bundled character sample (frames, textures, scene.json)"};
    std::string out_dir = "assets/samples/character";
    std::string truth_dir;
    app.add_option("out_dir", out_dir, "output directory")->capture_default_str();
    app.add_option(
        "--truth", truth_dir,
        "also write the ground truth here: truth01..12.png, 16-bit label indices of the drawn parts (as `celkit "
        "paint --labels`); flow01_02..11_12.exr, where each part pixel's material point is in the next frame "
        "(NaN: hidden there, or paper); origin01..12.exr, where it was in frame 1 (and whether visible there)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        return run(out_dir, truth_dir);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "celkit-make-sample: error: %s\n", e.what());
        return 1;
    }
}
