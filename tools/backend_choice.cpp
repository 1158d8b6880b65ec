// --backend auto|cpu|gpu, shared by the subcommands (see commands.hpp; the policy of auto is
// backend_policy.cpp's).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <utility>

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

namespace {

gpu::ContextOptions context_options()
{
    gpu::ContextOptions options;
    const char* validation = std::getenv("CELKIT_VALIDATION");
    options.validation = validation && std::strcmp(validation, "0") != 0;
    return options;
}

}  // namespace

BackendUse BackendChoice::resolve(std::string_view operation, std::unique_ptr<gpu::Context>& context) const
{
    if (name == "gpu") {  // no fallback: the context's own device choice, its errors on stderr
        context = std::make_unique<gpu::Context>(context_options());
        BackendDecision d = decide_backend(name, operation, context->devices(), context->device_index());
        return {ops::Exec::gpu(*context), std::move(d)};
    }
    // auto: the chosen device's type decides before a logical device is made (none for the CPU path).
    std::vector<gpu::DeviceInfo> devices;
    std::optional<std::uint32_t> chosen;
    if (name == "auto") {
        try {
            devices = gpu::enumerate_devices();
            const char* spec = std::getenv("CELKIT_DEVICE");
            chosen = gpu::choose_device_index(devices, spec ? spec : "");
        } catch (const gpu::VulkanUnavailable& e) {
            std::fprintf(stderr, "celkit: note: %s; using the CPU backend\n", e.what());
        }
    }
    BackendDecision d = decide_backend(name, operation, devices, chosen);
    if (d.backend == ops::Backend::cpu) return {ops::Exec::cpu(), std::move(d)};
    try {
        context = std::make_unique<gpu::Context>(context_options());
    } catch (const gpu::VulkanUnavailable& e) {
        std::fprintf(stderr, "celkit: note: %s; using the CPU backend\n", e.what());
        return {ops::Exec::cpu(), {ops::Backend::cpu, "no usable Vulkan device", ""}};
    }
    return {ops::Exec::gpu(*context), std::move(d)};
}

ops::Exec BackendChoice::resolve(std::unique_ptr<gpu::Context>& context) const
{
    if (name == "cpu") return ops::Exec::cpu();
    try {
        context = std::make_unique<gpu::Context>(context_options());
    } catch (const gpu::VulkanUnavailable& e) {
        if (name == "gpu") throw;
        std::fprintf(stderr, "celkit: note: %s; using the CPU backend\n", e.what());
        return ops::Exec::cpu();
    }
    return ops::Exec::gpu(*context);
}

}  // namespace celkit::cli
