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
#include "script.hpp"

namespace celkit::viewer {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kPanelHeight = 92;     // the timeline panel at the bottom of the window
constexpr int kControlsWidth = 290;  // the controls panel at the right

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

// Zoom 1 at the top-left when the frame fits beside and above the panels, else fitted and centred.
View fit_view(VkExtent2D window, int width, int height, bool pixel_exact)
{
    const float area_w = std::max(1.0f, static_cast<float>(window.width) - kControlsWidth);
    const float area_h = std::max(1.0f, static_cast<float>(window.height) - kPanelHeight);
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

namespace {

// A titled separator (ImGui 1.86 has no SeparatorText).
void section(const char* title)
{
    ImGui::Spacing();
    ImGui::TextDisabled("%s", title);
    ImGui::Separator();
}

// The controls panel: the pass shown, the layers, the light and the effect parameters; edits `look`.
void controls_panel(Look& look, const Scene& scene, const Frame* shown, int ww, int wh)
{
    ImGui::SetNextWindowPos(ImVec2(static_cast<float>(ww - kControlsWidth), 0.0f));
    ImGui::SetNextWindowSize(ImVec2(static_cast<float>(kControlsWidth), static_cast<float>(std::max(1, wh - kPanelHeight))));
    ImGui::Begin("controls", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                          ImGuiWindowFlags_NoSavedSettings);
    int pass = static_cast<int>(look.pass);
    ImGui::SetNextItemWidth(150.0f);
    if (ImGui::Combo("pass", &pass, kPassNames, IM_ARRAYSIZE(kPassNames))) look.pass = static_cast<Pass>(pass);
    section("layers");
    render::Layers& l = look.settings.layers;
    ImGui::Checkbox("colour", &l.color);
    ImGui::SameLine(100.0f);
    ImGui::Checkbox("texture", &l.texture);
    ImGui::SameLine(190.0f);
    ImGui::Checkbox("lines", &l.lines);
    ImGui::Checkbox("shading", &l.shading);
    ImGui::SameLine(100.0f);
    ImGui::Checkbox("rounding", &l.rounding);
    ImGui::SameLine(190.0f);
    ImGui::Checkbox("AO", &l.occlusion);
    section("light (drag on the frame)");
    std::array<float, 3>& light = look.settings.shading.light;
    ImGui::Text("direction %.2f %.2f %.2f", static_cast<double>(light[0]), static_cast<double>(light[1]), static_cast<double>(light[2]));
    ImGui::SliderFloat("ambient", &look.settings.shading.ambient, 0.0f, 1.0f);
    section("effects");
    ImGui::SliderFloat("rounding", &look.settings.rounding.strength, 0.0f, 2.0f);
    ImGui::SliderFloat("AO radius", &look.settings.occlusion.radius, 1.0f, 40.0f);
    ImGui::SliderFloat("AO strength", &look.settings.occlusion.strength, 0.0f, 1.0f);
    if (ImGui::Button("reset to the scene")) look.settings = render::RenderSettings::of(scene);
    if (shown) {
        section("last render of this frame");
        for (const render::StageTime& t : shown->stats.stages) {
            if (t.gpu_ms >= 0.0)
                ImGui::Text("%-10s %7.1f ms  (GPU %.1f)", t.stage.c_str(), t.wall_ms, t.gpu_ms);
            else
                ImGui::Text("%-10s %7.1f ms", t.stage.c_str(), t.wall_ms);
        }
        const auto solve = [](const char* name, const ops::LaplaceReport& r, bool reused) {
            if (reused) ImGui::Text("%s: reused", name);
            else if (r.free_pixels > 0) ImGui::Text("%s: %d cycles, residual %.1e", name, r.iterations, r.relative_residual);
        };
        solve("normals", shown->stats.normals, shown->stats.normals_reused);
        solve("rounding", shown->stats.rounding, shown->stats.rounding_reused);
    }
    ImGui::End();
}

// A script action applied to the look / playhead; false for the blocking ones (wait, screenshot).
bool apply(const Action& a, Look& look, int& target)
{
    render::RenderSettings& s = look.settings;
    switch (a.kind) {
        case Action::Kind::frame: target = static_cast<int>(a.values[0]); return true;
        case Action::Kind::pass:
            for (int p = 0; p < IM_ARRAYSIZE(kPassNames); ++p)
                if (a.name == std::string(kPassNames[p]).substr(0, a.name.size())) look.pass = static_cast<Pass>(p);
            return true;
        case Action::Kind::layer: {
            const bool on = a.values[0] != 0.0f;
            render::Layers& l = s.layers;
            bool* flag = a.name == "color" ? &l.color : a.name == "texture" ? &l.texture : a.name == "shading" ? &l.shading
                       : a.name == "rounding" ? &l.rounding : a.name == "occlusion" ? &l.occlusion : &l.lines;
            *flag = on;
            return true;
        }
        case Action::Kind::light: s.shading.light = {a.values[0], a.values[1], a.values[2]}; return true;
        case Action::Kind::ambient: s.shading.ambient = a.values[0]; return true;
        case Action::Kind::rounding: s.rounding.strength = a.values[0]; return true;
        case Action::Kind::occlusion: s.occlusion = {a.values[0], a.values[1]}; return true;
        default: return false;
    }
}

}  // namespace

int run_app(const AppOptions& options)
{
    const Scene scene = load_scene(options.scene);
    const int n = static_cast<int>(scene.frames.size());
    if (options.frame < 1 || options.frame > n)
        throw InvalidArgument("--frame " + std::to_string(options.frame) + ": the scene has frames 1-" + std::to_string(n));
    std::vector<Action> script;
    if (!options.script.empty()) script = parse_script(options.script);
    if (!options.screenshot.empty()) {
        script.push_back({Action::Kind::screenshot, options.screenshot.string(), {}, 0});
        script.push_back({Action::Kind::quit, {}, {}, 0});
    }
    for (const Action& a : script)
        if (a.kind == Action::Kind::frame && (a.values[0] < 1 || a.values[0] > static_cast<float>(n) || a.values[0] != std::floor(a.values[0])))
            throw InvalidArgument(options.script.string() + ":" + std::to_string(a.line) + ": frame " +
                                  std::to_string(a.values[0]) + " is not one of 1-" + std::to_string(n));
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
    Window window(fw + kControlsWidth, std::max(fh, 420) + kPanelHeight, title);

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
        int current = options.frame;
        worker.set_playhead(current);
        Look look = worker.look();
        const bool scripted = !script.empty();
        View view = fit_view(presenter.extent(), fw, fh, scripted);
        bool playing = false, fitted = !scripted;
        auto last_step = Clock::now();
        std::size_t next_action = 0;
        auto action_started = Clock::now();
        std::shared_ptr<const Frame> shown;  // the frame on the screen (the last one while computing)

        while (!glfwWindowShouldClose(window.handle)) {
            glfwWaitEventsTimeout(playing || next_action < script.size() ? 0.005 : 1.0 / 30.0);
            int ww = 0, wh = 0;
            glfwGetFramebufferSize(window.handle, &ww, &wh);
            if (ww == 0 || wh == 0) continue;  // minimised

            ImGui_ImplVulkan_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            ImGuiIO& io = ImGui::GetIO();
            int target = current;

            // The script: its non-blocking actions now, a blocking one holds it until its frame is ready.
            const Action* blocking = nullptr;
            while (next_action < script.size()) {
                const Action& a = script[next_action];
                if (a.kind == Action::Kind::quit) break;
                if (!apply(a, look, target)) {
                    blocking = &a;
                    break;
                }
                ++next_action;
                action_started = Clock::now();
            }
            if (next_action < script.size() && script[next_action].kind == Action::Kind::quit) break;

            if (!io.WantCaptureKeyboard && !scripted) {
                if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT)) target = current + 1;
                if (ImGui::IsKeyPressed(GLFW_KEY_LEFT)) target = current - 1;
                if (ImGui::IsKeyPressed(GLFW_KEY_HOME, false)) target = 1;
                if (ImGui::IsKeyPressed(GLFW_KEY_END, false)) target = n;
                if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) playing = !playing;
                if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) fitted = true;
                if (ImGui::IsKeyPressed(GLFW_KEY_1, false)) view = {1.0f, 0.0f, 0.0f}, fitted = false;
            }
            // Wheel: zoom about the cursor; right or middle drag: pan; left drag: the light.
            if (!io.WantCaptureMouse && !scripted) {
                if (io.MouseWheel != 0.0f) {
                    const float z = std::clamp(view.zoom * std::pow(1.15f, io.MouseWheel), 0.05f, 64.0f);
                    const float k = z / view.zoom;
                    view.offset_x = io.MousePos.x - k * (io.MousePos.x - view.offset_x);
                    view.offset_y = io.MousePos.y - k * (io.MousePos.y - view.offset_y);
                    view.zoom = z;
                    fitted = false;
                }
                if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) {
                    view.offset_x += io.MouseDelta.x;
                    view.offset_y += io.MouseDelta.y;
                    fitted = false;
                }
                if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
                    // A virtual trackball over the frame: the cursor's offset from the frame's centre,
                    // in units of half its smaller side, is the light's (x, y).
                    const float r = 0.5f * view.zoom * static_cast<float>(std::min(fw, fh));
                    float lx = (io.MousePos.x - (view.offset_x + 0.5f * view.zoom * static_cast<float>(fw))) / r;
                    float ly = (io.MousePos.y - (view.offset_y + 0.5f * view.zoom * static_cast<float>(fh))) / r;
                    const float len = std::hypot(lx, ly);
                    if (len > 0.98f) lx *= 0.98f / len, ly *= 0.98f / len;
                    look.settings.shading.light = {lx, ly, std::sqrt(std::max(0.0f, 1.0f - lx * lx - ly * ly))};
                }
            }
            if (fitted) view = fit_view(presenter.extent(), fw, fh, false);

            // Playback at the scene's rate; a frame not rendered yet holds the playhead (shown as computing).
            if (playing && std::chrono::duration<double>(Clock::now() - last_step).count() >= 1.0 / scene.fps) {
                const int next = current % n + 1;
                if (const auto f = worker.frame(next); f && worker.current(*f)) {
                    target = next;
                    last_step = Clock::now();
                }
            }

            // What the script, the keys and the mouse changed counts for this frame's readiness; the
            // panels' edits below count from the next.
            auto commit = [&] {
                target = std::clamp(target, 1, n);
                if (target != current) {
                    current = target;
                    worker.set_playhead(current);
                }
                worker.set_look(look);
            };
            commit();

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
            const std::shared_ptr<const Frame> latest = worker.frame(current);
            const bool ready = latest && worker.current(*latest);
            if (!st.error.empty()) {
                ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.4f, 1.0f), "error: %s", st.error.c_str());
            } else if (ready) {
                ImGui::Text("frame %d: %s", current, stage_summary(latest->stats).c_str());
            } else {
                ImGui::Text("frame %d: computing (%s)...", current, st.computing == current ? st.stage.c_str() : "queued");
            }
            ImGui::Text("rendered %d/%d frames with these settings%s%s", st.ready, n, st.computing ? "; working on frame " : "",
                        st.computing ? std::to_string(st.computing).c_str() : "");
            ImGui::End();
            controls_panel(look, scene, latest.get(), ww, wh);
            if (!ready && st.error.empty()) {  // say so over the image too: the shown frame is an older one
                ImGui::SetNextWindowPos(ImVec2(8.0f, 8.0f));
                ImGui::SetNextWindowBgAlpha(0.6f);
                ImGui::Begin("computing", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                                       ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoInputs);
                ImGui::Text("computing frame %d", current);
                ImGui::End();
            }
            ImGui::Render();

            if (latest) shown = latest;
            // A blocking action completes with a drawn frame of the current look (the screenshot captures it).
            const bool completes = blocking && ready && latest->index == current;
            const bool capture = completes && blocking->kind == Action::Kind::screenshot;
            ImageF captured;
            const bool drawn = presenter.draw(shown ? &shown->image : nullptr, shown, view, ImGui::GetDrawData(),
                                              capture ? &captured : nullptr);
            if (completes && drawn) {
                if (capture) {
                    io::write_png(blocking->name, captured);
                    std::printf("%s: frame %d as the window shows it (%dx%d)\n", blocking->name.c_str(), current,
                                captured.width(), captured.height());
                    std::fflush(stdout);
                }
                ++next_action;
                action_started = Clock::now();
            }
            commit();
            if (scripted) {
                if (!st.error.empty()) throw Error(st.error);
                if (blocking && std::chrono::duration<double>(Clock::now() - action_started).count() > options.timeout_s)
                    throw Error("frame " + std::to_string(current) + " not rendered after " +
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
