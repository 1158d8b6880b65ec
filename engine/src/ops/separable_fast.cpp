// Fast CPU separable filters (see separable_fast.hpp): the ring of filtered rows, the symmetric and
// polyphase tap loops, and the planes; the loops along x are separable_sweep.hpp's.
#include "separable_fast.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

#include "celkit/ops/filter_kernels.hpp"
#include "separable_sweep.hpp"

namespace celkit::ops::detail {

namespace {

// One sweep of `count` taps of the given kind (separable_sweep.hpp picks the ISA).
void run(SweepKind kind, float* out, int n, const SweepTaps& taps)
{
    sweeps().fn[kind][taps.count](out, n, taps);
}

// out (=|+=) half[0] at(0) + sum_{k=1..r} half[k] (at(-k) + at(k)); at(k) points at the samples k away
// along the filtered axis (a shifted row pointer, or another row of the ring).
template <typename At>
void symmetric(float* out, int n, std::span<const float> half, At at, bool accumulate)
{
    const int r = static_cast<int>(half.size()) - 1;
    bool first = true;
    for (int k = 1; first || k <= r; k += kTapsPerSweep) {
        SweepTaps t;
        t.count = std::clamp(r - k + 1, 0, kTapsPerSweep);
        for (int j = 0; j < t.count; ++j) {
            t.a[j] = at(-(k + j));
            t.b[j] = at(k + j);
            t.w[j] = half[k + j];
        }
        if (first) {
            t.c = at(0);
            t.wc = half[0];
        }
        run(first ? (accumulate ? pairs_centre_add : pairs_centre_set) : pairs_add, out, n, t);
        first = false;
    }
}

// out (=|+=) sum_{m=0..taps-1} w[m] at(m): a kernel without symmetry (a polyphase phase).
template <typename At>
void general(float* out, int n, std::span<const float> w, At at, bool accumulate)
{
    const int taps = static_cast<int>(w.size());
    for (int m = 0; m < taps; m += kTapsPerSweep) {
        SweepTaps t;
        t.count = std::clamp(taps - m, 0, kTapsPerSweep);
        for (int j = 0; j < t.count; ++j) {
            t.a[j] = at(m + j);
            t.w[j] = w[m + j];
        }
        run(m == 0 && !accumulate ? single_set : single_add, out, n, t);
    }
}

std::vector<float> half_of(std::span<const float> kernel)
{
    const std::size_t r = kernel.size() / 2;
    return {kernel.begin() + static_cast<std::ptrdiff_t>(r), kernel.end()};
}

// A row with `pad` clamped samples on both sides: row.data() + pad is sample 0.
class PaddedRow {
public:
    PaddedRow(int n, int pad) : n_(n), pad_(pad), buf_(static_cast<std::size_t>(n + 2 * pad)) {}
    const float* load(const float* src)
    {
        std::fill_n(buf_.begin(), pad_, src[0]);
        std::memcpy(buf_.data() + pad_, src, sizeof(float) * static_cast<std::size_t>(n_));
        std::fill_n(buf_.begin() + pad_ + n_, pad_, src[n_ - 1]);
        return buf_.data() + pad_;
    }

private:
    int n_, pad_;
    std::vector<float> buf_;
};

// Rows filtered once each, kept for the column stage: slot (row mod size) holds that source row's
// results (one or more outputs per row, `planes` of `width` floats each).
class RowRing {
public:
    RowRing(int size, int planes, int width)
        : size_(size), planes_(planes), width_(width), data_(static_cast<std::size_t>(size) * planes * width)
    {
    }
    float* slot(int row, int plane)
    {
        return data_.data() + (static_cast<std::size_t>(row % size_) * planes_ + plane) * width_;
    }

private:
    int size_, planes_, width_;
    std::vector<float> data_;
};

}  // namespace

void symmetric_filter_plane(const float* src, float* dst, int w, int h, std::span<const float> kernel)
{
    const std::vector<float> half = half_of(kernel);
    const int r = static_cast<int>(half.size()) - 1;
    PaddedRow padded(w, r);
    RowRing ring(2 * r + 1, 1, w);
    int ready = -1;  // source rows [0, ready] are in the ring
    for (int y = 0; y < h; ++y) {
        for (; ready < std::min(h - 1, y + r); ++ready) {
            const float* c = padded.load(src + static_cast<std::size_t>(ready + 1) * w);
            symmetric(
                ring.slot(ready + 1, 0), w, half, [c](int k) { return c + k; }, false);
        }
        const auto at = [&](int k) { return ring.slot(std::clamp(y + k, 0, h - 1), 0); };
        symmetric(dst + static_cast<std::size_t>(y) * w, w, half, at, false);
    }
}

void log_plane(const float* src, float* dst, int w, int h, std::span<const float> smooth, std::span<const float> second)
{
    const std::vector<float> g = half_of(smooth), d = half_of(second);
    const int r = static_cast<int>(g.size()) - 1;
    PaddedRow padded(w, r);
    RowRing ring(2 * r + 1, 2, w);  // plane 0: smooth_x * src, plane 1: second_x * src
    int ready = -1;
    for (int y = 0; y < h; ++y) {
        for (; ready < std::min(h - 1, y + r); ++ready) {
            const float* c = padded.load(src + static_cast<std::size_t>(ready + 1) * w);
            const auto at = [c](int k) { return c + k; };
            symmetric(ring.slot(ready + 1, 0), w, g, at, false);
            symmetric(ring.slot(ready + 1, 1), w, d, at, false);
        }
        float* out = dst + static_cast<std::size_t>(y) * w;
        symmetric(
            out, w, g, [&](int k) { return ring.slot(std::clamp(y + k, 0, h - 1), 1); }, false);
        symmetric(
            out, w, d, [&](int k) { return ring.slot(std::clamp(y + k, 0, h - 1), 0); }, true);
    }
}

void log4x_plane(const float* src, float* dst, int w, int h, std::span<const float> smooth,
                 std::span<const float> second)
{
    const Polyphase4 pg = polyphase4({smooth.begin(), smooth.end()});
    const Polyphase4 pd = polyphase4({second.begin(), second.end()});
    const int lo = pg.lo, taps = pg.count(), dw = 4 * w;  // both kernels have the dense radius
    const auto phase = [taps](const Polyphase4& p, int s) {
        return std::span<const float>(p.taps).subspan(static_cast<std::size_t>(s * taps),
                                                      static_cast<std::size_t>(taps));
    };
    PaddedRow padded(w, std::max(-lo, pg.hi));
    // Rows stage at input resolution: per source row, smooth_x and second_x of the upsampled row (4W).
    RowRing ring(taps, 2, dw);
    std::vector<float> phases(static_cast<std::size_t>(8) * w);  // [kernel][phase][i]
    // Column stage per x chunk, so that the ring rows a chunk reads stay in L1/L2 for the 4 phases.
    constexpr int kChunk = 1024;
    int ready = -1;
    for (int y = 0; y < h; ++y) {
        for (; ready < std::min(h - 1, y + pg.hi); ++ready) {
            const float* c = padded.load(src + static_cast<std::size_t>(ready + 1) * w);
            for (int s = 0; s < 4; ++s) {
                general(
                    phases.data() + static_cast<std::size_t>(s) * w, w, phase(pg, s),
                    [c, lo](int m) { return c + lo + m; }, false);
                general(
                    phases.data() + static_cast<std::size_t>(4 + s) * w, w, phase(pd, s),
                    [c, lo](int m) { return c + lo + m; }, false);
            }
            for (int kernel = 0; kernel < 2; ++kernel) {
                const float* p = phases.data() + static_cast<std::size_t>(4 * kernel) * w;
                float* row = ring.slot(ready + 1, kernel);
                for (int i = 0; i < w; ++i)
                    for (int s = 0; s < 4; ++s) row[4 * i + s] = p[static_cast<std::size_t>(s) * w + i];
            }
        }
        for (int x0 = 0; x0 < dw; x0 += kChunk) {
            const int n = std::min(kChunk, dw - x0);
            for (int s = 0; s < 4; ++s) {
                float* out = dst + (static_cast<std::size_t>(4 * y + s)) * dw + x0;
                const auto rows = [&](int kernel) {
                    return [&, kernel](int m) { return ring.slot(std::clamp(y + lo + m, 0, h - 1), kernel) + x0; };
                };
                general(out, n, phase(pg, s), rows(1), false);  // smooth_y * (second_x * I)
                general(out, n, phase(pd, s), rows(0), true);   // second_y * (smooth_x * I)
            }
        }
    }
}

}  // namespace celkit::ops::detail
