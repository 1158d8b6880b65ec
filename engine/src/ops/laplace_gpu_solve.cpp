// GpuSolve (laplace_gpu_solve.hpp): the entry points into its implementation.
#include "laplace_gpu_solve_impl.hpp"

namespace celkit::ops {

GpuSolve::GpuSolve(gpu::Recorder& rec, const Level0Source& source, const LaplaceParams& params, Box box,
                   const gpu::GpuImage* initial, LaplaceGpuCache& cache, std::vector<gpu::PassTime>* times)
    : impl_(std::make_unique<Impl>(rec, source, params, box, initial, cache, times))
{
}
GpuSolve::~GpuSolve() = default;
LaplaceReport GpuSolve::run()
{
    return impl_->run();
}
bool GpuSolve::run_deferred(LaplaceReport* out)
{
    if (!impl_->can_defer()) return false;
    impl_->run_deferred(out);
    return true;
}
void GpuSolve::record_dirichlet_only()
{
    impl_->record_setup(false);
}
void GpuSolve::record_unpad(const gpu::GpuImage& solution)
{
    impl_->record_unpad(solution);
}
ImageF GpuSolve::download()
{
    return impl_->download();
}

}  // namespace celkit::ops
