// On-disk cache of the animation chain (`celkit render --cache DIR`): per frame its carried state
// (track::FrameState without the line art), so a later render, or one of only frames 40-60 on another
// machine with the cache, does not redo the chain from frame 1. Files per frame k: labels_KKK.png
// (16-bit), coords_KKK.exr and state_KKK.json, the manifest (scribbles, depth, pins, the key and the
// checksums of the two images), each written atomically, the manifest last.
//
// The key identifies what the state was computed from: the cache format and celkit's version, the
// chain's options (e.g. the extrapolation), the scene file's bytes and the bytes of frames 1..k. An
// entry of another key is ignored (recomputed and overwritten). An entry of this key whose images do
// not match its checksums (a run killed between its renames, or two runs writing one frame at once)
// or that cannot be read is reported and recomputed, never used.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "celkit/track/sequence.hpp"

namespace celkit::track {

// Key of frame k (keys[k - 1]): chain of the format and version, `options` (every option that changes
// the chain's result, as text), the scene file and frames 1..k.
std::vector<std::uint64_t> chain_keys(const std::filesystem::path& scene_file, const std::vector<std::filesystem::path>& frames,
                                      int last_frame, std::string_view options);

void save_state(const std::filesystem::path& dir, const FrameState& state, std::uint64_t key);
// Whether `dir` holds an entry of this key for `frame` (its manifest only: the images are checked when
// the state is loaded).
bool has_state(const std::filesystem::path& dir, int frame, std::uint64_t key);
// The cached state of `frame` (grey left empty) when present, of this key and valid; else nullopt, and
// where an entry of this key was there but invalid, `problem` (if given) says which file and why.
std::optional<FrameState> load_state(const std::filesystem::path& dir, int frame, std::uint64_t key, int label_count,
                                     std::string* problem = nullptr);

}  // namespace celkit::track
