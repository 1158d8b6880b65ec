// On-disk cache of segmentations (`--cache DIR` of celkit segment, extract and compose; the viewer's
// sources): segmenting a cartoon at 4x is most of what those commands cost, and a source is segmented
// again and again while a character is composed. An entry is one file, DIR/seg-KEY.bin, written
// atomically (a temporary name, then a rename), so two processes sharing DIR at once never read a
// partial entry; both write the same bytes for one key.
//
// The key is content-addressed: the cache format, celkit's version, the image file's bytes, every
// segmentation parameter and the backend (the GPU's segmentation agrees with the CPU's only within the
// conformance tolerance, so each keeps its own). An entry is checked against its key, its checksum and
// its own consistency (sizes, label ids within its regions) before use; one that fails is reported and
// recomputed. Entries hold the labels at both resolutions, the outline mask, the regions and the
// palette: about 5 bytes per dense pixel (33 MB for a 720x576 cartoon at 4x). Deleting DIR, or any
// entry, at any time is safe. Building a changed celkit from source without a version bump keeps its
// keys: clear the cache then.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "celkit/ops/backend.hpp"
#include "celkit/segment/segment.hpp"

namespace celkit::segment {

std::uint64_t segmentation_key(const std::filesystem::path& image_file, const SegmentParams& params, ops::Backend backend);

void save_segmentation(const std::filesystem::path& dir, std::uint64_t key, const Segmentation& s);
// The entry of `key` when present and valid (its `times` hold one stage, "cache"); nullopt when absent,
// and when present but invalid also `problem` (if given): the file and why.
std::optional<Segmentation> load_segmentation(const std::filesystem::path& dir, std::uint64_t key,
                                              std::string* problem = nullptr);

// An entry's payload (after its header: format, key, checksum). The decoder checks every size before
// allocating and every label id against the regions (InvalidArgument naming the first problem); it is
// what the checksum guards, and a fuzz target (tests/fuzz/fuzz_segcache.cpp) feeds it anything.
std::vector<char> encode_segmentation(const Segmentation& s);
Segmentation decode_segmentation(std::span<const char> payload);

// The cache in use: the segmentation of `image` (read from `image_file`) from `dir`, or segmented on
// `exec` and stored there. `hit` (if given) says which; `warn` gets a line for an invalid entry.
Segmentation cached_segment(const std::filesystem::path& dir, const std::filesystem::path& image_file, const ImageF& image,
                            const SegmentParams& params, const ops::Exec& exec, const Progress& progress = {},
                            bool* hit = nullptr, const std::function<void(const std::string&)>& warn = {});

}  // namespace celkit::segment
