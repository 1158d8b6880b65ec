// Backend names (see backend.hpp).
#include "celkit/ops/backend.hpp"

#include <string>

#include "celkit/core/error.hpp"

namespace celkit::ops {

Backend parse_backend(std::string_view name)
{
    if (name == "cpu") return Backend::cpu;
    if (name == "gpu") return Backend::gpu;
    throw InvalidArgument("unknown backend '" + std::string(name) + "' (expected cpu or gpu)");
}

const char* backend_name(Backend backend) { return backend == Backend::cpu ? "cpu" : "gpu"; }

}  // namespace celkit::ops
