// The composition mode's non-blocking script actions (compose_actions.hpp).
#include "compose_actions.hpp"

#include <algorithm>
#include <cstdio>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"

namespace celkit::viewer {

namespace fs = std::filesystem;
using Kind = ComposeAction::Kind;

void set_draft_source(ComposeEditor& ed, const fs::path& file, const std::string& where)
{
    const fs::path resolved = fs::absolute(file).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec)) throw InvalidArgument(where + file.string() + ": no such file");
    ed.set_source(resolved);
}

namespace {

std::vector<ops::Point2> points_of(const std::vector<float>& v)
{
    std::vector<ops::Point2> p;
    for (std::size_t i = 0; i + 1 < v.size(); i += 2) p.push_back({v[i], v[i + 1]});
    return p;
}

}  // namespace

std::pair<int, int> ComposeActions::source_size(const fs::path& file, const std::string& where)
{
    if (const auto it = sizes_.find(file); it != sizes_.end()) return it->second;
    try {
        const io::LoadedImage image = io::read_image(file);
        return sizes_[file] = {image.pixels.width(), image.pixels.height()};
    } catch (const std::exception& e) {
        throw InvalidArgument(where + e.what());
    }
}

void ComposeActions::check_inside(const std::vector<float>& xy, const std::string& where, const char* what)
{
    const fs::path& source = ed_.doc().draft.source;
    if (source.empty()) throw InvalidArgument(where + what + ": no source chosen yet (the source action comes first)");
    const auto [w, h] = source_size(source, where);
    for (std::size_t i = 0; i + 1 < xy.size(); i += 2)
        if (!(xy[i] >= 0.0f && xy[i + 1] >= 0.0f && xy[i] < static_cast<float>(w) && xy[i + 1] < static_cast<float>(h))) {
            char b[160];
            std::snprintf(b, sizeof b, "%s: (%g, %g) is outside the source (%dx%d)", what, static_cast<double>(xy[i]),
                          static_cast<double>(xy[i + 1]), w, h);
            throw InvalidArgument(where + b);
        }
}

void ComposeActions::apply(const ComposeAction& a)
{
    const std::string& where = a.where;
    auto draft_edit = [&](const std::function<void(compose::FragmentSpec&)>& change) {
        ed_.edit([&](ComposeDoc& d) { change(d.draft); });
    };
    auto fragment_index = [&](const char* verb) {
        const auto k = static_cast<std::size_t>(a.values[0]);
        const std::size_t n = ed_.doc().composition.fragments.size();
        if (k < 1 || k > n)
            throw InvalidArgument(where + verb + " " + std::to_string(k) + ": the composition has " + std::to_string(n) +
                                  " fragment(s)");
        return k - 1;
    };
    switch (a.kind) {
        case Kind::source: set_draft_source(ed_, a.name, where + "source: "); break;
        case Kind::select_points:
            check_inside(a.values, where, "select points");
            draft_edit([&](compose::FragmentSpec& f) {
                for (const ops::Point2& p : points_of(a.values)) f.select.points.push_back(p);
            });
            break;
        case Kind::force:
            check_inside(a.values, where, "force");
            draft_edit([&](compose::FragmentSpec& f) {
                f.select.points.push_back({a.values[0], a.values[1]});
                f.select.force = true;
            });
            break;
        case Kind::select_scribble:
            check_inside({}, where, "select scribble");
            draft_edit([&](compose::FragmentSpec& f) { f.select.scribbles.push_back(points_of(a.values)); });
            break;
        case Kind::select_curve:
            check_inside({}, where, "select curve");
            draft_edit([&](compose::FragmentSpec& f) {
                f.select.curve = points_of(a.values);
                f.select.closed = a.closed;
            });
            break;
        case Kind::cut:
            check_inside({}, where, "cut");
            draft_edit([&](compose::FragmentSpec& f) { f.select.cuts.push_back(points_of(a.values)); });
            break;
        case Kind::source_scribble:
        case Kind::target_scribble: {
            const std::vector<ops::Point2> strip = points_of(a.values);
            if (!(compose::strip_length(strip) > 0.0f)) throw InvalidArgument(where + "the scribble has zero length");
            draft_edit([&](compose::FragmentSpec& f) {
                (a.kind == Kind::source_scribble ? f.scribble_source : f.scribble_target) = strip;
            });
            break;
        }
        case Kind::mode:
            draft_edit([&](compose::FragmentSpec& f) {
                f.mode = a.name == "warp" ? compose::Mode::warp : a.name == "rigid" ? compose::Mode::rigid : compose::Mode::uniform;
            });
            break;
        case Kind::translate:
            draft_edit([&](compose::FragmentSpec& f) {
                f.transform.translate[0] += a.values[0];
                f.transform.translate[1] += a.values[1];
            });
            break;
        case Kind::rotate: draft_edit([&](compose::FragmentSpec& f) { f.transform.rotate += a.values[0]; }); break;
        case Kind::scale: draft_edit([&](compose::FragmentSpec& f) { f.transform.scale *= a.values[0]; }); break;
        case Kind::flip: draft_edit([&](compose::FragmentSpec& f) { f.transform.flip = !f.transform.flip; }); break;
        case Kind::mirror: draft_edit([&](compose::FragmentSpec& f) { f.transform.mirror = !f.transform.mirror; }); break;
        case Kind::remove: {
            const std::size_t k = fragment_index("delete");
            ed_.edit([&](ComposeDoc& d) { d.composition.fragments.erase(d.composition.fragments.begin() + static_cast<std::ptrdiff_t>(k)); });
            break;
        }
        case Kind::raise:
        case Kind::lower: {
            const std::size_t k = fragment_index(a.kind == Kind::raise ? "raise" : "lower");
            const std::size_t n = ed_.doc().composition.fragments.size();
            const std::size_t j = a.kind == Kind::raise ? std::min(k + 1, n - 1) : (k == 0 ? 0 : k - 1);
            ed_.edit([&](ComposeDoc& d) { std::swap(d.composition.fragments[k], d.composition.fragments[j]); });
            break;
        }
        case Kind::duplicate: {
            const std::size_t k = fragment_index("duplicate");
            ed_.edit([&](ComposeDoc& d) {
                d.composition.fragments.insert(d.composition.fragments.begin() + static_cast<std::ptrdiff_t>(k) + 1,
                                               d.composition.fragments[k]);
            });
            break;
        }
        case Kind::undo:
            if (!ed_.undo()) throw InvalidArgument(where + "undo: nothing to undo");
            break;
        case Kind::redo:
            if (!ed_.redo()) throw InvalidArgument(where + "redo: nothing to redo");
            break;
        default: break;
    }
}

}  // namespace celkit::viewer
