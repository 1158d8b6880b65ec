// On-disk cache of the animation chain (`celkit render --cache DIR`): per frame its carried state
// (track::FrameState without the line art), so a later render, or one of only frames 40-60 on another
// machine with the cache, does not redo the chain from frame 1. Files per frame k: state_KKK.json
// (scribbles, depth, pins, the key), labels_KKK.png (16-bit), coords_KKK.exr; each written atomically,
// the JSON last, so an interrupted write leaves no frame that looks complete.
//
// The key identifies what the state was computed from: the scene file's bytes, the bytes of frames
// 1..k, and the chain's parameters; a state whose key differs is ignored (recomputed and overwritten).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "celkit/track/sequence.hpp"

namespace celkit::track {

// FNV-1a 64 over a file's bytes, continuing from `seed` (IoError if it cannot be read).
std::uint64_t hash_file(const std::filesystem::path& file, std::uint64_t seed);

// Key of frame k: chain of the scene file and frames 1..k (keys[k - 1]).
std::vector<std::uint64_t> chain_keys(const std::filesystem::path& scene_file, const std::vector<std::filesystem::path>& frames,
                                      int last_frame);

void save_state(const std::filesystem::path& dir, const FrameState& state, std::uint64_t key);
// The cached state of `frame` (grey left empty) when present, readable and of this key; else nullopt.
std::optional<FrameState> load_state(const std::filesystem::path& dir, int frame, std::uint64_t key, int label_count);

}  // namespace celkit::track
