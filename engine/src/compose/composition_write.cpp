// Composition files written back (compose/composition.hpp), through the writer of scene files.
#include <span>

#include "celkit/compose/composition.hpp"
#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "core/json_write.hpp"
#include "segment/selection_json.hpp"

namespace celkit::compose {

using namespace json_write;

namespace {

ordered strip_json(const Strip& s)
{
    ordered a = ordered::array();
    for (const ops::Point2& p : s) a.push_back(ordered::array({tidy(p[0]), tidy(p[1])}));
    return a;
}

const char* mode_name(Mode m)
{
    switch (m) {
        case Mode::uniform:
            return "uniform";
        case Mode::warp:
            return "warp";
        case Mode::rigid:
            return "rigid";
    }
    return "uniform";
}

}  // namespace

std::string composition_to_json(const Composition& c)
{
    ordered root = ordered::object();
    root["canvas"] = {{"size", {c.width, c.height}}, {"background", color_text(c.background)}};
    ordered fragments = ordered::array();
    for (const FragmentSpec& f : c.fragments) {
        ordered j = ordered::object();
        j["source"] = f.source_name;
        j["select"] = segment::selection_to_json(f.select);
        j["mode"] = mode_name(f.mode);
        if (f.mode == Mode::rigid) {
            const RigidTransform& t = f.transform;
            j["transform"] = {{"translate", {tidy(t.translate[0]), tidy(t.translate[1])}},
                              {"rotate", tidy(t.rotate)},
                              {"scale", tidy(t.scale)},
                              {"flip", t.flip},
                              {"mirror", t.mirror}};
        } else {
            j["scribbles"] = {{"source", strip_json(f.scribble_source)}, {"target", strip_json(f.scribble_target)}};
        }
        fragments.push_back(std::move(j));
    }
    root["fragments"] = std::move(fragments);
    try {
        return pretty(root) + "\n";
    } catch (const ordered::exception& e) {  // a source name that is not valid UTF-8
        throw InvalidArgument(std::string("composition: cannot write as JSON: ") + e.what());
    }
}

void save_composition(const Composition& c, const std::filesystem::path& file)
{
    const std::string text = composition_to_json(c);
    io::write_file_atomic(file, std::as_bytes(std::span(text.data(), text.size())));
}

}  // namespace celkit::compose
