// All-or-nothing outputs (core/output_group.hpp).
#include "celkit/core/output_group.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"

namespace celkit::io {

namespace fs = std::filesystem;

namespace {

// The same file whatever the spelling: the directory resolved (it may not exist yet), the name kept.
fs::path identity_of(const fs::path& output)
{
    const fs::path absolute = fs::absolute(output);
    std::error_code ec;
    const fs::path dir = fs::weakly_canonical(absolute.parent_path(), ec);
    return (ec ? absolute.parent_path().lexically_normal() : dir) / absolute.filename();
}

}  // namespace

OutputGroup::~OutputGroup()
{
    for (const Entry& e : entries_)
        if (!e.done) ::unlink(e.staged.c_str());
}

fs::path OutputGroup::stage(const fs::path& output, const std::string& what)
{
    if (!output.has_filename()) throw IoError(output.string() + ": " + what + " is not a file path");
    const fs::path identity = identity_of(output);
    for (const Entry& e : entries_)
        if (e.identity == identity)
            throw IoError(output.string() + ": " + what + " and " + e.what + " (" + e.output.string() +
                          ") name the same file");
    const fs::path dir = output.has_parent_path() ? output.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw IoError(output.string() + ": " + what + ": " +
                      (fs::exists(dir, ec) ? "'" + dir.string() + "' is not a directory"
                                           : "the directory '" + dir.string() + "' does not exist"));
    if (fs::is_directory(output, ec)) throw IoError(output.string() + ": " + what + " is a directory");
    // .NAME.pending-PID-XXXXXXXX.EXT; those of killed runs are removed first.
    // Built by append: GCC 12 warns falsely (-Wrestrict, bug 105329) on "literal" + std::string&&.
    std::string prefix = ".";
    prefix += output.filename().string().substr(0, 180);
    prefix += ".pending-";
    remove_stale_temporaries(dir, prefix);
    thread_local std::mt19937_64 engine{std::random_device{}()};
    char tag[32];
    std::snprintf(tag, sizeof tag, "%d-%08llx", static_cast<int>(::getpid()),
                  static_cast<unsigned long long>(engine() & 0xffffffffu));
    const std::string name = prefix + tag + output.extension().string().substr(0, 16);
    entries_.push_back({output, dir / name, identity, what, false});
    return entries_.back().staged;
}

void OutputGroup::commit()
{
    for (Entry& e : entries_) {
        if (e.done) continue;
        if (::rename(e.staged.c_str(), e.output.c_str()) != 0) {
            const int error = errno;
            throw IoError(e.output.string() + ": cannot rename the finished output into place (" + std::strerror(error) +
                          ")");
        }
        e.done = true;
    }
}

}  // namespace celkit::io
