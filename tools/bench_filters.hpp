// `celkit bench filters` (bench_filters.cpp), run by cmd_bench.cpp.
#pragma once

#include <string>
#include <vector>

#include "celkit/gpu/context.hpp"

namespace celkit::cli {

int run_bench_filters(const std::vector<std::pair<int, int>>& sizes, int repeat, float sigma, gpu::Context& context);

}  // namespace celkit::cli
