// The viewer's action scripts (script.hpp).
#include "script.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "celkit/core/error.hpp"
#include "celkit/core/scene.hpp"

namespace celkit::viewer {

std::vector<Action> parse_script(const std::filesystem::path& file)
{
    std::ifstream in(file);
    if (!in) throw IoError(file.string() + ": cannot read the script");
    std::vector<Action> actions;
    std::string text;
    for (int line = 1; std::getline(in, text); ++line) {
        if (const auto hash = text.find('#'); hash != std::string::npos) text.erase(hash);
        std::istringstream words(text);
        std::string verb;
        if (!(words >> verb)) continue;
        const std::string where = file.string() + ":" + std::to_string(line) + ": ";
        auto numbers = [&](std::size_t count) {
            std::vector<float> v(count);
            for (float& x : v)
                if (!(words >> x)) throw InvalidArgument(where + verb + " needs " + std::to_string(count) + " number(s)");
            return v;
        };
        // The scene file's ranges (core/scene.hpp), so a script cannot set what a scene may not hold.
        auto in_range = [&](float v, float lo, float hi, const char* what) {
            if (!(v >= lo && v <= hi)) {
                char range[64];
                std::snprintf(range, sizeof range, " must be in [%g, %g]", static_cast<double>(lo), static_cast<double>(hi));
                throw InvalidArgument(where + what + range);
            }
        };
        auto word = [&](const char* what) {
            std::string w;
            if (!(words >> w)) throw InvalidArgument(where + verb + " needs " + what);
            return w;
        };
        Action a{Action::Kind::quit, {}, {}, line};
        if (verb == "frame") {
            a.kind = Action::Kind::frame, a.values = numbers(1);
        } else if (verb == "wait") {
            a.kind = Action::Kind::wait;
        } else if (verb == "pass") {
            a.kind = Action::Kind::pass, a.name = word("a pass name");
            static const char* passes[] = {"frame", "labels", "depth", "normals", "uv", "shading", "ao", "flat"};
            if (std::find(std::begin(passes), std::end(passes), a.name) == std::end(passes))
                throw InvalidArgument(where + "unknown pass '" + a.name + "' (frame, labels, depth, normals, uv, shading, ao, flat)");
        } else if (verb == "layer") {
            a.kind = Action::Kind::layer, a.name = word("a layer name");
            static const char* layers[] = {"color", "texture", "shading", "rounding", "occlusion", "lines"};
            if (std::find(std::begin(layers), std::end(layers), a.name) == std::end(layers))
                throw InvalidArgument(where + "unknown layer '" + a.name + "' (color, texture, shading, rounding, occlusion, lines)");
            const std::string state = word("on or off");
            if (state != "on" && state != "off") throw InvalidArgument(where + "layer " + a.name + ": on or off, not '" + state + "'");
            a.values = {state == "on" ? 1.0f : 0.0f};
        } else if (verb == "light") {
            a.kind = Action::Kind::light, a.values = numbers(3);
            if (a.values[0] == 0.0f && a.values[1] == 0.0f && a.values[2] == 0.0f)
                throw InvalidArgument(where + "the light direction must not be zero");
        } else if (verb == "ambient") {
            a.kind = Action::Kind::ambient, a.values = numbers(1);
            in_range(a.values[0], 0.0f, 1.0f, "ambient");
        } else if (verb == "rounding") {
            a.kind = Action::Kind::rounding, a.values = numbers(1);
            in_range(a.values[0], 0.0f, kMaxRoundingStrength, "rounding strength");
        } else if (verb == "occlusion") {
            a.kind = Action::Kind::occlusion, a.values = numbers(2);
            in_range(a.values[0], kMinOcclusionRadius, kMaxOcclusionRadius, "occlusion radius");
            in_range(a.values[1], 0.0f, 1.0f, "occlusion strength");
        } else if (verb == "scribble") {
            a.kind = Action::Kind::scribble, a.name = word("a label name");
            float v = 0.0f;
            while (words >> v) a.values.push_back(v);
            if (a.values.empty() || a.values.size() % 2 != 0) throw InvalidArgument(where + "scribble needs x y pairs");
        } else if (verb == "depth") {
            a.kind = Action::Kind::depth, a.values = numbers(4);
        } else if (verb == "resize") {
            a.kind = Action::Kind::resize, a.values = numbers(2);
            if (a.values[0] < 1 || a.values[1] < 1 || a.values[0] > 16384 || a.values[1] > 16384)
                throw InvalidArgument(where + "resize: width and height in 1-16384");
        } else if (verb == "save") {
            a.kind = Action::Kind::save, a.name = word("a file name");
        } else if (verb == "screenshot") {
            a.kind = Action::Kind::screenshot, a.name = word("a file name");
            if (std::filesystem::path(a.name).extension() != ".png")
                throw InvalidArgument(where + a.name + ": the screenshot is written as .png");
        } else if (verb == "quit") {
            a.kind = Action::Kind::quit;
        } else {
            throw InvalidArgument(where + "unknown action '" + verb + "'");
        }
        std::string extra;
        if (words >> extra) throw InvalidArgument(where + "unexpected '" + extra + "' after " + verb);
        actions.push_back(std::move(a));
    }
    return actions;
}

void check_script(const std::vector<Action>& script, const Scene& scene, const std::filesystem::path& file)
{
    const int n = static_cast<int>(scene.frames.size());
    for (const Action& a : script) {
        const std::string where = file.string() + ":" + std::to_string(a.line) + ": ";
        if (a.kind == Action::Kind::frame &&
            (a.values[0] < 1 || a.values[0] > static_cast<float>(n) || a.values[0] != std::floor(a.values[0])))
            throw InvalidArgument(where + "frame " + std::to_string(a.values[0]) + " is not one of 1-" + std::to_string(n));
        if (a.kind == Action::Kind::scribble &&
            std::none_of(scene.labels.begin(), scene.labels.end(), [&](const Label& l) { return l.name == a.name; }))
            throw InvalidArgument(where + "the scene has no label \"" + a.name + "\"");
    }
}

}  // namespace celkit::viewer
