// --backend auto|cpu|gpu, shared by the subcommands (see commands.hpp).
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "commands.hpp"

namespace celkit::cli {

void BackendChoice::add_option(CLI::App& command)
{
    command.add_option("--backend", name, "cpu (reference), gpu (Vulkan compute) or auto (gpu if a device exists)")
        ->check(CLI::IsMember({"auto", "cpu", "gpu"}))
        ->capture_default_str();
}

ops::Exec BackendChoice::resolve(std::unique_ptr<gpu::Context>& context) const
{
    if (name == "cpu") return ops::Exec::cpu();
    gpu::ContextOptions options;
    const char* validation = std::getenv("CELKIT_VALIDATION");
    options.validation = validation && std::strcmp(validation, "0") != 0;
    try {
        context = std::make_unique<gpu::Context>(options);
    } catch (const gpu::VulkanUnavailable& e) {
        if (name == "gpu") throw;
        std::fprintf(stderr, "celkit: note: %s; using the CPU backend\n", e.what());
        return ops::Exec::cpu();
    }
    return ops::Exec::gpu(*context);
}

}  // namespace celkit::cli
