// The animation chain as one object (TexToons sections 3-3.2, track/sequence.hpp): the states of the
// frames of a scene, each computed from the one before (frame 1 painted), kept in memory and, with a
// cache directory, on disk (track/cache.hpp: keyed by the scene file, the frames, the options and the
// version); an edit drops the states from its frame on; every step's stage times are kept. The CLI's
// `render`, the viewer's frame worker and `bench animation` all drive the chain through it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "celkit/core/image.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/ops/backend.hpp"
#include "celkit/track/sequence.hpp"

namespace celkit::track {

// What the last computation of a frame's state took.
struct ChainTimes {
    double total_ms = 0.0;  // reading the frame, the step (or the cache entry) and the cache write
    bool cached = false;    // read from the disk cache
    StepTimes stages;       // the step's stages (zero when cached)
};

class Chain {
public:
    using Progress = std::function<void(std::string_view stage)>;

    Chain(Scene scene, SequenceParams params, ops::Exec exec);

    // Keeps the states in `dir` too (created if missing): `scene_file` (its bytes), the frames and
    // `options` (the chain's options as text, e.g. "extrapolation=harmonic") key frames 1..last_frame.
    // A cache entry found invalid is recomputed, and `warn` (if set) gets a line saying why.
    void use_cache(const std::filesystem::path& dir, const std::filesystem::path& scene_file, std::string_view options,
                   int last_frame, std::function<void(const std::string&)> warn = {});

    const Scene& scene() const { return scene_; }
    int frame_count() const { return static_cast<int>(states_.size()); }

    // The first frame state(k) would compute: after the last known state up to k (k + 1 when k's is
    // known).
    int first_missing(int k) const;
    // Frame k's state (1-based), computing it from the last known one before it. `grey`: frame k's
    // luminance when the caller has decoded it (else the chain reads the frame); `progress` is told
    // each stage it starts ("paint" for frame 1, "registration" for later frames).
    const FrameState& state(int k, const ImageF* grey = nullptr, const Progress& progress = {});
    // Frame k's state from the cache alone (use_cache first), computing nothing: the farm's render stage,
    // which must not redo the chain. `grey`: frame k's luminance. Null when the cache holds no valid
    // entry of this key for k; `problem` (if given) then says why when an entry was there but invalid.
    const FrameState* cached(int k, const ImageF& grey, std::string* problem = nullptr);
    // Whether the cache has an entry of this key for frame k (its manifest; nothing is loaded).
    bool in_cache(int k) const;
    // Of the last computation of frame k (zeros before the first).
    const ChainTimes& times(int k) const { return times_.at(static_cast<std::size_t>(k - 1)); }

    // The scene as edited: the states from frame `from` on (1-based) are dropped and recomputed from it.
    void edit(Scene scene, int from);
    // Drops the states of frames 1..k-1 (a batch render that goes forward needs only the last one; about
    // 16 bytes a pixel each). Asking for one again recomputes the chain up to it (from the cache if any).
    void release_before(int k);

private:
    void compute(int k, const ImageF* grey, const Progress& progress);

    Scene scene_;
    SequenceParams params_;
    ops::Exec exec_;
    std::vector<std::optional<FrameState>> states_;
    std::vector<ChainTimes> times_;
    std::filesystem::path cache_dir_;
    std::vector<std::uint64_t> keys_;  // per frame, with a cache
    std::function<void(const std::string&)> warn_;
};

}  // namespace celkit::track
