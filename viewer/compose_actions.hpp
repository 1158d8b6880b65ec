// What the composition mode's non-blocking script actions (compose_script.hpp) do to the edited
// composition (compose_actions.cpp); the blocking ones (add, save, export, screenshot, ...) wait for the
// worker and are compose_app.cpp's.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "compose_editor.hpp"
#include "compose_script.hpp"

namespace celkit::viewer {

// The draft's source: the file must exist (the worker reads and segments it); `where` prefixes errors.
void set_draft_source(ComposeEditor& ed, const std::filesystem::path& file, const std::string& where);

class ComposeActions {
public:
    explicit ComposeActions(ComposeEditor& ed) : ed_(ed) {}
    // Applies a non-blocking action; InvalidArgument naming the script's line when it cannot be done.
    void apply(const ComposeAction& a);

private:
    // The source's size, for the point checks (a decode on the calling thread: scripts only).
    std::pair<int, int> source_size(const std::filesystem::path& file, const std::string& where);
    void check_inside(const std::vector<float>& xy, const std::string& where, const char* what);

    ComposeEditor& ed_;
    std::map<std::filesystem::path, std::pair<int, int>> sizes_;  // of the sources named so far
};

}  // namespace celkit::viewer
