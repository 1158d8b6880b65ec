// Sweep loops for AVX2 + FMA (compiled with -mavx2 -mfma, x86-64 only; used when the CPU has both).
// Nothing here may instantiate inline library code (see separable_sweep.hpp).
#include "separable_sweep.hpp"

namespace celkit::ops::detail {

namespace {
#include "separable_sweep_impl.hpp"
constexpr Sweeps kAvx2 = make_sweeps("avx2+fma");
}  // namespace

const Sweeps* sweeps_avx2()
{
    return &kAvx2;
}

}  // namespace celkit::ops::detail
