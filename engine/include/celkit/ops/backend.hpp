// Where an operator runs: the CPU reference or the GPU compute path of one Vulkan context.
#pragma once

#include <string_view>
#include <vector>

#include "celkit/gpu/recorder.hpp"

namespace celkit::gpu {
class Context;
}

namespace celkit::ops {

enum class Backend { cpu, gpu };

// "cpu" or "gpu"; InvalidArgument naming the value otherwise.
Backend parse_backend(std::string_view name);
const char* backend_name(Backend backend);

struct Exec {
    Backend backend = Backend::cpu;
    gpu::Context* context = nullptr;                   // required when backend == gpu
    std::vector<gpu::PassTime>* pass_times = nullptr;  // GPU runs append their per-pass times here

    static Exec cpu() { return {}; }
    static Exec gpu(gpu::Context& context, std::vector<gpu::PassTime>* times = nullptr)
    {
        return {Backend::gpu, &context, times};
    }
};

}  // namespace celkit::ops
