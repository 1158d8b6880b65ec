// celkit-viewer's window loop (app.hpp): one App per window; each drawn frame runs the script's
// actions, the keys and mouse (input.hpp), playback, the panels (panels.hpp), presents the frame and
// steps the benchmark (bench.hpp), then commits the playhead and the look to the FrameWorker.
#include "app.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "actions.hpp"
#include "backend_policy.hpp"
#include "bench.hpp"
#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "frame_worker.hpp"
#include "input.hpp"
#include "panels.hpp"
#include "presenter.hpp"
#include "script.hpp"
#include "session.hpp"
#include "window.hpp"

namespace celkit::viewer {

namespace {

using Clock = std::chrono::steady_clock;

// Where the frames' solves run: the policy of --backend auto for "render solves" on this device.
bool host_solves(const AppOptions& options, const gpu::Context& context)
{
    const gpu::DeviceInfo device{context.device_index(), context.caps().name, context.caps().type, true};
    const cli::BackendDecision solves = cli::decide_backend(options.solves, "render solves", {device}, device.index);
    std::printf("celkit-viewer: solves on %s\n", solves.backend == ops::Backend::cpu ? ("the host: " + solves.reason).c_str()
                                                                                     : ("the device: " + solves.summary()).c_str());
    std::fflush(stdout);
    return solves.backend == ops::Backend::cpu;
}

// The window's GPU objects, the frame worker and the session, for one run of the loop.
class App {
public:
    App(const AppOptions& options, const Scene& scene, render::SceneAssets assets, int fw, int fh, Window& window,
        gpu::Context& context, const ops::Exec& chain, std::vector<Action> script)
        : options_(options), window_(window), context_(context), presenter_(context, window.handle),
          pool_(context.device()), ui_(window.handle, context, presenter_, pool_.pool),
          worker_(std::make_unique<FrameWorker>(scene, std::move(assets), context, chain, host_solves(options, context))),
          session_{scene, options.scene, static_cast<int>(scene.frames.size()), fw, fh, *worker_},
          script_(std::move(script))
    {
        glfwSetWindowUserPointer(window.handle, &presenter_);
        glfwSetFramebufferSizeCallback(window.handle, [](GLFWwindow* w, int, int) {
            static_cast<Presenter*>(glfwGetWindowUserPointer(w))->resized();
        });
        worker_->set_on_ready([] { glfwPostEmptyEvent(); });
        Session& s = session_;
        s.current = s.target = options.frame;
        worker_->set_playhead(s.current);
        s.look = worker_->look();
        s.scripted = !script_.empty();
        s.view = fit_view(presenter_.extent(), fw, fh, s.scripted);
        s.fitted = !s.scripted;
        if (options.bench) worker_->set_prefetch(false);
        s.ed.scene = scene;
        s.ed.read_only = options.sample;
        s.ed.label = scene.labels.size() > 1 ? 1 : 0;
    }

    ~App()
    {
        worker_.reset();  // stops the worker before the window's GPU objects go
        context_.wait_idle();
    }

    // One drawn frame; false once the window is closed, the script has quit or the benchmark is done.
    bool step();

private:
    const Action* run_script();  // the non-blocking actions now; the blocking one that holds the script
    void commit();               // the playhead and the look of this drawn frame to the worker
    void save_if_requested();

    const AppOptions& options_;
    Window& window_;
    gpu::Context& context_;
    Presenter presenter_;
    DescriptorPool pool_;
    Ui ui_;
    std::unique_ptr<FrameWorker> worker_;
    Session session_;
    std::vector<Action> script_;
    std::size_t next_action_ = 0;
    Clock::time_point action_started_ = Clock::now();
    std::shared_ptr<const Frame> shown_;  // the frame on the screen (the last one while computing)
    Bench bench_;
};

const Action* App::run_script()
{
    while (next_action_ < script_.size()) {
        const Action& a = script_[next_action_];
        if (a.kind == Action::Kind::quit || !apply_action(a, session_, window_.handle)) return &a;
        ++next_action_;
        action_started_ = Clock::now();
    }
    return nullptr;
}

void App::commit()
{
    Session& s = session_;
    s.target = std::clamp(s.target, 1, s.frames);
    if (s.target != s.current) {
        s.current = s.target;
        worker_->set_playhead(s.current);
    }
    worker_->set_look(s.look);
}

void App::save_if_requested()
{
    Editor& ed = session_.ed;
    if (!ed.save_requested) return;
    ed.save_requested = false;
    try {
        save(ed, options_.scene);
    } catch (const std::exception& e) {
        ed.message = std::string("not saved: ") + e.what();
    }
}

bool App::step()
{
    Session& s = session_;
    // Input and finished frames (the worker's on_ready) wake the loop; otherwise it redraws at 10 fps
    // (the status line), leaving the cores to the worker: on a CPU device the UI's drawing competes
    // with the frames it waits for. The benchmark waits the same way.
    glfwWaitEventsTimeout(s.playing || next_action_ < script_.size() ? 0.005 : 0.1);
    int ww = 0, wh = 0;
    glfwGetFramebufferSize(window_.handle, &ww, &wh);
    if (ww == 0 || wh == 0) return !glfwWindowShouldClose(window_.handle);  // minimised

    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    s.target = s.current;
    const Action* blocking = run_script();
    if (blocking && blocking->kind == Action::Kind::quit) return false;
    handle_keys(s);
    save_if_requested();
    handle_mouse(s);
    if (s.fitted) s.view = fit_view(presenter_.extent(), s.width, s.height, false);
    advance_playback(s);
    // What the script, the keys and the mouse changed counts for this frame's readiness; the panels'
    // edits below count from the next.
    commit();

    const FrameWorker::Status st = worker_->status();
    const std::shared_ptr<const Frame> latest = worker_->frame(s.current);
    const bool ready = latest && worker_->current(*latest);
    timeline_panel(s, st, latest.get(), ready, ww, wh);
    controls_panel(s.look, s.ed, s.scene, latest.get(), ww, wh);
    draw_overlay(s.ed, worker_->scribbles(s.current), s.current == 1 ? s.ed.scene.depth : worker_->depth(s.current),
                 s.view);
    if (!ready && st.error.empty()) computing_note(s.current);
    ImGui::Render();

    if (latest) shown_ = latest;
    // A blocking action completes with a drawn frame of the current look (the screenshot captures it).
    const bool completes = blocking && ready && latest->index == s.current;
    const bool capture = completes && blocking->kind == Action::Kind::screenshot;
    ImageF captured;
    const bool drawn = presenter_.draw(shown_ ? &shown_->image : nullptr, shown_, s.view, ImGui::GetDrawData(),
                                       capture ? &captured : nullptr);
    if (completes && drawn) {
        if (capture) {
            io::write_png(blocking->name, captured);
            std::printf("%s: frame %d as the window shows it (%dx%d)\n", blocking->name.c_str(), s.current,
                        captured.width(), captured.height());
            std::fflush(stdout);
        }
        ++next_action_;
        action_started_ = Clock::now();
    }
    if (options_.bench && drawn) {
        bench_step(bench_, ready && latest->index == s.current, s.target, s.look, s.frames, latest.get());
        if (bench_.phase == 3) {
            bench_report(bench_, context_, s.width, s.height, presenter_.extent());
            return false;
        }
    }
    commit();
    if ((options_.bench || s.scripted) && !st.error.empty()) throw Error(st.error);
    if (s.scripted && blocking && std::chrono::duration<double>(Clock::now() - action_started_).count() > options_.timeout_s)
        throw Error("frame " + std::to_string(s.current) + " not rendered after " +
                    std::to_string(static_cast<int>(options_.timeout_s)) + " s");
    return !glfwWindowShouldClose(window_.handle);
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
    check_script(script, scene, options.script);
    render::SceneAssets assets;
    try {
        assets = render::load_scene_assets(scene);
    } catch (const Error& e) {
        throw Error(options.scene.string() + ": " + e.what());
    }
    const io::LoadedImage first = io::read_image(scene.frames.front());
    const int fw = first.pixels.width(), fh = first.pixels.height();

    Glfw glfw;
    const std::string title =
        "celkit-viewer - " + (options.sample ? std::string("bundled sample") : options.scene.filename().string());
    Window window(fw + kControlsWidth, std::max(fh, 420) + kPanelHeight, title);
    gpu::Context context(window_context_options(window, options.validation));
    const ops::Exec chain = options.chain_backend == ops::Backend::gpu ? ops::Exec::gpu(context) : ops::Exec::cpu();
    {
        App app(options, scene, std::move(assets), fw, fh, window, context, chain, std::move(script));
        while (app.step()) {
        }
    }
    return validation_status(context, options.validation);
}

}  // namespace celkit::viewer
