// The bundled character sample's rig (sample_character.hpp).
#include "sample_character.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace celkit::sample {

namespace {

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

// Rest pose (frame 1) joints, frame pixels.
const Vec2 neck{360, 195};
const Vec2 back_shoulder{315, 221}, back_elbow{262, 284}, back_wrist{246, 336}, back_hand{240, 357};
const Vec2 front_shoulder{408, 216}, front_elbow{458, 284}, front_wrist{474, 336}, front_hand{480, 357};
const Vec2 ball_centre{222, 400};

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

}  // namespace

Pose pose_for_frame(int k)
{
    const double t = k;
    return {{2.0 * t, 1.2 * std::sin(0.8 * t)}, 1.1 * t, -0.8 * t, 5.5 * t, 0.9 * t};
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

}  // namespace celkit::sample
