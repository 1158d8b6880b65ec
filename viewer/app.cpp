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
#include "backend_policy.hpp"
#include "bench.hpp"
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

// What the left mouse button does on the frame.
enum class Tool { light, scribble, erase, depth };

// The editing state: the scene as edited in the window, the tool and what is being drawn.
struct Editor {
    Scene scene;
    bool read_only = false;  // the bundled sample: save refuses
    Tool tool = Tool::light;
    int label = 1;
    bool hard = false;
    bool show = false;                // draw the scribbles and depth arrows over the frame (always
                                      // while an editing tool is chosen)
    std::vector<ScenePoint> stroke;   // the scribble or arrow being drawn (image coordinates)
    std::string message;              // the last save or edit message
    bool save_requested = false;
};

ImU32 label_colour(const Label& l)
{
    if (l.kind == LabelKind::color)
        return IM_COL32(static_cast<int>(l.color[0] * 255.0f), static_cast<int>(l.color[1] * 255.0f), static_cast<int>(l.color[2] * 255.0f), 255);
    return l.kind == LabelKind::texture ? IM_COL32(230, 200, 60, 255) : IM_COL32(120, 170, 255, 255);
}

// The scribbles and depth arrows of the shown frame over the image, and the stroke being drawn.
void draw_overlay(const Editor& ed, const std::vector<Scribble>& scribbles, const std::vector<DepthConstraint>& depth,
                  const View& view)
{
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    auto at = [&](const ScenePoint& p) { return ImVec2(view.offset_x + p.x * view.zoom, view.offset_y + p.y * view.zoom); };
    auto polyline = [&](const std::vector<ScenePoint>& pts, ImU32 colour, float width) {
        if (pts.size() == 1) dl->AddCircleFilled(at(pts[0]), 0.5f * width + 1.0f, colour);
        for (std::size_t i = 1; i < pts.size(); ++i) dl->AddLine(at(pts[i - 1]), at(pts[i]), colour, width);
    };
    if (ed.show || ed.tool != Tool::light) {
        for (const Scribble& s : scribbles)
            polyline(s.points, label_colour(ed.scene.labels[static_cast<std::size_t>(s.label)]), std::max(1.5f, s.width * view.zoom * 0.5f));
        for (const DepthConstraint& c : depth) {
            if (c.kind == DepthKind::equal) {
                polyline(c.equal, IM_COL32(255, 255, 255, 200), 1.5f);
                continue;
            }
            dl->AddLine(at(c.front), at(c.back), IM_COL32(255, 60, 200, 230), 2.0f);
            dl->AddCircleFilled(at(c.front), 4.0f, IM_COL32(255, 60, 200, 230));
            dl->AddCircle(at(c.back), 5.0f, IM_COL32(255, 60, 200, 230), 0, 2.0f);
        }
    }
    if (!ed.stroke.empty()) {
        const ImU32 colour = ed.tool == Tool::depth ? IM_COL32(255, 60, 200, 255) : label_colour(ed.scene.labels[static_cast<std::size_t>(ed.label)]);
        polyline(ed.stroke, colour, 3.0f);
    }
}

// The controls panel: the pass shown, the layers, the light and the effect parameters (edits `look`),
// and the editing tools (edits `ed`).
void controls_panel(Look& look, Editor& ed, const Scene& scene, const Frame* shown, int ww, int wh)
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
    ImGui::SliderFloat("ambient", &look.settings.shading.ambient, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
    section("effects");
    ImGui::SliderFloat("rounding", &look.settings.rounding.strength, 0.0f, 2.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
    ImGui::SliderFloat("AO radius", &look.settings.occlusion.radius, 1.0f, 40.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
    ImGui::SliderFloat("AO strength", &look.settings.occlusion.strength, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
    if (ImGui::Button("reset to the scene")) look.settings = render::RenderSettings::of(scene);
    section("edit (left drag on the frame)");
    int tool = static_cast<int>(ed.tool);
    ImGui::RadioButton("light", &tool, 0);
    ImGui::SameLine();
    ImGui::RadioButton("scribble", &tool, 1);
    ImGui::SameLine();
    ImGui::RadioButton("erase", &tool, 2);
    ImGui::SameLine();
    ImGui::RadioButton("depth", &tool, 3);
    ed.tool = static_cast<Tool>(tool);
    ImGui::SetNextItemWidth(150.0f);
    if (ImGui::BeginCombo("label", ed.scene.labels[static_cast<std::size_t>(ed.label)].name.c_str())) {
        for (std::size_t i = 0; i < ed.scene.labels.size(); ++i)
            if (ImGui::Selectable(ed.scene.labels[i].name.c_str(), static_cast<int>(i) == ed.label)) ed.label = static_cast<int>(i);
        ImGui::EndCombo();
    }
    ImGui::SameLine();
    ImGui::Checkbox("hard", &ed.hard);
    ImGui::Checkbox("show scribbles", &ed.show);
    ImGui::SameLine();
    if (ImGui::Button("save (Ctrl+S)")) ed.save_requested = true;
    if (!ed.message.empty()) ImGui::TextWrapped("%s", ed.message.c_str());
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
            else if (r.free_pixels != 0) ImGui::Text("%s: %d cycles, residual %.1e", name, r.iterations, r.relative_residual);
        };
        solve("normals", shown->stats.normals, shown->stats.normals_reused);
        solve("rounding", shown->stats.rounding, shown->stats.rounding_reused);
    }
    ImGui::End();
}

// Saves the edited scene over its file (atomically; the loader refused unknown keys, so nothing of the
// file is lost), or to `file` when given.
void save(Editor& ed, const std::filesystem::path& scene_file, const std::filesystem::path& file = {})
{
    if (file.empty() && ed.read_only) {
        ed.message = "the bundled sample is not saved over: open a copy of it to keep edits";
        return;
    }
    const std::filesystem::path target = file.empty() ? scene_file : file;
    save_scene(rebase_scene(ed.scene, std::filesystem::absolute(target).parent_path()), target);
    ed.message = "saved " + target.string();
}

// A script action applied to the look / playhead / scene; false for the blocking ones (wait, screenshot).
bool apply(const Action& a, Look& look, int& target, Editor& ed, FrameWorker& worker, int current,
           const std::filesystem::path& scene_file, GLFWwindow* window)
{
    render::RenderSettings& s = look.settings;
    switch (a.kind) {
        case Action::Kind::resize:
            glfwSetWindowSize(window, static_cast<int>(a.values[0]), static_cast<int>(a.values[1]));
            return true;
        case Action::Kind::scribble: {
            Scribble sc;
            for (std::size_t i = 0; i < ed.scene.labels.size(); ++i)
                if (ed.scene.labels[i].name == a.name) sc.label = static_cast<int>(i);
            for (std::size_t i = 0; i + 1 < a.values.size(); i += 2) sc.points.push_back({a.values[i], a.values[i + 1]});
            sc.frame = current;
            ed.scene.scribbles.push_back(sc);
            worker.edit(ed.scene, current);
            return true;
        }
        case Action::Kind::depth: {
            DepthConstraint c;
            c.front = {a.values[0], a.values[1]};
            c.back = {a.values[2], a.values[3]};
            ed.scene.depth.push_back(c);
            worker.edit(ed.scene, 1);
            return true;
        }
        case Action::Kind::save: save(ed, scene_file, a.name); return true;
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
    for (const Action& a : script) {
        const std::string where = options.script.string() + ":" + std::to_string(a.line) + ": ";
        if (a.kind == Action::Kind::frame && (a.values[0] < 1 || a.values[0] > static_cast<float>(n) || a.values[0] != std::floor(a.values[0])))
            throw InvalidArgument(where + "frame " + std::to_string(a.values[0]) + " is not one of 1-" + std::to_string(n));
        if (a.kind == Action::Kind::scribble &&
            std::none_of(scene.labels.begin(), scene.labels.end(), [&](const Label& l) { return l.name == a.name; }))
            throw InvalidArgument(where + "the scene has no label \"" + a.name + "\"");
    }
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
        // Where the frames' solves run: the policy of --backend auto for "render solves".
        const gpu::DeviceInfo device{context.device_index(), context.caps().name, context.caps().type, true};
        const cli::BackendDecision solves =
            cli::decide_backend(options.solves, "render solves", {device}, device.index);
        std::printf("celkit-viewer: solves on %s\n", solves.backend == ops::Backend::cpu ? ("the host: " + solves.reason).c_str()
                                                                                         : ("the device: " + solves.summary()).c_str());
        std::fflush(stdout);
        auto worker_owner =
            std::make_unique<FrameWorker>(scene, std::move(assets), context, chain, solves.backend == ops::Backend::cpu);
        FrameWorker& worker = *worker_owner;
        worker.set_on_ready([] { glfwPostEmptyEvent(); });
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
        Bench bench;
        if (options.bench) worker.set_prefetch(false);
        Editor ed;
        ed.scene = scene;
        ed.read_only = options.sample;
        ed.label = scene.labels.size() > 1 ? 1 : 0;

        while (!glfwWindowShouldClose(window.handle)) {
            // Input and finished frames (the worker's on_ready) wake the loop; otherwise it redraws at
            // 10 fps (the status line), leaving the cores to the worker: on a CPU device the UI's
            // drawing competes with the frames it waits for. The benchmark waits the same way.
            glfwWaitEventsTimeout(playing || next_action < script.size() ? 0.005 : 0.1);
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
                if (!apply(a, look, target, ed, worker, current, options.scene, window.handle)) {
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
                if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) ed.save_requested = true;
            }
            if (ed.save_requested) {
                ed.save_requested = false;
                try {
                    save(ed, options.scene);
                } catch (const std::exception& e) {
                    ed.message = std::string("not saved: ") + e.what();
                }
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
                // The cursor in image coordinates (pixel (x, y) covers [x, x + 1) x [y, y + 1)).
                const ScenePoint p{(io.MousePos.x - view.offset_x) / view.zoom, (io.MousePos.y - view.offset_y) / view.zoom};
                const bool inside = p.x >= 0.0f && p.y >= 0.0f && p.x < static_cast<float>(fw) && p.y < static_cast<float>(fh);
                if (ed.tool == Tool::scribble || ed.tool == Tool::depth) {
                    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && inside) ed.stroke = {p};
                    if (ImGui::IsMouseDown(ImGuiMouseButton_Left) && !ed.stroke.empty() && inside) {
                        const ScenePoint& last = ed.stroke.back();
                        if (ed.tool == Tool::depth) ed.stroke.resize(1), ed.stroke.push_back(p);
                        else if (std::hypot(p.x - last.x, p.y - last.y) >= 1.5f) ed.stroke.push_back(p);
                    }
                    if (ImGui::IsMouseReleased(ImGuiMouseButton_Left) && !ed.stroke.empty()) {
                        if (ed.tool == Tool::scribble) {
                            Scribble s;
                            s.label = ed.label, s.points = ed.stroke, s.hard = ed.hard, s.frame = current;
                            ed.scene.scribbles.push_back(s);
                            worker.edit(ed.scene, current);
                            ed.message = "scribble added on frame " + std::to_string(current) + " (unsaved)";
                        } else if (current != 1) {
                            ed.message = "depth arrows are drawn on frame 1 (the chain carries them)";
                        } else if (ed.stroke.size() == 2) {
                            DepthConstraint c;
                            c.front = ed.stroke[0], c.back = ed.stroke[1];
                            ed.scene.depth.push_back(c);
                            worker.edit(ed.scene, 1);
                            ed.message = "depth arrow added (unsaved)";
                        }
                        ed.stroke.clear();
                    }
                } else if (ed.tool == Tool::erase) {
                    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
                        // Points of this frame's own scribbles within 6 screen px of the cursor go.
                        const float r = 6.0f / view.zoom;
                        bool changed = false;
                        auto& all = ed.scene.scribbles;
                        for (Scribble& s : all) {
                            if (s.frame != current) continue;
                            const std::size_t before = s.points.size();
                            std::erase_if(s.points, [&](const ScenePoint& q) { return std::hypot(q.x - p.x, q.y - p.y) < r; });
                            changed = changed || s.points.size() != before;
                        }
                        std::erase_if(all, [](const Scribble& s) { return s.points.empty(); });
                        if (changed) {
                            worker.edit(ed.scene, current);
                            ed.message = "erased on frame " + std::to_string(current) + " (unsaved)";
                        }
                    }
                } else if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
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
            controls_panel(look, ed, scene, latest.get(), ww, wh);
            draw_overlay(ed, worker.scribbles(current), current == 1 ? ed.scene.depth : worker.depth(current), view);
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
            if (options.bench && drawn) {
                bench_step(bench, ready && latest->index == current, target, look, n, latest.get());
                if (bench.phase == 3) {
                    bench_report(bench, context, fw, fh, presenter.extent());
                    break;
                }
            }
            commit();
            if (options.bench && !st.error.empty()) throw Error(st.error);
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
