// The inner loops of the fast CPU filters (separable_fast.cpp): one pass along x adding up to four taps
// to a row. Built twice, for the baseline ISA (separable_sweep.cpp) and for AVX2 + FMA
// (separable_sweep_avx2.cpp, x86-64 only), and picked once at run time, the way OpenCV dispatches its
// filters. The loops are plain C++ that GCC and Clang vectorise at -O3 (-fopt-info-vec shows them).
#pragma once

namespace celkit::ops::detail {

inline constexpr int kTapsPerSweep = 4;

// Plain arrays only: the AVX2 translation unit must not instantiate any inline library code that the
// linker could pick for the baseline build.
struct SweepTaps {
    const float* c = nullptr;  // centre tap (pairs_centre_*): wc * c[x]
    float wc = 0.0f;
    const float* a[kTapsPerSweep] = {};  // tap j: w[j] * (a[j][x] + b[j][x]) (pairs) or w[j] * a[j][x] (single)
    const float* b[kTapsPerSweep] = {};
    float w[kTapsPerSweep] = {};
    int count = 0;  // taps used, 0 .. kTapsPerSweep
};

enum SweepKind {
    pairs_centre_set,  // out = centre + pairs
    pairs_centre_add,  // out += centre + pairs
    pairs_add,         // out += pairs
    single_set,        // out = singles
    single_add,        // out += singles
    sweep_kinds
};

using SweepFn = void (*)(float* out, int n, const SweepTaps& taps);
struct Sweeps {
    const char* isa;
    SweepFn fn[sweep_kinds][kTapsPerSweep + 1];  // [kind][count]
};

const Sweeps& sweeps_baseline();
const Sweeps* sweeps_avx2();  // nullptr where not built
// The fastest table this CPU runs (AVX2 + FMA where present); chosen on the first call.
const Sweeps& sweeps();
// Tests: use `table` from now on (nullptr: back to the automatic choice).
void force_sweeps(const Sweeps* table);

}  // namespace celkit::ops::detail
