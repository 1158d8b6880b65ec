// Where the bundled samples are: in the source tree the binary was built from, or else in the
// installed share/celkit beside the executable's bin/ (a .deb or `cmake --install`).
#pragma once

#include <filesystem>
#include <system_error>

namespace celkit::cli {

// source: the sample's absolute path in the source tree; installed: its path under share/celkit. A
// sample found in neither place gives the source path back, for the caller's message.
inline std::filesystem::path bundled(const std::filesystem::path& source, const std::filesystem::path& installed)
{
    std::error_code ec;
    if (std::filesystem::exists(source, ec)) return source;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const std::filesystem::path there = exe.parent_path().parent_path() / "share" / "celkit" / installed;
        if (std::filesystem::exists(there, ec)) return there;
    }
    return source;
}

#ifdef CELKIT_SAMPLE_SCENE
inline std::filesystem::path sample_scene() { return bundled(CELKIT_SAMPLE_SCENE, "samples/character/scene.json"); }
#endif
#ifdef CELKIT_SAMPLE_CARTOON
inline std::filesystem::path sample_cartoon() { return bundled(CELKIT_SAMPLE_CARTOON, "clipart/beethoveo_ganson.png"); }
#endif

}  // namespace celkit::cli
