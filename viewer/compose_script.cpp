// The composition mode's action scripts (compose_script.hpp).
#include "compose_script.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "celkit/core/error.hpp"

namespace celkit::viewer {

bool ComposeAction::blocking() const
{
    return kind == Kind::add || kind == Kind::wait || kind == Kind::save || kind == Kind::export_svg ||
           kind == Kind::screenshot || kind == Kind::quit;
}

std::vector<ComposeAction> parse_compose_script(const std::filesystem::path& file)
{
    std::ifstream in(file);
    if (!in) throw IoError(file.string() + ": cannot read the script");
    std::vector<ComposeAction> actions;
    std::string text;
    using Kind = ComposeAction::Kind;
    for (int line = 1; std::getline(in, text); ++line) {
        if (const auto hash = text.find('#'); hash != std::string::npos) text.erase(hash);
        std::istringstream words(text);
        std::string verb;
        if (!(words >> verb)) continue;
        const std::string where = file.string() + ":" + std::to_string(line) + ": ";
        ComposeAction a{Kind::quit, {}, {}, false, line, where};
        auto word = [&](const char* what) {
            std::string w;
            if (!(words >> w)) throw InvalidArgument(where + verb + " needs " + what);
            return w;
        };
        auto number = [&](const char* what) {
            float v = 0.0f;
            if (!(words >> v) || !std::isfinite(v)) throw InvalidArgument(where + verb + " needs " + what);
            return v;
        };
        // x y pairs to the end of the line, at least `min_pairs`.
        auto pairs = [&](const std::string& what, std::size_t min_pairs) {
            std::vector<float> v;
            std::string w;
            while (words >> w) {
                try {
                    std::size_t used = 0;
                    v.push_back(std::stof(w, &used));
                    if (used != w.size() || !std::isfinite(v.back())) throw std::invalid_argument(w);
                } catch (const std::exception&) {
                    throw InvalidArgument(where + what + ": '" + w + "' is not a number");
                }
            }
            if (v.size() % 2 != 0) throw InvalidArgument(where + what + " needs x y pairs");
            if (v.size() < 2 * min_pairs)
                throw InvalidArgument(where + what + " needs at least " + std::to_string(min_pairs) + " point(s)");
            return v;
        };
        auto fragment_number = [&] {
            const float k = number("a fragment number (1 = bottom)");
            if (k < 1 || k != std::floor(k)) throw InvalidArgument(where + verb + ": fragment numbers are 1, 2, ...");
            return std::vector<float>{k};
        };
        if (verb == "source") {
            a.kind = Kind::source, a.name = word("a file");
        } else if (verb == "select") {
            const std::string form = word("points, scribble or curve");
            if (form == "points") {
                a.kind = Kind::select_points, a.values = pairs("select points", 1);
            } else if (form == "scribble") {
                a.kind = Kind::select_scribble, a.values = pairs("select scribble", 1);
            } else if (form == "curve") {
                const std::string shape = word("open or closed");
                if (shape != "open" && shape != "closed")
                    throw InvalidArgument(where + "select curve: open or closed, not '" + shape + "'");
                a.kind = Kind::select_curve, a.closed = shape == "closed", a.values = pairs("select curve", 2);
            } else {
                throw InvalidArgument(where + "select: points, scribble or curve, not '" + form + "'");
            }
        } else if (verb == "force") {
            a.kind = Kind::force, a.values = {number("x y"), number("x y")};
        } else if (verb == "cut") {
            a.kind = Kind::cut, a.values = pairs("cut", 2);
        } else if (verb == "source-scribble") {
            a.kind = Kind::source_scribble, a.values = pairs("source-scribble", 2);
        } else if (verb == "target-scribble") {
            a.kind = Kind::target_scribble, a.values = pairs("target-scribble", 2);
        } else if (verb == "mode") {
            a.kind = Kind::mode, a.name = word("uniform, warp or rigid");
            if (a.name != "uniform" && a.name != "warp" && a.name != "rigid")
                throw InvalidArgument(where + "mode: uniform, warp or rigid, not '" + a.name + "'");
        } else if (verb == "transform") {
            const std::string what = word("translate, rotate, scale, flip or mirror");
            if (what == "translate") {
                a.kind = Kind::translate, a.values = {number("DX DY"), number("DX DY")};
            } else if (what == "rotate") {
                a.kind = Kind::rotate, a.values = {number("degrees")};
            } else if (what == "scale") {
                a.kind = Kind::scale, a.values = {number("a factor")};
                if (!(a.values[0] > 0.0f)) throw InvalidArgument(where + "transform scale: the factor must be > 0");
            } else if (what == "flip") {
                a.kind = Kind::flip;
            } else if (what == "mirror") {
                a.kind = Kind::mirror;
            } else {
                throw InvalidArgument(where + "transform: translate, rotate, scale, flip or mirror, not '" + what + "'");
            }
        } else if (verb == "add") {
            a.kind = Kind::add;
        } else if (verb == "delete") {
            a.kind = Kind::remove, a.values = fragment_number();
        } else if (verb == "raise") {
            a.kind = Kind::raise, a.values = fragment_number();
        } else if (verb == "lower") {
            a.kind = Kind::lower, a.values = fragment_number();
        } else if (verb == "duplicate") {
            a.kind = Kind::duplicate, a.values = fragment_number();
        } else if (verb == "undo") {
            a.kind = Kind::undo;
        } else if (verb == "redo") {
            a.kind = Kind::redo;
        } else if (verb == "wait") {
            a.kind = Kind::wait;
        } else if (verb == "save") {
            a.kind = Kind::save;
            words >> a.name;
            if (!a.name.empty() && std::filesystem::path(a.name).extension() != ".json")
                throw InvalidArgument(where + a.name + ": the composition is written as .json");
        } else if (verb == "export-svg") {
            a.kind = Kind::export_svg, a.name = word("a file name");
            if (std::filesystem::path(a.name).extension() != ".svg")
                throw InvalidArgument(where + a.name + ": the vectors are written as .svg");
        } else if (verb == "screenshot") {
            a.kind = Kind::screenshot, a.name = word("a file name");
            if (std::filesystem::path(a.name).extension() != ".png")
                throw InvalidArgument(where + a.name + ": the screenshot is written as .png");
        } else if (verb == "quit") {
            a.kind = Kind::quit;
        } else {
            throw InvalidArgument(where + "unknown action '" + verb + "'");
        }
        std::string extra;
        if (words >> extra) throw InvalidArgument(where + "unexpected '" + extra + "' after " + verb);
        actions.push_back(std::move(a));
    }
    return actions;
}

}  // namespace celkit::viewer
