// The animation chain as one object (track/chain.hpp).
#include "celkit/track/chain.hpp"

#include <algorithm>
#include <chrono>
#include <utility>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/track/cache.hpp"

namespace celkit::track {

Chain::Chain(Scene scene, SequenceParams params, ops::Exec exec)
    : scene_(std::move(scene)), params_(std::move(params)), exec_(exec), states_(scene_.frames.size()),
      times_(scene_.frames.size())
{
}

void Chain::use_cache(const std::filesystem::path& dir, const std::filesystem::path& scene_file, std::string_view options,
                      int last_frame, std::function<void(const std::string&)> warn)
{
    if (last_frame < 1 || last_frame > frame_count())
        throw InvalidArgument("chain cache: last frame " + std::to_string(last_frame) + " is not one of 1-" +
                              std::to_string(frame_count()));
    cache_dir_ = dir;
    keys_ = chain_keys(scene_file, scene_.frames, last_frame, options);
    warn_ = std::move(warn);
}

int Chain::first_missing(int k) const
{
    int j = k;
    while (j >= 1 && !states_[static_cast<std::size_t>(j - 1)]) --j;
    return j + 1;
}

const FrameState& Chain::state(int k, const ImageF* grey, const Progress& progress)
{
    if (k < 1 || k > frame_count())
        throw InvalidArgument("frame " + std::to_string(k) + " is not one of the scene's frames 1-" +
                              std::to_string(frame_count()));
    for (int j = first_missing(k); j <= k; ++j) compute(j, j == k ? grey : nullptr, progress);
    return *states_[static_cast<std::size_t>(k - 1)];
}

bool Chain::in_cache(int k) const
{
    const auto f = static_cast<std::size_t>(k - 1);
    return k >= 1 && !cache_dir_.empty() && f < keys_.size() && has_state(cache_dir_, k, keys_[f]);
}

const FrameState* Chain::cached(int k, const ImageF& grey, std::string* problem)
{
    if (k < 1 || k > frame_count())
        throw InvalidArgument("frame " + std::to_string(k) + " is not one of the scene's frames 1-" +
                              std::to_string(frame_count()));
    const auto f = static_cast<std::size_t>(k - 1);
    if (states_[f]) return &*states_[f];
    if (cache_dir_.empty() || f >= keys_.size()) return nullptr;
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<FrameState> state = load_state(cache_dir_, k, keys_[f], static_cast<int>(scene_.labels.size()), problem);
    if (!state || state->labels.width() != grey.width() || state->labels.height() != grey.height()) return nullptr;
    state->grey = grey;
    states_[f] = std::move(state);
    ChainTimes t;
    t.cached = true;
    t.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    times_[f] = t;
    return &*states_[f];
}

void Chain::compute(int k, const ImageF* grey, const Progress& progress)
{
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const auto f = static_cast<std::size_t>(k - 1);
    ImageF read;
    if (!grey) {
        read = io::to_luminance(io::read_image(scene_.frames[f]).pixels);
        grey = &read;
    }
    ChainTimes t;
    const bool cache = !cache_dir_.empty() && f < keys_.size();
    std::optional<FrameState> state;
    if (cache) {
        std::string problem;
        state = load_state(cache_dir_, k, keys_[f], static_cast<int>(scene_.labels.size()), &problem);
        if (!problem.empty() && warn_) warn_("cache entry " + problem + "; recomputed");
        if (state && (state->labels.width() != grey->width() || state->labels.height() != grey->height()))
            state.reset();
        if (state) {
            state->grey = *grey;
            t.cached = true;
        }
    }
    if (!state) {
        if (progress) progress(k == 1 ? "paint" : "registration");
        state = k == 1 ? first_frame(scene_, *grey, params_, exec_, &t.stages)
                       : next_frame(scene_, *states_[f - 1], *grey, params_, exec_, nullptr, &t.stages);
        if (cache) save_state(cache_dir_, *state, keys_[f]);
    }
    states_[f] = std::move(state);
    t.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    times_[f] = t;
}

void Chain::edit(Scene scene, int from)
{
    if (scene.frames.size() != scene_.frames.size())
        throw InvalidArgument("chain: an edit must keep the scene's frames");
    scene_ = std::move(scene);
    for (int k = std::max(from, 1); k <= frame_count(); ++k) states_[static_cast<std::size_t>(k - 1)].reset();
}

void Chain::release_before(int k)
{
    for (int j = 1; j < std::min(k, frame_count() + 1); ++j) states_[static_cast<std::size_t>(j - 1)].reset();
}

}  // namespace celkit::track
