// celkit-viewer's window loop (app.hpp): GLFW events, the Dear ImGui timeline, zoom and pan, playback,
// and the screenshot mode the tests drive.
#include "app.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/gpu/check.hpp"
#include "frame_worker.hpp"
#include "presenter.hpp"

namespace celkit::viewer {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kPanelHeight = 92;  // the timeline panel at the bottom of the window

// GLFW's lifetime and its error messages (the last one goes into the exception of a failed call).
struct Glfw {
    Glfw()
    {
        glfwSetErrorCallback([](int, const char* message) { last_error() = message ? message : ""; });
        if (!glfwInit())
            throw Error("cannot open a window (" + last_error() + "); the viewer needs a display (tests run it under xvfb-run)");
    }
    ~Glfw() { glfwTerminate(); }
    static std::string& last_error()
    {
        static std::string e;
        return e;
    }
};

struct Window {
    GLFWwindow* handle = nullptr;
    Window(int width, int height, const std::string& title)
    {
        glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
        handle = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
        if (!handle) throw Error("cannot create the window (" + Glfw::last_error() + ")");
    }
    ~Window() { glfwDestroyWindow(handle); }
};

struct DescriptorPool {
    VkDevice device;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    explicit DescriptorPool(VkDevice d) : device(d)
    {
        const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16}};
        VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        info.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
        info.maxSets = 16;
        info.poolSizeCount = 1;
        info.pPoolSizes = sizes;
        CELKIT_VK_CHECK(vkCreateDescriptorPool(device, &info, nullptr, &pool));
    }
    ~DescriptorPool() { vkDestroyDescriptorPool(device, pool, nullptr); }
};

// Dear ImGui with its GLFW and Vulkan backends, for the window's lifetime.
struct Ui {
    Ui(GLFWwindow* window, gpu::Context& context, Presenter& presenter, VkDescriptorPool pool)
    {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the user's directory
        ImGui::StyleColorsDark();
        ImGui_ImplGlfw_InitForVulkan(window, true);
        ImGui_ImplVulkan_InitInfo info{};
        info.Instance = context.instance();
        info.PhysicalDevice = context.physical_device();
        info.Device = context.device();
        info.QueueFamily = context.queue_family();
        info.Queue = context.queue();
        info.DescriptorPool = pool;
        info.MinImageCount = presenter.min_image_count();
        info.ImageCount = std::max(presenter.image_count(), presenter.min_image_count());
        info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
        info.CheckVkResultFn = [](VkResult r) {
            if (r != VK_SUCCESS) std::fprintf(stderr, "celkit-viewer: Vulkan error %d in the UI\n", static_cast<int>(r));
        };
        ImGui_ImplVulkan_Init(&info, presenter.render_pass());
        presenter.run_once([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
        ImGui_ImplVulkan_DestroyFontUploadObjects();
    }
    ~Ui()
    {
        ImGui_ImplVulkan_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
};

// Zoom 1 at the top-left when the frame fits above the panel, else fitted and centred.
View fit_view(VkExtent2D window, int width, int height, bool pixel_exact)
{
    const float area_w = static_cast<float>(window.width), area_h = std::max(1.0f, static_cast<float>(window.height) - kPanelHeight);
    const float fit = std::min(area_w / static_cast<float>(width), area_h / static_cast<float>(height));
    if (pixel_exact || fit >= 1.0f) return {1.0f, 0.0f, 0.0f};
    return {fit, 0.5f * (area_w - fit * static_cast<float>(width)), 0.5f * (area_h - fit * static_cast<float>(height))};
}

std::string stage_summary(const render::FrameStats& stats)
{
    std::string s;
    double total = 0.0;
    for (const render::StageTime& t : stats.stages) {
        char b[64];
        std::snprintf(b, sizeof b, "%s%s %.0f", s.empty() ? "" : ", ", t.stage.c_str(), t.gpu_ms >= 0.0 ? t.gpu_ms : t.wall_ms);
        s += b;
        total += t.wall_ms;
    }
    char b[48];
    std::snprintf(b, sizeof b, " ms (render %.0f ms)", total);
    return s + b;
}

}  // namespace

int run_app(const AppOptions& options)
{
    const Scene scene = load_scene(options.scene);
    if (options.frame < 1 || options.frame > static_cast<int>(scene.frames.size()))
        throw InvalidArgument("--frame " + std::to_string(options.frame) + ": the scene has frames 1-" +
                              std::to_string(scene.frames.size()));
    render::SceneAssets assets;
    try {
        assets = render::load_scene_assets(scene);
    } catch (const Error& e) {
        throw Error(options.scene.string() + ": " + e.what());
    }
    const io::LoadedImage first = io::read_image(scene.frames.front());
    const int fw = first.pixels.width(), fh = first.pixels.height();

    Glfw glfw;
    const std::string title = "celkit-viewer - " + (options.sample ? std::string("bundled sample") : options.scene.filename().string());
    Window window(std::max(fw, 480), fh + kPanelHeight, title);

    gpu::ContextOptions co;
    co.validation = options.validation;
    std::uint32_t count = 0;
    const char** required = glfwGetRequiredInstanceExtensions(&count);
    if (!required) throw gpu::VulkanUnavailable("GLFW finds no Vulkan window-system support (" + Glfw::last_error() + ")");
    co.instance_extensions.assign(required, required + count);
    co.create_surface = [&](VkInstance instance) {
        VkSurfaceKHR surface = VK_NULL_HANDLE;
        if (glfwCreateWindowSurface(instance, window.handle, nullptr, &surface) != VK_SUCCESS) return VkSurfaceKHR{VK_NULL_HANDLE};
        return surface;
    };
    gpu::Context context(co);
    const ops::Exec chain = options.chain_backend == ops::Backend::gpu ? ops::Exec::gpu(context) : ops::Exec::cpu();

    int status = 0;
    {
        Presenter presenter(context, window.handle);
        DescriptorPool pool(context.device());
        Ui ui(window.handle, context, presenter, pool.pool);
        glfwSetWindowUserPointer(window.handle, &presenter);
        glfwSetFramebufferSizeCallback(window.handle, [](GLFWwindow* w, int, int) {
            static_cast<Presenter*>(glfwGetWindowUserPointer(w))->resized();
        });
        auto worker_owner = std::make_unique<FrameWorker>(scene, std::move(assets), context, chain);
        FrameWorker& worker = *worker_owner;
        const int n = worker.frame_count();
        int current = options.frame;
        worker.set_playhead(current);
        const bool screenshot = !options.screenshot.empty();
        View view = fit_view(presenter.extent(), fw, fh, screenshot);
        bool playing = false, fitted = true;
        auto last_step = Clock::now();
        const auto started = Clock::now();
        std::shared_ptr<const Frame> shown;  // the frame on the screen (the last ready one while computing)

        while (!glfwWindowShouldClose(window.handle)) {
            glfwWaitEventsTimeout(playing ? 0.005 : 1.0 / 30.0);
            int ww = 0, wh = 0;
            glfwGetFramebufferSize(window.handle, &ww, &wh);
            if (ww == 0 || wh == 0) continue;  // minimised

            ImGui_ImplVulkan_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            ImGuiIO& io = ImGui::GetIO();
            int target = current;
            if (!io.WantCaptureKeyboard && !screenshot) {
                if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) target = current + 1;
                if (ImGui::IsKeyPressed(GLFW_KEY_LEFT)) target = current - 1;
                if (ImGui::IsKeyPressed(GLFW_KEY_HOME, false)) target = 1;
                if (ImGui::IsKeyPressed(GLFW_KEY_END, false)) target = n;
                if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) playing = !playing;
                if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) fitted = true;
                if (ImGui::IsKeyPressed(GLFW_KEY_1, false)) view = {1.0f, 0.0f, 0.0f}, fitted = false;
            }
            // Zoom about the cursor with the wheel; pan with the right or middle button.
            if (!io.WantCaptureMouse && !screenshot) {
                if (io.MouseWheel != 0.0f) {
                    const float z = std::clamp(view.zoom * std::pow(1.15f, io.MouseWheel), 0.05f, 64.0f);
                    const float s = z / view.zoom;
                    view.offset_x = io.MousePos.x - s * (io.MousePos.x - view.offset_x);
                    view.offset_y = io.MousePos.y - s * (io.MousePos.y - view.offset_y);
                    view.zoom = z;
                    fitted = false;
                }
                if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) {
                    view.offset_x += io.MouseDelta.x;
                    view.offset_y += io.MouseDelta.y;
                    fitted = false;
                }
            }
            if (fitted && !screenshot) view = fit_view(presenter.extent(), fw, fh, false);

            // Playback at the scene's rate; a frame not computed yet holds the playhead (shown as computing).
            if (playing && std::chrono::duration<double>(Clock::now() - last_step).count() >= 1.0 / scene.fps) {
                const int next = current % n + 1;
                if (worker.frame(next)) {
                    target = next;
                    last_step = Clock::now();
                }
            }

            // The timeline panel.
            const FrameWorker::Status st = worker.status();
            ImGui::SetNextWindowPos(ImVec2(0.0f, static_cast<float>(wh - kPanelHeight)));
            ImGui::SetNextWindowSize(ImVec2(static_cast<float>(ww), static_cast<float>(kPanelHeight)));
            ImGui::Begin("timeline", nullptr,
                         ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
            if (ImGui::Button(playing ? "Pause" : "Play")) playing = !playing;
            ImGui::SameLine();
            if (ImGui::Button("|<")) target = 1;
            ImGui::SameLine();
            if (ImGui::Button("<")) target = current - 1;
            ImGui::SameLine();
            if (ImGui::Button(">")) target = current + 1;
            ImGui::SameLine();
            if (ImGui::Button(">|")) target = n;
            ImGui::SameLine();
            int slider = current;
            ImGui::SetNextItemWidth(std::max(80.0f, static_cast<float>(ww) - 330.0f));
            if (ImGui::SliderInt("##frame", &slider, 1, n, "frame %d")) target = slider;
            ImGui::SameLine();
            ImGui::Text("%d/%d  %.0f fps", current, n, static_cast<double>(scene.fps));
            const std::shared_ptr<const Frame> ready = worker.frame(current);
            if (!st.error.empty()) {
                ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.4f, 1.0f), "error: %s", st.error.c_str());
            } else if (ready) {
                ImGui::Text("frame %d: %s", current, stage_summary(ready->stats).c_str());
            } else {
                ImGui::Text("frame %d: computing (%s)...", current, st.computing ? st.stage.c_str() : "queued");
            }
            ImGui::Text("cached %d/%d frames%s%s", st.ready, n, st.computing ? "; working on frame " : "",
                        st.computing ? std::to_string(st.computing).c_str() : "");
            ImGui::End();
            if (!ready && st.error.empty()) {  // say so over the image too: the shown frame is an older one
                ImGui::SetNextWindowPos(ImVec2(8.0f, 8.0f));
                ImGui::SetNextWindowBgAlpha(0.6f);
                ImGui::Begin("computing", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                                       ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoInputs);
                ImGui::Text("computing frame %d", current);
                ImGui::End();
            }
            ImGui::Render();

            target = std::clamp(target, 1, n);
            if (target != current) {
                current = target;
                worker.set_playhead(current);
            }
            if (ready) shown = ready;
            const bool capture = screenshot && ready && ready->index == options.frame;
            ImageF captured;
            const bool drawn = presenter.draw(shown ? &shown->image : nullptr, shown, view, ImGui::GetDrawData(),
                                              capture ? &captured : nullptr);
            if (capture && drawn) {
                io::write_png(options.screenshot, captured);
                std::printf("%s: frame %d as the window shows it (%dx%d)\n", options.screenshot.string().c_str(), current,
                            captured.width(), captured.height());
                break;
            }
            if (screenshot) {
                if (!st.error.empty()) throw Error(st.error);
                if (std::chrono::duration<double>(Clock::now() - started).count() > options.timeout_s)
                    throw Error("--screenshot: frame " + std::to_string(options.frame) + " not ready after " +
                                std::to_string(static_cast<int>(options.timeout_s)) + " s");
            }
        }
        worker_owner.reset();  // stops the worker before the window's GPU objects go
        context.wait_idle();
    }
    if (options.validation && context.validation_errors() > 0) {
        std::fprintf(stderr, "celkit-viewer: error: %u Vulkan validation errors (last: %s)\n", context.validation_errors(),
                     context.last_validation_message().c_str());
        status = 3;
    }
    return status;
}

}  // namespace celkit::viewer
