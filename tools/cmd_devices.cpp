// `celkit devices`: the Vulkan devices the loader sees, their type, and which one celkit would use.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "celkit/gpu/context.hpp"
#include "commands.hpp"

namespace celkit::cli {

Command add_devices_command(CLI::App& app)
{
    CLI::App* cmd = app.add_subcommand("devices", "List Vulkan devices and the one celkit chooses");
    cmd->footer("Choice: discrete GPU > integrated GPU > virtual GPU > CPU (lavapipe); override with the "
                "environment variable CELKIT_DEVICE=<index or name substring>.");
    return {cmd, [] {
                const std::vector<gpu::DeviceInfo> devices = gpu::enumerate_devices();
                const std::string spec = gpu::device_override_from_env();
                const std::uint32_t chosen = gpu::choose_device_index(devices, spec);
                for (const gpu::DeviceInfo& d : devices)
                    std::printf("%c %u  %-40s %-15s%s\n", d.index == chosen ? '*' : ' ', d.index, d.name.c_str(),
                                gpu::device_type_name(d.type), d.has_compute ? "" : "  (no compute queue)");
                gpu::Context context;
                const gpu::DeviceCaps& c = context.caps();
                std::printf("\nchosen: %u %s%s\n", chosen, c.name.c_str(),
                            spec.empty() ? "" : (" (CELKIT_DEVICE=" + spec + ")").c_str());
                std::printf("  Vulkan %u.%u.%u, subgroup size %u, shared memory %u KiB, max workgroup %u (%u x %u x %u)\n",
                            VK_API_VERSION_MAJOR(c.api_version), VK_API_VERSION_MINOR(c.api_version),
                            VK_API_VERSION_PATCH(c.api_version), c.subgroup_size, c.max_shared_memory / 1024,
                            c.max_workgroup_invocations, c.max_workgroup_size[0], c.max_workgroup_size[1],
                            c.max_workgroup_size[2]);
                std::printf("  storage buffer range %u MiB, timestamps %s", c.max_storage_buffer_range >> 20,
                            c.timestamps ? "yes" : "no");
                if (c.timestamps) std::printf(" (%.3g ns/tick, %u valid bits)", c.timestamp_period_ns, c.timestamp_valid_bits);
                std::printf("\n  storage images: r32f %s, rgba32f %s, rgba8 %s; unified memory %s\n",
                            c.storage_image_r32f ? "yes" : "no", c.storage_image_rgba32f ? "yes" : "no",
                            c.storage_image_rgba8 ? "yes" : "no", c.unified_memory ? "yes" : "no");
                std::printf("  quirks: per-lane memory access %s, streaming column passes %u rows, Laplace pipe %u rows\n",
                            c.quirks.per_lane_memory ? "yes" : "no", c.quirks.stream_column_rows, c.quirks.pipe_rows);
                // What --backend auto runs on this device (backend_policy.cpp).
                std::string gpu_ops, cpu_ops;
                for (const CpuDeviceMeasure& m : cpu_device_measures()) {
                    const BackendDecision d = decide_backend("auto", m.operation, devices, chosen);
                    std::string& list = d.backend == ops::Backend::gpu ? gpu_ops : cpu_ops;
                    list += (list.empty() ? "" : ", ") + std::string(m.operation);
                }
                if (cpu_ops.empty())
                    std::printf("  --backend auto: the GPU path for every operation\n");
                else if (gpu_ops.empty())
                    std::printf(
                        "  --backend auto: the CPU path for every operation (--backend gpu uses this device)\n");
                else
                    std::printf("  --backend auto: the GPU path for %s; the CPU path for %s\n", gpu_ops.c_str(),
                                cpu_ops.c_str());
                return 0;
            }};
}

}  // namespace celkit::cli
