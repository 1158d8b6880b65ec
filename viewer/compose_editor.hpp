// The composition being edited in the viewer's composition mode (compose_editor.cpp): the file's
// fragments, the draft fragment the tools shape (its source, selection, mode, scribbles, transform),
// and undo / redo over both. The mouse (compose_app.cpp) and the script (compose_script.hpp) change it
// only through edit(), so every change can be undone and bumps the version the worker answers.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "celkit/compose/composition.hpp"

namespace celkit::viewer {

struct ComposeDoc {
    compose::Composition composition;
    compose::FragmentSpec draft;  // source empty: no source chosen yet
};

// Whether the draft selects anything, and whether its mode has what it needs to be placed.
bool has_selection(const compose::FragmentSpec& f);
bool placeable(const compose::FragmentSpec& f);

class ComposeEditor {
public:
    // `file`: where the composition is saved (it may not exist); its folder resolves source names.
    ComposeEditor(std::filesystem::path file, compose::Composition composition);

    const ComposeDoc& doc() const { return doc_; }
    const std::filesystem::path& file() const { return file_; }
    std::uint64_t version() const { return version_; }

    // Applies `change` as one undoable step (nothing is recorded when it throws). Consecutive edits of
    // one non-empty `group` (a stroke drawn live, a slider dragged) are one step.
    void edit(const std::function<void(ComposeDoc&)>& change, const std::string& group = {});
    bool undo();
    bool redo();
    bool can_undo() const { return !undo_.empty(); }
    bool can_redo() const { return !redo_.empty(); }

    // The draft's source: `file` as the user named it (resolved against the current directory); a
    // new source starts a new selection and keeps the mode.
    void set_source(const std::filesystem::path& file);
    // The draft joins the composition on top; the next draft keeps its source and mode. InvalidArgument
    // when it has no selection.
    void add();
    // Writes the composition (without the draft) to `file` (default: the editor's file) through
    // compose::save_composition, its source names relative to that file's folder (absolute ones kept).
    // InvalidArgument when it has no fragment (a composition file holds at least one).
    void save(const std::filesystem::path& file = {});

private:
    // The last state of `from` becomes the document; the document goes onto `to`.
    bool restore(std::vector<ComposeDoc>& from, std::vector<ComposeDoc>& to);

    std::filesystem::path file_;
    ComposeDoc doc_;
    std::vector<ComposeDoc> undo_, redo_;
    std::string group_;  // of the last edit
    std::uint64_t version_ = 1;
};

}  // namespace celkit::viewer
