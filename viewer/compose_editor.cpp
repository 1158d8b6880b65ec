// The composition being edited (compose_editor.hpp).
#include "compose_editor.hpp"

#include "celkit/core/error.hpp"

namespace celkit::viewer {

namespace fs = std::filesystem;

bool has_selection(const compose::FragmentSpec& f)
{
    return !f.select.points.empty() || !f.select.scribbles.empty() || !f.select.curve.empty();
}

bool placeable(const compose::FragmentSpec& f)
{
    if (f.source.empty() || !has_selection(f)) return false;
    if (f.mode == compose::Mode::rigid) return true;
    return f.scribble_source.size() >= 2 && f.scribble_target.size() >= 2 && compose::strip_length(f.scribble_source) > 0.0f &&
           compose::strip_length(f.scribble_target) > 0.0f;
}

ComposeEditor::ComposeEditor(fs::path file, compose::Composition composition) : file_(std::move(file))
{
    doc_.composition = std::move(composition);
    if (!doc_.composition.fragments.empty()) {  // the next fragment from the last one's source, in its mode
        const compose::FragmentSpec& last = doc_.composition.fragments.back();
        doc_.draft.source = last.source;
        doc_.draft.source_name = last.source_name;
        doc_.draft.mode = last.mode;
    }
}

void ComposeEditor::edit(const std::function<void(ComposeDoc&)>& change, const std::string& group)
{
    ComposeDoc next = doc_;
    change(next);
    if (group.empty() || group != group_ || undo_.empty()) undo_.push_back(std::move(doc_));
    group_ = group;
    doc_ = std::move(next);
    redo_.clear();
    ++version_;
}

bool ComposeEditor::restore(std::vector<ComposeDoc>& from, std::vector<ComposeDoc>& to)
{
    if (from.empty()) return false;
    group_.clear();
    to.push_back(std::move(doc_));
    doc_ = std::move(from.back());
    from.pop_back();
    ++version_;
    return true;
}

bool ComposeEditor::undo() { return restore(undo_, redo_); }

bool ComposeEditor::redo() { return restore(redo_, undo_); }

void ComposeEditor::set_source(const fs::path& file)
{
    const fs::path resolved = fs::absolute(file).lexically_normal();
    edit([&](ComposeDoc& d) {
        if (d.draft.source != resolved) {
            const compose::Mode mode = d.draft.mode;
            d.draft = {};
            d.draft.mode = mode;
        }
        d.draft.source = resolved;
        d.draft.source_name.clear();  // named relative to the file's folder when saved
    });
}

void ComposeEditor::add()
{
    if (!has_selection(doc_.draft)) throw InvalidArgument("add: nothing is selected");
    if (!placeable(doc_.draft))
        throw InvalidArgument("add: the fragment has no placement (draw a source and a target scribble, or choose mode rigid)");
    edit([](ComposeDoc& d) {
        d.composition.fragments.push_back(d.draft);
        compose::FragmentSpec next;
        next.source = d.draft.source;
        next.source_name = d.draft.source_name;
        next.mode = d.draft.mode;
        d.draft = std::move(next);
    });
}

void ComposeEditor::save(const fs::path& file)
{
    const fs::path out = file.empty() ? file_ : file;
    compose::Composition c = doc_.composition;
    if (c.fragments.empty()) throw InvalidArgument("nothing to save: add a fragment first (a composition file holds at least one)");
    const fs::path dir = fs::absolute(out).parent_path().lexically_normal();
    for (compose::FragmentSpec& f : c.fragments) {
        if (!f.source_name.empty() && fs::path(f.source_name).is_absolute()) continue;  // as the user wrote it
        const fs::path absolute = fs::absolute(f.source).lexically_normal();
        const fs::path relative = absolute.lexically_relative(dir);
        f.source_name = (relative.empty() ? absolute : relative).generic_string();
    }
    compose::save_composition(c, out);
}

}  // namespace celkit::viewer
