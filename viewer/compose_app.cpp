// celkit-viewer's composition mode (compose_app.hpp): each drawn frame runs the script's actions (or
// the benchmark's), the keys and mouse, the panel, posts the edited state to the ComposeWorker and
// shows what it has answered: the canvas at (0, 0) at zoom 1 unless zoomed, the source pane beside it.
#include "compose_app.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <span>

#include "backend_policy.hpp"
#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/ops/pack_rgba8.hpp"
#include "compose_actions.hpp"
#include "compose_bench.hpp"
#include "compose_editor.hpp"
#include "compose_script.hpp"
#include "compose_ui.hpp"
#include "compose_worker.hpp"
#include "input.hpp"
#include "panels.hpp"
#include "window.hpp"

namespace celkit::viewer {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Kind = ComposeAction::Kind;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

class ComposeApp {
public:
    ComposeApp(const ComposeAppOptions& options, ComposeEditor editor, Window& window, gpu::Context& context,
               const ops::Exec& exec, std::vector<ComposeAction> script)
        : options_(options), window_(window), context_(context), presenter_(context, window.handle),
          pool_(context.device()), imgui_(window.handle, context, presenter_, pool_.pool), editor_(std::move(editor)),
          worker_({}, {}, exec), script_(std::move(script))
    {
        glfwSetWindowUserPointer(window.handle, &presenter_);
        glfwSetFramebufferSizeCallback(window.handle, [](GLFWwindow* w, int, int) {
            static_cast<Presenter*>(glfwGetWindowUserPointer(w))->resized();
        });
        worker_.set_on_ready([] { glfwPostEmptyEvent(); });
        const compose::Composition& c = editor_.doc().composition;
        ui_.canvas_w = c.width, ui_.canvas_h = c.height;
        scripted_ = !script_.empty() || options.bench;
        ui_.fitted = !scripted_;
        if (!options.source.empty()) set_source(options.source, "--source: ");
        if (options.bench) bench_.emplace(editor_.doc().composition);
        show_source_name(editor_.doc().draft.source);
    }

    ~ComposeApp() { context_.wait_idle(); }

    bool step();

private:
    // The draft's source: the file must exist; the worker reads and segments it.
    void set_source(const fs::path& file, const std::string& where);
    // The panel's source field: the file relative to the current directory where it is below it.
    void show_source_name(const fs::path& file)
    {
        const fs::path relative = file.lexically_relative(fs::current_path());
        const bool below = !relative.empty() && *relative.begin() != "..";
        std::snprintf(ui_.source_text, sizeof ui_.source_text, "%s", (below ? relative : file).string().c_str());
    }
    void post();
    bool settled() const;
    bool run_script();                   // false once a quit has completed
    void keys();
    void mouse();
    void refresh_image();
    void save(const fs::path& file);

    const ComposeAppOptions& options_;
    Window& window_;
    gpu::Context& context_;
    Presenter presenter_;
    DescriptorPool pool_;
    Ui imgui_;
    ComposeEditor editor_;
    ComposeWorker worker_;
    ComposeUi ui_;
    std::vector<ComposeAction> script_;
    std::size_t next_ = 0;
    bool scripted_ = false;
    Clock::time_point action_started_ = Clock::now();
    ComposeActions actions_{editor_};  // the script's non-blocking actions

    // What was posted, and what the screen shows.
    std::uint64_t posted_editor_ = 0, request_ = 0;
    fs::path pending_export_;
    bool export_waiting_ = false;
    std::map<std::uint64_t, Clock::time_point> posted_at_;
    ComposeView view_;
    std::shared_ptr<const SourcePane> shown_pane_;
    std::shared_ptr<const compose::ComposeResult> shown_canvas_;
    std::uint64_t image_pane_version_ = 0, image_canvas_version_ = 0;  // in display_
    bool image_pane_complete_ = false;                                 // with the selection's outline
    std::uint64_t drawn_pane_version_ = 0, drawn_outline_version_ = 0, drawn_canvas_version_ = 0;  // on the screen
    std::shared_ptr<gpu::Image2D> display_;
    std::optional<ComposeBench> bench_;
};

void ComposeApp::set_source(const fs::path& file, const std::string& where)
{
    set_draft_source(editor_, file, where);
    show_source_name(editor_.doc().draft.source);
}

void ComposeApp::post()
{
    if (editor_.version() == posted_editor_ && pending_export_.empty()) return;
    const ComposeDoc& d = editor_.doc();
    ComposeRequest r;
    r.version = ++request_;
    r.composition = d.composition;
    if (!d.draft.source.empty()) {
        r.draft = d.draft;
        r.draft_placeable = placeable(d.draft);
        r.source = d.draft.source;
    }
    r.export_svg = pending_export_;
    export_waiting_ = export_waiting_ || !pending_export_.empty();
    pending_export_.clear();
    posted_editor_ = editor_.version();
    posted_at_[r.version] = Clock::now();
    worker_.post(std::move(r));
}

// The worker has answered the latest state in full and the screen shows it.
bool ComposeApp::settled() const
{
    return editor_.version() == posted_editor_ && pending_export_.empty() && view_.done_version == request_ &&
           drawn_canvas_version_ == request_ && drawn_outline_version_ == request_;
}

void ComposeApp::save(const fs::path& file)
{
    editor_.save(file);
    ui_.message = "saved " + (file.empty() ? editor_.file() : file).string();
}

bool ComposeApp::run_script()
{
    while (next_ < script_.size()) {
        const ComposeAction& a = script_[next_];
        if (!a.blocking()) {
            actions_.apply(a);
            if (a.kind == Kind::source) show_source_name(editor_.doc().draft.source);
            ++next_;
            action_started_ = Clock::now();
            continue;
        }
        if (a.kind == Kind::quit) return false;
        if (a.kind == Kind::export_svg && !export_waiting_ && view_.exported.find(a.name) == std::string::npos) {
            pending_export_ = a.name;
            return true;
        }
        if (!settled()) {
            if (ms_since(action_started_) > options_.timeout_s * 1000.0)
                throw Error(a.where + "the composition was not ready after " + std::to_string(static_cast<int>(options_.timeout_s)) + " s");
            return true;
        }
        if (!view_.fatal.empty()) throw Error(view_.fatal);
        if (!view_.error.empty()) throw InvalidArgument(a.where + view_.error);
        switch (a.kind) {
            case Kind::add:
                try {
                    editor_.add();
                } catch (const InvalidArgument& e) {
                    throw InvalidArgument(a.where + e.what());
                }
                break;
            case Kind::save:
                try {
                    save(a.name);
                } catch (const InvalidArgument& e) {
                    throw InvalidArgument(a.where + e.what());
                }
                std::printf("%s: saved\n", (a.name.empty() ? editor_.file() : fs::path(a.name)).string().c_str());
                break;
            case Kind::export_svg:
                export_waiting_ = false;
                std::printf("%s\n", view_.exported.c_str());
                break;
            case Kind::screenshot: return true;  // completed by step() with the drawn frame
            default: break;
        }
        std::fflush(stdout);
        ++next_;
        action_started_ = Clock::now();
    }
    return true;
}

void ComposeApp::keys()
{
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureKeyboard || scripted_) return;
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) io.KeyShift ? void(editor_.redo()) : void(editor_.undo());
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Y, false)) editor_.redo();
    if (io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S, false)) ui_.save_requested = true;
    if (ImGui::IsKeyPressed(GLFW_KEY_ENTER, false)) {
        try {
            editor_.add();
            ui_.message = "fragment added";
        } catch (const std::exception& e) {
            ui_.message = e.what();
        }
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) ui_.fitted = true;
    if (ImGui::IsKeyPressed(GLFW_KEY_1, false)) ui_.view = {1.0f, 0.0f, 0.0f}, ui_.fitted = false;
}

void ComposeApp::mouse()
{
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureMouse || scripted_) return;
    zoom_and_pan(ui_.view, ui_.fitted);
    const View& v = ui_.view;
    const float ix = (io.MousePos.x - v.offset_x) / v.zoom, iy = (io.MousePos.y - v.offset_y) / v.zoom;
    const ComposeTool tool = ui_.tool;
    const bool on_canvas = tool == ComposeTool::target_scribble || tool == ComposeTool::move;
    const float px = on_canvas ? ix : ix - static_cast<float>(ui_.canvas_w + kPaneGap);
    const ops::Point2 p{px, iy};
    const auto within = [&](float x, float y, int w, int h) {
        return x >= 0.0f && y >= 0.0f && x < static_cast<float>(w) && y < static_cast<float>(h);
    };
    const bool inside = on_canvas ? within(ix, iy, ui_.canvas_w, ui_.canvas_h) : within(px, iy, ui_.pane_w, ui_.pane_h);
    if (!on_canvas && ui_.pane_w == 0) return;
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && inside) {
        ui_.stroke = {p};
        ++ui_.stroke_serial;
    }
    if (ui_.stroke.empty()) return;
    const std::string group = "stroke " + std::to_string(ui_.stroke_serial);
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
        const ops::Point2& last = ui_.stroke.back();
        if (std::hypot(p[0] - last[0], p[1] - last[1]) >= 1.5f) {
            if (tool == ComposeTool::move) {  // the rigid fragment follows the cursor live
                const float dx = p[0] - last[0], dy = p[1] - last[1];
                editor_.edit([&](ComposeDoc& d) {
                    compose::RigidTransform& t = d.draft.transform;
                    if (io.KeyShift) {  // rotate: half a degree per pixel to the right
                        t.rotate = std::remainder(t.rotate + 0.5f * dx, 360.0f);
                    } else if (io.KeyCtrl) {  // scale: 2x per 140 px to the right
                        t.scale = std::clamp(t.scale * std::exp(0.005f * dx), 1.0f / 64.0f, 64.0f);
                    } else {
                        t.translate[0] += dx;
                        t.translate[1] += dy;
                    }
                }, group);
            }
            ui_.stroke.push_back(p);
            // The fragment follows the target scribble as it is drawn.
            if (tool == ComposeTool::target_scribble && ui_.stroke.size() >= 2)
                editor_.edit([&](ComposeDoc& d) { d.draft.scribble_target = ui_.stroke; }, group);
        }
        return;
    }
    if (!ImGui::IsMouseReleased(ImGuiMouseButton_Left)) return;
    const std::vector<ops::Point2> stroke = std::move(ui_.stroke);
    ui_.stroke.clear();
    const bool line = stroke.size() >= 2;
    editor_.edit([&](ComposeDoc& d) {
        segment::Selection& s = d.draft.select;
        switch (tool) {
            case ComposeTool::points: s.points.push_back(stroke.front()); break;
            case ComposeTool::force: s.points.push_back(stroke.front()), s.force = true; break;
            case ComposeTool::scribble: s.scribbles.push_back(stroke); break;
            case ComposeTool::curve:
                if (line) s.curve = stroke, s.closed = ui_.closed_curve;
                break;
            case ComposeTool::cut:
                if (line) s.cuts.push_back(stroke);
                break;
            case ComposeTool::source_scribble:
                if (line) d.draft.scribble_source = stroke;
                break;
            case ComposeTool::target_scribble:
                if (line) d.draft.scribble_target = stroke;
                break;
            case ComposeTool::move: break;
        }
    }, group);
}

// The screen image: the canvas as celkit compose writes it (bytes as the PNG writer rounds them), the
// source pane to its right.
void ComposeApp::refresh_image()
{
    view_ = worker_.view();
    const bool same = view_.pane == shown_pane_ && view_.canvas == shown_canvas_ && display_;
    // The versions the screen answers, also when the worker answered a new state with the same images
    // (a pane kept for a moved scribble).
    image_pane_version_ = view_.source_version;
    image_pane_complete_ = !view_.pane || view_.pane->complete;
    image_canvas_version_ = view_.canvas ? view_.canvas_version : 0;
    if (same) return;
    shown_pane_ = view_.pane;
    shown_canvas_ = view_.canvas;
    const compose::Composition& c = editor_.doc().composition;
    const int cw = c.width, ch = c.height;
    const int pw = shown_pane_ ? shown_pane_->image.width() : 0, ph = shown_pane_ ? shown_pane_->image.height() : 0;
    ui_.pane_w = pw, ui_.pane_h = ph;
    const int W = cw + (pw > 0 ? kPaneGap + pw : 0), H = std::max(ch, ph);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(W) * H * 4, 0);
    for (std::size_t i = 0; i < bytes.size(); i += 4) bytes[i] = bytes[i + 1] = bytes[i + 2] = 40, bytes[i + 3] = 255;
    auto blit = [&](const std::vector<std::uint8_t>& src, int w, int h, int x0) {
        for (int y = 0; y < h; ++y)
            std::copy_n(src.data() + static_cast<std::size_t>(y) * w * 4, static_cast<std::size_t>(w) * 4,
                        bytes.data() + (static_cast<std::size_t>(y) * W + x0) * 4);
    };
    if (shown_canvas_ && shown_canvas_->image.width() == cw && shown_canvas_->image.height() == ch) {
        blit(ops::pack_rgba8_cpu(shown_canvas_->image), cw, ch, 0);
    } else {
        ImageF background(cw, ch, 3);
        for (int y = 0; y < ch; ++y)
            for (int x = 0; x < cw; ++x)
                for (int k = 0; k < 3; ++k) background.at(x, y, k) = c.background[static_cast<std::size_t>(k)];
        blit(ops::pack_rgba8_cpu(background), cw, ch, 0);
    }
    if (shown_pane_) blit(ops::pack_rgba8_cpu(shown_pane_->image), pw, ph, cw + kPaneGap);
    auto image = std::make_shared<gpu::Image2D>(context_, static_cast<std::uint32_t>(W), static_cast<std::uint32_t>(H),
                                                VK_FORMAT_R8G8B8A8_UNORM);
    gpu::Recorder rec(context_);
    const gpu::Buffer& staging = rec.transient<gpu::Buffer>(gpu::storage_buffer(context_, bytes.size()));
    rec.upload(staging, std::as_bytes(std::span(bytes)));
    rec.copy_buffer_to_image(staging, *image);
    rec.submit();
    display_ = std::move(image);
}

bool ComposeApp::step()
{
    // Input and the worker's answers (its on_ready) wake the loop, and so does a frame that moved the
    // script or the screen on; otherwise it redraws at 10 fps (the status), leaving the cores to the
    // worker: on a CPU Vulkan device every drawn frame competes with the composition it waits for.
    glfwWaitEventsTimeout(0.1);
    const std::size_t script_at = next_;
    const std::uint64_t request_at = request_, drawn_at = drawn_pane_version_ + drawn_outline_version_ + drawn_canvas_version_;
    int ww = 0, wh = 0;
    glfwGetFramebufferSize(window_.handle, &ww, &wh);
    if (ww == 0 || wh == 0) return !glfwWindowShouldClose(window_.handle);
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    refresh_image();
    if (!view_.fatal.empty() && scripted_) throw Error(view_.fatal);
    if (!run_script()) return false;
    if (bench_ && bench_->step(editor_, settled(), request_)) {
        bench_->report(context_, editor_.doc().composition, ui_.canvas_w, ui_.canvas_h);
        return false;
    }
    keys();
    mouse();
    if (ui_.load_requested) {
        ui_.load_requested = false;
        try {
            set_source(ui_.source_text, "");
            ui_.message.clear();
        } catch (const std::exception& e) {
            ui_.message = e.what();
        }
    }
    if (ui_.save_requested) {
        ui_.save_requested = false;
        try {
            save({});
        } catch (const std::exception& e) {
            ui_.message = std::string("not saved: ") + e.what();
        }
    }
    if (ui_.export_requested) {
        ui_.export_requested = false;
        pending_export_ = fs::path(editor_.file()).replace_extension(".svg");
    }
    const int image_w = ui_.canvas_w + (ui_.pane_w > 0 ? kPaneGap + ui_.pane_w : 0);
    if (ui_.fitted) ui_.view = fit_view({static_cast<std::uint32_t>(ww), static_cast<std::uint32_t>(wh) + kPanelHeight},
                                        image_w, std::max(ui_.canvas_h, ui_.pane_h), false);
    compose_panel(ui_, editor_, view_, ww, wh);
    compose_overlay(ui_, editor_, shown_pane_.get());
    ImGui::Render();
    post();

    const bool capture = next_ < script_.size() && script_[next_].kind == Kind::screenshot && settled();
    ImageF captured;
    const bool drawn = presenter_.draw(display_.get(), display_, ui_.view, ImGui::GetDrawData(), capture ? &captured : nullptr);
    if (drawn) {
        // The latencies: from the post of a state to the first drawn frame that shows it.
        if (image_pane_version_ > drawn_pane_version_) {
            if (const auto it = posted_at_.find(image_pane_version_); it != posted_at_.end())
                ui_.last_highlight_ms = ms_since(it->second);
            drawn_pane_version_ = image_pane_version_;
        }
        if (image_pane_complete_ && image_pane_version_ > drawn_outline_version_) {
            if (const auto it = posted_at_.find(image_pane_version_); it != posted_at_.end())
                ui_.last_outline_ms = ms_since(it->second);
            drawn_outline_version_ = image_pane_version_;
        }
        if (image_canvas_version_ > drawn_canvas_version_) {
            if (const auto it = posted_at_.find(image_canvas_version_); it != posted_at_.end())
                ui_.last_canvas_ms = ms_since(it->second);
            drawn_canvas_version_ = image_canvas_version_;
        }
        if (bench_) bench_->drawn(drawn_pane_version_, drawn_outline_version_, drawn_canvas_version_);
        posted_at_.erase(posted_at_.begin(), posted_at_.lower_bound(std::min(drawn_outline_version_, drawn_canvas_version_)));
    }
    if (capture && drawn) {
        const ComposeAction& a = script_[next_];
        io::write_png(a.name, captured);
        std::printf("%s: the composition as the window shows it (%dx%d)\n", a.name.c_str(), captured.width(), captured.height());
        std::fflush(stdout);
        ++next_;
        action_started_ = Clock::now();
    }
    if (next_ != script_at || request_ != request_at || drawn_pane_version_ + drawn_outline_version_ + drawn_canvas_version_ != drawn_at) glfwPostEmptyEvent();
    return !glfwWindowShouldClose(window_.handle);
}

}  // namespace

int run_compose_app(const ComposeAppOptions& options)
{
    compose::Composition c;
    std::error_code ec;
    if (fs::exists(options.composition, ec)) {
        c = compose::load_composition(options.composition);
    } else {
        const fs::path dir = fs::absolute(options.composition).parent_path();
        if (!fs::is_directory(dir, ec)) throw IoError(options.composition.string() + ": no directory " + dir.string());
        c.width = options.canvas_width, c.height = options.canvas_height;
    }
    for (compose::FragmentSpec& f : c.fragments) f.source = fs::absolute(f.source).lexically_normal();
    std::vector<ComposeAction> script;
    if (!options.script.empty()) script = parse_compose_script(options.script);
    if (!options.screenshot.empty()) {
        script.push_back({Kind::screenshot, options.screenshot.string(), {}, false, 0, "--screenshot: "});
        script.push_back({Kind::quit, {}, {}, false, 0, ""});
    }
    if (options.bench && c.fragments.empty())
        throw InvalidArgument(options.composition.string() + ": --bench needs a composition with a fragment to re-make");
    ComposeEditor editor(options.composition, std::move(c));
    const compose::Composition& comp = editor.doc().composition;

    Glfw glfw;
    const int pane = 600;
    Window window(comp.width + kPaneGap + pane + kControlsWidth, std::max(comp.height, 600),
                  "celkit-viewer - composition " + options.composition.filename().string());
    gpu::Context context(window_context_options(window, options.validation));
    const gpu::DeviceInfo device{context.device_index(), context.caps().name, context.caps().type, true};
    const cli::BackendDecision decision = cli::decide_backend(options.backend, "compose", {device}, device.index);
    const ops::Exec exec = decision.backend == ops::Backend::gpu ? ops::Exec::gpu(context) : ops::Exec::cpu();
    std::printf("celkit-viewer: composing on %s\n", decision.summary().c_str());
    std::fflush(stdout);
    {
        ComposeApp app(options, std::move(editor), window, context, exec, std::move(script));
        while (app.step()) {
        }
    }
    return validation_status(context, options.validation);
}

}  // namespace celkit::viewer
