// All-or-nothing writes of a command's several outputs (labels, palette, preview; a frame and its
// passes). Each output is first written (atomically, by the io functions) to a hidden staging file
// beside it; commit() then renames every one into place. A failure before commit() leaves no output
// touched and no staging file behind (the destructor removes them). Two outputs naming one file
// (`x.png` and `./x.png`, or through a symlinked directory) are refused when added.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace celkit::io {

class OutputGroup {
public:
    OutputGroup() = default;
    OutputGroup(const OutputGroup&) = delete;
    OutputGroup& operator=(const OutputGroup&) = delete;
    ~OutputGroup();

    // Registers an output (IoError when another registered output is the same file; `what` names it
    // in messages, e.g. "--labels") and returns where to write it now: a hidden file in its directory
    // whose name ends in the output's own extension, so format-by-extension writers still apply.
    std::filesystem::path stage(const std::filesystem::path& output, const std::string& what);
    // stage() of an output the user may leave out: an empty path stays empty (nothing to write).
    std::filesystem::path stage_optional(const std::filesystem::path& output, const std::string& what)
    {
        return output.empty() ? output : stage(output, what);
    }

    // Renames every staged file into place, in the order staged.
    void commit();

private:
    struct Entry {
        std::filesystem::path output, staged, identity;
        std::string what;
        bool done = false;
    };
    std::vector<Entry> entries_;
};

}  // namespace celkit::io
