// Sweep loops for the baseline ISA, and the run-time choice of the table (separable_sweep.hpp).
#include "separable_sweep.hpp"

#include <atomic>

#include "celkit/ops/filter_kernels.hpp"

namespace celkit::ops::detail {

namespace {
#include "separable_sweep_impl.hpp"
constexpr Sweeps kBaseline = make_sweeps("baseline");
}  // namespace

const Sweeps& sweeps_baseline()
{
    return kBaseline;
}

#ifndef CELKIT_HAVE_AVX2_SWEEPS
const Sweeps* sweeps_avx2()
{
    return nullptr;
}
#endif

namespace {
std::atomic<const Sweeps*> forced{nullptr};
}

void force_sweeps(const Sweeps* table)
{
    forced.store(table, std::memory_order_relaxed);
}

const Sweeps& sweeps()
{
    if (const Sweeps* f = forced.load(std::memory_order_relaxed)) return *f;
    static const Sweeps& chosen = []() -> const Sweeps& {
#if defined(__x86_64__) || defined(__i386__)
        const Sweeps* avx2 = sweeps_avx2();
        if (avx2 && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return *avx2;
#endif
        return kBaseline;
    }();
    return chosen;
}

}  // namespace celkit::ops::detail

namespace celkit::ops {

const char* cpu_filter_isa()
{
    return detail::sweeps().isa;
}

}  // namespace celkit::ops
