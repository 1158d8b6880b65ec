// --backend auto|cpu|gpu, shared by the subcommands (see commands.hpp; the policy of auto is
// backend_policy.cpp's).
#include <cstdio>

#include "commands.hpp"

namespace celkit::cli {

void BackendChoice::add_option(CLI::App& command)
{
    command
        .add_option("--backend", name,
                    "cpu (reference), gpu (Vulkan compute, on any device) or auto (a GPU when there is one; a CPU "
                    "implementation of Vulkan only where it was measured faster)")
        ->check(CLI::IsMember({"auto", "cpu", "gpu"}))
        ->capture_default_str();
}

BackendUse BackendChoice::resolve(std::string_view operation, std::unique_ptr<gpu::Context>& context) const
{
    return resolve_backend(name, operation, context);
}

ops::Exec BackendChoice::resolve(std::unique_ptr<gpu::Context>& context) const
{
    if (name == "cpu") return ops::Exec::cpu();
    try {
        context = std::make_unique<gpu::Context>(backend_context_options());
    } catch (const gpu::VulkanUnavailable& e) {
        if (name == "gpu") throw;
        std::fprintf(stderr, "celkit: note: %s; using the CPU backend\n", e.what());
        return ops::Exec::cpu();
    }
    return ops::Exec::gpu(*context);
}

}  // namespace celkit::cli
