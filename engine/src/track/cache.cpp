// The animation chain's disk cache (track/cache.hpp).
#include "celkit/track/cache.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>

#include "celkit/core/hash.hpp"
#include "celkit/core/image_io.hpp"

namespace celkit::track {

namespace {

using json = nlohmann::json;

constexpr std::uint64_t kFileSeed = kFnvOffset;

std::string numbered(const char* stem, int frame, const char* ext)
{
    char name[64];
    std::snprintf(name, sizeof name, "%s_%03d.%s", stem, frame, ext);
    return name;
}

json point(const ScenePoint& p) { return json::array({p.x, p.y}); }
ScenePoint point(const json& j)
{
    const auto num = [](const json& v) { return v.is_null() ? std::numeric_limits<float>::quiet_NaN() : v.get<float>(); };
    return {num(j.at(0)), num(j.at(1))};
}

}  // namespace

std::vector<std::uint64_t> chain_keys(const std::filesystem::path& scene_file, const std::vector<std::filesystem::path>& frames,
                                      int last_frame, std::string_view options)
{
    // The format and celkit's version, then the options, the scene's bytes and each frame's bytes.
    std::uint64_t h = hash_bytes("celkit-cache-2 " CELKIT_VERSION_TEXT);
    h = hash_bytes(options, hash_bytes("\n", h));
    h = hash_file(scene_file, hash_bytes("\n", h));
    std::vector<std::uint64_t> keys;
    for (int k = 0; k < last_frame; ++k) keys.push_back(h = hash_file(frames[static_cast<std::size_t>(k)], h));
    return keys;
}

void save_state(const std::filesystem::path& dir, const FrameState& s, std::uint64_t key)
{
    std::filesystem::create_directories(dir);
    ImageF labels(s.labels.width(), s.labels.height(), 1);
    for (std::size_t i = 0; i < labels.data().size(); ++i) labels.data()[i] = static_cast<float>(s.labels.data()[i]) / 65535.0f;
    const std::filesystem::path labels_file = dir / numbered("labels", s.frame, "png");
    const std::filesystem::path coords_file = dir / numbered("coords", s.frame, "exr");
    io::write_png(labels_file, labels, 16);
    io::write_exr(coords_file, s.coords);
    json j;
    j["key"] = std::to_string(key);
    // The manifest, written last, holds the images' checksums: another run that replaced them (killed
    // before its manifest, or writing the same frame at once) leaves an entry that no longer checks.
    j["labels_hash"] = std::to_string(hash_file(labels_file, kFileSeed));
    j["coords_hash"] = std::to_string(hash_file(coords_file, kFileSeed));
    j["frame"] = s.frame;
    j["size"] = {s.labels.width(), s.labels.height()};
    json scribbles = json::array();
    for (const Scribble& sc : s.scribbles) {
        json pts = json::array();
        for (const ScenePoint& p : sc.points) pts.push_back(point(p));
        scribbles.push_back({{"label", sc.label}, {"points", pts}, {"width", sc.width}, {"hard", sc.hard}, {"frame", sc.frame}});
    }
    j["scribbles"] = scribbles;
    json depth = json::array();
    for (const DepthConstraint& d : s.depth) {
        json eq = json::array();
        for (const ScenePoint& p : d.equal) eq.push_back(point(p));
        depth.push_back({{"equal_kind", d.kind == DepthKind::equal}, {"front", point(d.front)}, {"back", point(d.back)}, {"equal", eq}});
    }
    j["depth"] = depth;
    json pins = json::array();
    for (const ScenePoint& p : s.pin_points) pins.push_back(point(p));  // NaN is written as null
    j["pins"] = pins;
    const std::string text = j.dump();
    io::write_file_atomic(dir / numbered("state", s.frame, "json"), std::as_bytes(std::span(text.data(), text.size())));
}

bool has_state(const std::filesystem::path& dir, int frame, std::uint64_t key)
{
    std::ifstream in(dir / numbered("state", frame, "json"), std::ios::binary);
    if (!in) return false;
    try {
        const json j = json::parse(std::string(std::istreambuf_iterator<char>(in), {}));
        return j.at("key").get<std::string>() == std::to_string(key) && j.at("frame").get<int>() == frame;
    } catch (const std::exception&) {
        return false;
    }
}

std::optional<FrameState> load_state(const std::filesystem::path& dir, int frame, std::uint64_t key, int label_count,
                                     std::string* problem)
{
    const std::filesystem::path state_file = dir / numbered("state", frame, "json");
    std::ifstream in(state_file, std::ios::binary);
    if (!in) return std::nullopt;
    auto bad = [&](const std::string& why) -> std::optional<FrameState> {
        if (problem) *problem = state_file.string() + ": " + why;
        return std::nullopt;
    };
    try {
        const json j = json::parse(std::string(std::istreambuf_iterator<char>(in), {}));
        if (j.at("key").get<std::string>() != std::to_string(key) || j.at("frame").get<int>() != frame)
            return std::nullopt;  // another scene, frames or options: not an error
        FrameState s;
        s.frame = frame;
        const int w = j.at("size").at(0).get<int>(), h = j.at("size").at(1).get<int>();
        const std::filesystem::path labels_file = dir / numbered("labels", frame, "png");
        const std::filesystem::path coords_file = dir / numbered("coords", frame, "exr");
        if (j.at("labels_hash").get<std::string>() != std::to_string(hash_file(labels_file, kFileSeed)))
            return bad(labels_file.filename().string() + " is not the file this entry wrote");
        if (j.at("coords_hash").get<std::string>() != std::to_string(hash_file(coords_file, kFileSeed)))
            return bad(coords_file.filename().string() + " is not the file this entry wrote");
        const ImageF labels = io::read_image(labels_file).pixels;
        s.coords = io::read_image(coords_file).pixels;
        if (labels.width() != w || labels.height() != h || labels.channels() != 1 || s.coords.width() != w ||
            s.coords.height() != h || s.coords.channels() < 2)
            return bad("its images are not the size it records");
        if (s.coords.channels() > 2) {  // EXR readers may add channels: keep (x, y)
            ImageF c(w, h, 2);
            std::copy_n(s.coords.data().begin(), c.data().size(), c.data().begin());
            s.coords = std::move(c);
        }
        s.labels = ImageI32(w, h, 1);
        for (std::size_t i = 0; i < labels.data().size(); ++i) {
            const long v = std::lround(labels.data()[i] * 65535.0f);
            if (v < 0 || v >= label_count) return bad("a label outside the scene's labels");
            s.labels.data()[i] = static_cast<int>(v);
        }
        for (const json& sc : j.at("scribbles")) {
            Scribble x;
            x.label = sc.at("label").get<int>();
            if (x.label < 0 || x.label >= label_count) return bad("a scribble of a label outside the scene's labels");
            for (const json& p : sc.at("points")) x.points.push_back(point(p));
            x.width = sc.at("width").get<float>();
            x.hard = sc.at("hard").get<bool>();
            x.frame = sc.at("frame").get<int>();
            s.scribbles.push_back(std::move(x));
        }
        for (const json& d : j.at("depth")) {
            DepthConstraint c;
            c.kind = d.at("equal_kind").get<bool>() ? DepthKind::equal : DepthKind::front_back;
            c.front = point(d.at("front"));
            c.back = point(d.at("back"));
            for (const json& p : d.at("equal")) c.equal.push_back(point(p));
            s.depth.push_back(std::move(c));
        }
        for (const json& p : j.at("pins")) s.pin_points.push_back(point(p));
        return s;
    } catch (const std::exception& e) {
        return bad(std::string("unreadable (") + e.what() + ")");
    }
}

}  // namespace celkit::track
