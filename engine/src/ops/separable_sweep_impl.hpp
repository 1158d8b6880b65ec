// The sweep loops of separable_sweep.hpp, included once per ISA by separable_sweep.cpp and
// separable_sweep_avx2.cpp inside an anonymous namespace (no include guard on purpose).
// out[x] (=|+=) wc c[x] + sum_{j<T} w_j (a_j[x] + b_j[x])  (Pair)  or  sum_{j<T} w_j a_j[x]  (!Pair).
// __restrict parameters let the vectoriser skip alias checks (out never overlaps a tap's row).
template <int T, bool Init, bool Centre, bool Pair>
void sweep_loop(float* __restrict out, int n, const float* __restrict c, float wc, const float* __restrict a0,
                const float* __restrict b0, float w0, const float* __restrict a1, const float* __restrict b1, float w1,
                const float* __restrict a2, const float* __restrict b2, float w2, const float* __restrict a3,
                const float* __restrict b3, float w3)
{
    for (int x = 0; x < n; ++x) {
        float s = Init ? 0.0f : out[x];
        if constexpr (Centre) s += wc * c[x];
        if constexpr (Pair) {
            if constexpr (T > 0) s += w0 * (a0[x] + b0[x]);
            if constexpr (T > 1) s += w1 * (a1[x] + b1[x]);
            if constexpr (T > 2) s += w2 * (a2[x] + b2[x]);
            if constexpr (T > 3) s += w3 * (a3[x] + b3[x]);
        } else {
            if constexpr (T > 0) s += w0 * a0[x];
            if constexpr (T > 1) s += w1 * a1[x];
            if constexpr (T > 2) s += w2 * a2[x];
            if constexpr (T > 3) s += w3 * a3[x];
        }
        out[x] = s;
    }
}

template <int T, bool Init, bool Centre, bool Pair>
void sweep_fn(float* out, int n, const celkit::ops::detail::SweepTaps& t)
{
    sweep_loop<T, Init, Centre, Pair>(out, n, t.c, t.wc, t.a[0], t.b[0], t.w[0], t.a[1], t.b[1], t.w[1], t.a[2], t.b[2],
                                      t.w[2], t.a[3], t.b[3], t.w[3]);
}

template <bool Init, bool Centre, bool Pair>
constexpr void fill_kind(celkit::ops::detail::Sweeps& table, int kind)
{
    table.fn[kind][0] = sweep_fn<0, Init, Centre, Pair>;
    table.fn[kind][1] = sweep_fn<1, Init, Centre, Pair>;
    table.fn[kind][2] = sweep_fn<2, Init, Centre, Pair>;
    table.fn[kind][3] = sweep_fn<3, Init, Centre, Pair>;
    table.fn[kind][4] = sweep_fn<4, Init, Centre, Pair>;
}

constexpr celkit::ops::detail::Sweeps make_sweeps(const char* isa)
{
    using namespace celkit::ops::detail;
    Sweeps table{isa, {}};
    fill_kind<true, true, true>(table, pairs_centre_set);
    fill_kind<false, true, true>(table, pairs_centre_add);
    fill_kind<false, false, true>(table, pairs_add);
    fill_kind<true, false, false>(table, single_set);
    fill_kind<false, false, false>(table, single_add);
    return table;
}
