// The GPU multigrid's setup (ops/laplace_multigrid.hpp: laplace_pweights*.comp, laplace_galerkin*.comp)
// against the host, with the validation layer on, on grids of odd sizes (not multiples of a quad or of
// a workgroup, one wider than a workgroup's 64 quads):
// - every level's prolongation weights against their formulas (laplace_pweights0.comp's and
//   laplace_pweights9.comp's headers, the latter from the device's operator of that level) in fp64,
//   within the fp16 rounding they are stored with (2^-10 relative, 1e-7 absolute);
// - every coarse operator against the Galerkin product P^T A P of the level above it, in fp64 from the
//   device's own weights and finer operator, so each level is checked on its own: every entry within
//   1e-5 of its cell's diagonal.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "celkit/gpu/recorder.hpp"
#include "gpu_test.hpp"
#include "ops/laplace_multigrid.hpp"

namespace celkit::test {
namespace {

using ops::laplace::Grid;

constexpr std::uint32_t kFreeBit = 0x8000u, kDirichletBit = 0x80000000u;

// fp16 bits of k / 64 (k in 0 .. 2047: exact, normal or zero).
std::uint32_t half_of(int k)
{
    if (k == 0) return 0;
    const float v = static_cast<float>(k) / 64.0f;
    const std::uint32_t f = std::bit_cast<std::uint32_t>(v);
    const std::uint32_t e = ((f >> 23) & 0xffu) - 127u + 15u;
    return (e << 10) | ((f >> 13) & 0x3ffu);
}

double float_of_half(std::uint32_t h)
{
    const int e = static_cast<int>((h >> 10) & 0x1fu), m = static_cast<int>(h & 0x3ffu);
    const double s = (h & 0x8000u) ? -1.0 : 1.0;
    if (e == 0) return s * std::ldexp(m, -24);
    return s * std::ldexp(1024 + m, e - 25);
}

// A level-0 problem in the packed words of laplace_common.glsl: free, Dirichlet and outside cells,
// random fp16 edge weights with cut (0) edges; edges to outside cells and off the grid do not exist.
struct Level0 {
    int w, h;
    std::vector<int> kind;                 // 0 outside, 1 free, 2 Dirichlet
    std::vector<double> right, down;       // edge weights
    std::vector<std::uint32_t> words;      // padded rows of 4 * ceil(w / 4) cells
    int pitch() const { return 4 * ((w + 3) / 4); }
    bool free(int x, int y) const { return x >= 0 && y >= 0 && x < w && y < h && kind[y * w + x] == 1; }
    double wr(int x, int y) const { return x >= 0 && y >= 0 && x < w && y < h ? right[y * w + x] : 0.0; }
    double wd(int x, int y) const { return x >= 0 && y >= 0 && x < w && y < h ? down[y * w + x] : 0.0; }
};

Level0 make_level0(int w, int h, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_int_distribution<int> weight(1, 320);
    Level0 p{w, h, std::vector<int>(std::size_t(w) * h), std::vector<double>(std::size_t(w) * h),
             std::vector<double>(std::size_t(w) * h), {}};
    for (int& k : p.kind) {
        const double u = unit(rng);
        k = u < 0.07 ? 0 : u < 0.15 ? 2 : 1;
    }
    std::vector<std::uint32_t> bits_right(p.kind.size()), bits_down(p.kind.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * w + x;
            if (p.kind[i] == 0) continue;
            const auto edge = [&](std::uint32_t& bits, double& value) {
                const int k = unit(rng) < 0.1 ? 0 : weight(rng);
                bits = half_of(k);
                value = k / 64.0;
            };
            if (x + 1 < w && p.kind[i + 1] != 0) edge(bits_right[i], p.right[i]);
            if (y + 1 < h && p.kind[i + std::size_t(w)] != 0) edge(bits_down[i], p.down[i]);
        }
    p.words.assign(std::size_t(p.pitch()) * h, 0u);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * w + x;
            if (p.kind[i] == 0) continue;
            p.words[std::size_t(y) * p.pitch() + x] =
                bits_right[i] | (bits_down[i] << 16) | (p.kind[i] == 1 ? kFreeBit : kDirichletBit);
        }
    return p;
}

// A nine-point operator on a w x h grid: entry (dx, dy) in -1..1 of each cell, fp64.
struct Operator9 {
    int w = 0, h = 0;
    std::vector<std::array<double, 9>> a;
    double& at(int x, int y, int dx, int dy) { return a[std::size_t(y) * w + x][(dy + 1) * 3 + dx + 1]; }
    double get(int x, int y, int dx, int dy) const
    {
        if (x < 0 || y < 0 || x >= w || y >= h || x + dx < 0 || y + dy < 0 || x + dx >= w || y + dy >= h) return 0.0;
        return a[std::size_t(y) * w + x][(dy + 1) * 3 + dx + 1];
    }
};

// Level 0's operator: d_i on the diagonal (every edge weight, to Dirichlet cells too), -w_ij to free
// neighbours; rows and columns of cells that are not free are 0.
Operator9 operator_of(const Level0& p)
{
    Operator9 a{p.w, p.h, std::vector<std::array<double, 9>>(std::size_t(p.w) * p.h, std::array<double, 9>{})};
    for (int y = 0; y < p.h; ++y)
        for (int x = 0; x < p.w; ++x) {
            if (!p.free(x, y)) continue;
            const double wl = p.wr(x - 1, y), wr = p.wr(x, y), wu = p.wd(x, y - 1), wd = p.wd(x, y);
            a.at(x, y, 0, 0) = wl + wr + wu + wd;
            if (p.free(x - 1, y)) a.at(x, y, -1, 0) = -wl;
            if (p.free(x + 1, y)) a.at(x, y, 1, 0) = -wr;
            if (p.free(x, y - 1)) a.at(x, y, 0, -1) = -wu;
            if (p.free(x, y + 1)) a.at(x, y, 0, 1) = -wd;
        }
    return a;
}

// Prolongation weights of a level (towards base, base + x, base + y, base + xy) from the device's
// two packHalf2x16 words per padded cell.
using Weights = std::vector<std::array<double, 4>>;
Weights weights_of(const std::vector<std::uint32_t>& packed, const Grid& g)
{
    Weights out(std::size_t(g.width) * g.height);
    const int pitch = 4 * g.quads_per_row();
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
            const std::size_t i = std::size_t(y) * pitch + x;
            const std::uint32_t a = packed[2 * i], b = packed[2 * i + 1];
            out[std::size_t(y) * g.width + x] = {float_of_half(a & 0xffffu), float_of_half(a >> 16), float_of_half(b & 0xffffu),
                                                float_of_half(b >> 16)};
        }
    return out;
}

// The device's five planes (C, E, S, SE, SW; laplace_stencil9.glsl) as a full nine-point operator.
Operator9 operator_of(const std::vector<float>& planes, const Grid& g)
{
    Operator9 a{g.width, g.height, std::vector<std::array<double, 9>>(std::size_t(g.width) * g.height, std::array<double, 9>{})};
    const std::size_t s = g.plane_cells();
    const int pitch = 4 * g.quads_per_row();
    auto entry = [&](int k, int x, int y) -> double {
        if (x < 0 || y < 0 || x >= g.width || y >= g.height) return 0.0;
        return planes[k * s + std::size_t(y) * pitch + x];
    };
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x) {
            a.at(x, y, 0, 0) = entry(0, x, y);
            a.at(x, y, 1, 0) = entry(1, x, y);
            a.at(x, y, -1, 0) = entry(1, x - 1, y);
            a.at(x, y, 0, 1) = entry(2, x, y);
            a.at(x, y, 0, -1) = entry(2, x, y - 1);
            a.at(x, y, 1, 1) = entry(3, x, y);
            a.at(x, y, -1, -1) = entry(3, x - 1, y - 1);
            a.at(x, y, -1, 1) = entry(4, x, y);
            a.at(x, y, 1, -1) = entry(4, x + 1, y - 1);
        }
    return a;
}

// P^T A P with P(i, base_i + (k & 1, k >> 1)) = p_i[k], coarse targets off the coarse grid dropped.
Operator9 galerkin(const Operator9& a, const Weights& p, const Grid& coarse)
{
    Operator9 c{coarse.width, coarse.height,
                std::vector<std::array<double, 9>>(std::size_t(coarse.width) * coarse.height, std::array<double, 9>{})};
    for (int y = 0; y < a.h; ++y)
        for (int x = 0; x < a.w; ++x)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const double a_ij = a.get(x, y, dx, dy);
                    if (a_ij == 0.0) continue;
                    const auto& pi = p[std::size_t(y) * a.w + x];
                    const auto& pj = p[std::size_t(y + dy) * a.w + x + dx];
                    for (int k = 0; k < 4; ++k)
                        for (int l = 0; l < 4; ++l) {
                            const int kx = (x >> 1) + (k & 1), ky = (y >> 1) + (k >> 1);
                            const int lx = ((x + dx) >> 1) + (l & 1), ly = ((y + dy) >> 1) + (l >> 1);
                            if (kx >= coarse.width || ky >= coarse.height || lx >= coarse.width || ly >= coarse.height) continue;
                            if (pi[k] == 0.0 || pj[l] == 0.0) continue;
                            c.at(kx, ky, lx - kx, ly - ky) += pi[k] * a_ij * pj[l];
                        }
                }
    return c;
}

// v rounded to the nearest fp16 as packHalf2x16 does (in the range the weights take).
double fp16(double v)
{
    if (v == 0.0) return 0.0;
    int e;
    std::frexp(v, &e);
    const double ulp = std::ldexp(1.0, std::max(e - 11, -24));
    return std::nearbyint(v / ulp) * ulp;
}

// Level 0's weights by laplace_pweights0.comp's formulas.
Weights expected_weights0(const Level0& p)
{
    Weights w(std::size_t(p.w) * p.h, std::array<double, 4>{});
    auto couplings = [&](int x, int y, double& l, double& r, double& u, double& dn, double& d) {
        const double wl = p.wr(x - 1, y), wr = p.wr(x, y), wu = p.wd(x, y - 1), wd = p.wd(x, y);
        d = wl + wr + wu + wd;
        l = p.free(x - 1, y) ? wl : 0.0, r = p.free(x + 1, y) ? wr : 0.0;
        u = p.free(x, y - 1) ? wu : 0.0, dn = p.free(x, y + 1) ? wd : 0.0;
    };
    for (int y = 0; y < p.h; ++y)
        for (int x = 0; x < p.w; ++x) {
            if (!p.free(x, y) || ((x & 1) && (y & 1))) continue;
            double l, r, u, dn, d;
            couplings(x, y, l, r, u, dn, d);
            auto& o = w[std::size_t(y) * p.w + x];
            if (!(x & 1) && !(y & 1)) o = {1.0, 0.0, 0.0, 0.0};
            else if (x & 1) {
                const double ac = d - u - dn;
                if (ac > 1e-6 * d) o = {fp16(l / ac), fp16(r / ac), 0.0, 0.0};
            } else {
                const double ac = d - l - r;
                if (ac > 1e-6 * d) o = {fp16(u / ac), 0.0, fp16(dn / ac), 0.0};
            }
        }
    for (int y = 1; y < p.h; y += 2)
        for (int x = 1; x < p.w; x += 2) {
            if (!p.free(x, y)) continue;
            double l, r, u, dn, d;
            couplings(x, y, l, r, u, dn, d);
            if (d <= 0.0) continue;
            auto at = [&](int cx, int cy) {
                return cx < p.w && cy < p.h ? w[std::size_t(cy) * p.w + cx] : std::array<double, 4>{};
            };
            const auto pl = at(x - 1, y), pr = at(x + 1, y), pu = at(x, y - 1), pd = at(x, y + 1);
            w[std::size_t(y) * p.w + x] = {(l * pl[0] + u * pu[0]) / d, (r * pr[0] + u * pu[1]) / d,
                                           (l * pl[2] + dn * pd[0]) / d, (r * pr[2] + dn * pd[1]) / d};
        }
    return w;
}

// A coarse level's weights by laplace_pweights9.comp's formulas, from its operator.
Weights expected_weights9(const Operator9& a)
{
    Weights w(std::size_t(a.w) * a.h, std::array<double, 4>{});
    auto c_of = [](double entry) { return std::max(-entry, 0.0); };
    for (int pass = 0; pass < 2; ++pass)  // the edge points, then the centres that average them
        for (int y = 0; y < a.h; ++y)
            for (int x = 0; x < a.w; ++x) {
                const bool odd_x = (x & 1) != 0, odd_y = (y & 1) != 0;
                if ((pass == 1) != (odd_x && odd_y)) continue;
                const double c = a.get(x, y, 0, 0);
                if (c <= 0.0) continue;
                const double cw = c_of(a.get(x, y, -1, 0)), ce = c_of(a.get(x, y, 1, 0));
                const double cn = c_of(a.get(x, y, 0, -1)), cs = c_of(a.get(x, y, 0, 1));
                const double cnw = c_of(a.get(x, y, -1, -1)), cse = c_of(a.get(x, y, 1, 1));
                const double cne = c_of(a.get(x, y, 1, -1)), csw = c_of(a.get(x, y, -1, 1));
                auto& o = w[std::size_t(y) * a.w + x];
                // Whether the diagonal (x + dx, y + dy)'s link to the coarse neighbour on its side exists.
                auto vertical_link = [&](int dx, int dy) { return a.get(x + dx, y + dy, 0, dy < 0 ? 1 : -1) != 0.0; };
                auto horizontal_link = [&](int dx, int dy) { return a.get(x + dx, y + dy, dx < 0 ? 1 : -1, 0) != 0.0; };
                // A linked diagonal joins its coarse neighbour; else it is cancelled like the couplings across the line.
                auto join = [](bool linked, double coupling, double& num, double& den) {
                    if (linked) num += coupling;
                    else den -= coupling;
                };
                if (!odd_x && !odd_y) {
                    o = {1.0, 0.0, 0.0, 0.0};
                } else if (odd_x && !odd_y) {
                    double num_w = cw, num_e = ce, den = c - cn - cs;
                    join(vertical_link(-1, -1), cnw, num_w, den);
                    join(vertical_link(-1, 1), csw, num_w, den);
                    join(vertical_link(1, -1), cne, num_e, den);
                    join(vertical_link(1, 1), cse, num_e, den);
                    if (den > 1e-6 * c) o = {fp16(num_w / den), fp16(num_e / den), 0.0, 0.0};
                } else if (!odd_x && odd_y) {
                    double num_n = cn, num_s = cs, den = c - cw - ce;
                    join(horizontal_link(-1, -1), cnw, num_n, den);
                    join(horizontal_link(1, -1), cne, num_n, den);
                    join(horizontal_link(-1, 1), csw, num_s, den);
                    join(horizontal_link(1, 1), cse, num_s, den);
                    if (den > 1e-6 * c) o = {fp16(num_n / den), 0.0, fp16(num_s / den), 0.0};
                } else {
                    auto at = [&](int cx, int cy) {
                        return cx < a.w && cy < a.h ? w[std::size_t(cy) * a.w + cx] : std::array<double, 4>{};
                    };
                    const auto pw_w = at(x - 1, y), pw_e = at(x + 1, y), pw_n = at(x, y - 1), pw_s = at(x, y + 1);
                    o = {(cw * pw_w[0] + cn * pw_n[0] + cnw) / c, (ce * pw_e[0] + cn * pw_n[1] + cne) / c,
                         (cw * pw_w[2] + cs * pw_s[0] + csw) / c, (ce * pw_e[2] + cs * pw_s[1] + cse) / c};
                }
            }
    return w;
}

// Weights that differ from the formulas' by more than the fp16 rounding.
long weight_errors(const Weights& got, const Weights& want)
{
    long errors = 0;
    for (std::size_t i = 0; i < got.size(); ++i)
        for (int k = 0; k < 4; ++k) errors += std::abs(got[i][k] - want[i][k]) > std::ldexp(std::abs(want[i][k]), -10) + 1e-7;
    return errors;
}

class LaplaceSetup : public GpuTest {};

TEST_F(LaplaceSetup, CoarseOperatorsAreTheGalerkinProductsOfTheDevicesWeights)
{
    for (const auto& [w, h] : {std::pair{77, 53}, std::pair{521, 37}}) {
        SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
        const Level0 p = make_level0(w, h, static_cast<unsigned>(w * h));
        ops::laplace::Multigrid mg(context(), {w, h}, 1);
        ASSERT_GE(mg.levels(), 3);
        gpu::Buffer coef = gpu::storage_buffer(context(), p.words.size() * 4);
        std::vector<std::vector<std::uint32_t>> pw(std::size_t(mg.levels()));
        std::vector<std::vector<float>> a9(std::size_t(mg.levels()));
        {
            gpu::Recorder rec(context());
            rec.upload(coef, std::as_bytes(std::span(p.words)));
            mg.record_setup(rec, coef);
            for (int l = 0; l < mg.levels(); ++l) {
                const Grid& g = mg.level_grid(l);
                if (l + 1 < mg.levels()) {
                    pw[std::size_t(l)].resize(g.plane_cells() * 2);
                    rec.download(mg.prolongation(l), std::as_writable_bytes(std::span(pw[std::size_t(l)])));
                }
                if (l > 0) {
                    a9[std::size_t(l)].resize(g.plane_cells() * 5);
                    rec.download(mg.operator9(l), std::as_writable_bytes(std::span(a9[std::size_t(l)])));
                }
            }
            rec.submit();
        }
        // Level 0's weights by their formulas.
        EXPECT_EQ(weight_errors(weights_of(pw[0], mg.level_grid(0)), expected_weights0(p)), 0);
        // Each coarse operator from the level above it.
        Operator9 fine = operator_of(p);
        for (int l = 0; l + 1 < mg.levels(); ++l) {
            SCOPED_TRACE("level " + std::to_string(l + 1));
            const Grid& cg = mg.level_grid(l + 1);
            const Weights weights = weights_of(pw[std::size_t(l)], mg.level_grid(l));
            if (l > 0) {
                EXPECT_EQ(weight_errors(weights, expected_weights9(fine)), 0) << "the weights of level " << l;
            }
            const Operator9 want = galerkin(fine, weights, cg);
            const Operator9 got = operator_of(a9[std::size_t(l + 1)], cg);
            long errors = 0, live = 0;
            double worst = 0.0;
            for (int y = 0; y < cg.height; ++y)
                for (int x = 0; x < cg.width; ++x) {
                    const double diag = want.get(x, y, 0, 0);
                    live += diag > 0.0;
                    for (int dy = -1; dy <= 1; ++dy)
                        for (int dx = -1; dx <= 1; ++dx) {
                            // The device keeps no row whose diagonal is not positive.
                            const double expected = diag > 0.0 ? want.get(x, y, dx, dy) : 0.0;
                            const double e = std::abs(got.get(x, y, dx, dy) - expected) / std::max(diag, 1e-30);
                            worst = std::max(worst, diag > 0.0 ? e : std::abs(got.get(x, y, dx, dy)));
                            errors += diag > 0.0 ? e > 1e-5 : got.get(x, y, dx, dy) != 0.0;
                        }
                }
            EXPECT_EQ(errors, 0) << "worst " << worst;
            EXPECT_GT(live, cg.width * cg.height / 2);
            fine = got;
        }
    }
}

}  // namespace
}  // namespace celkit::test
