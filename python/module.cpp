// The `celkit` Python module (README, "Python"): the operators and the renderer on numpy arrays, on
// the CPU or the GPU path like the commands' --backend, with the GIL released while they compute.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>

#include "arrays.hpp"
#include "backend_policy.hpp"
#include "celkit/core/color_space.hpp"
#include "celkit/core/error.hpp"
#include "celkit/core/image_io.hpp"
#include "celkit/core/scene.hpp"
#include "celkit/gpu/check.hpp"
#include "celkit/ops/distance.hpp"
#include "celkit/ops/gaussian_blur.hpp"
#include "celkit/ops/laplace.hpp"
#include "celkit/ops/log_filter.hpp"
#include "celkit/render/frame.hpp"
#include "celkit/segment/segment.hpp"
#include "celkit/track/chain.hpp"

namespace py = pybind11;

namespace celkit::python {
namespace {

// One Vulkan context for the module's lifetime (its pipelines are built once), made on first use.
std::unique_ptr<gpu::Context>& shared_context()
{
    static std::unique_ptr<gpu::Context> context;
    return context;
}
std::mutex& context_mutex()
{
    static std::mutex m;
    return m;
}

void check_backend(const std::string& backend)
{
    if (backend != "auto" && backend != "cpu" && backend != "gpu")
        throw py::value_error("backend must be 'auto', 'cpu' or 'gpu', not '" + backend + "'");
}

// Runs `work(exec)` with the GIL released, on the backend `asked` resolves to for `operation`. The GPU
// path is serialised (one context, one queue).
template <class Work>
auto run(const std::string& asked, const char* operation, Work&& work)
{
    check_backend(asked);
    py::gil_scoped_release release;
    std::unique_lock lock(context_mutex());
    const cli::BackendUse use = cli::resolve_backend(asked, operation, shared_context());
    if (use.exec.backend == ops::Backend::cpu) lock.unlock();  // the CPU path shares nothing
    return work(use.exec);
}

py::list devices()
{
    py::list out;
    std::vector<gpu::DeviceInfo> list;
    std::uint32_t chosen = 0;
    try {
        list = gpu::enumerate_devices();
        chosen = gpu::choose_device_index(list, gpu::device_override_from_env());
    } catch (const gpu::VulkanUnavailable&) {
        return out;  // no Vulkan: no devices (the CPU path still runs)
    }
    for (const gpu::DeviceInfo& d : list) {
        py::dict e;
        e["index"] = d.index;
        e["name"] = d.name;
        e["type"] = gpu::device_type_name(d.type);
        e["compute"] = d.has_compute;
        e["chosen"] = d.index == chosen;
        out.append(e);
    }
    return out;
}

py::array_t<float> gaussian(const py::object& image, float sigma, const std::string& backend)
{
    const ImageF in = image_from(image, "image");
    return to_array(run(backend, "filter gaussian", [&](const ops::Exec& e) {
        return ops::gaussian_blur(in, {sigma}, e);
    }));
}

py::array_t<float> log_filter(const py::object& image, float sigma, int supersample, const std::string& backend)
{
    if (supersample != 1 && supersample != 4) throw py::value_error("supersample must be 1 or 4");
    const ImageF in = image_from(image, "image");
    ops::LogParams p;
    p.sigma = sigma;
    p.supersample = supersample;
    return to_array(run(backend, supersample == 4 ? "filter log4x" : "filter log",
                        [&](const ops::Exec& e) { return ops::log_filter(in, p, e); }));
}

py::array_t<float> distance(const py::object& mask, const std::string& method, bool signed_distance,
                            const std::string& backend)
{
    const ImageU8 features = mask_from(mask, "mask");
    ops::DistanceParams p;
    p.method = ops::parse_distance_method(method);
    p.signed_distance = signed_distance;
    p.nearest = false;
    return to_array(run(backend, "distance", [&](const ops::Exec& e) {
        return ops::distance_transform(features, p, e).distance;
    }));
}

py::array_t<float> diffuse(const py::object& rgba, const std::string& backend)
{
    const ImageF in = image_from(rgba, "rgba");
    const ops::LaplaceProblem problem = ops::membrane_problem(in);
    return to_array(run(backend, "diffuse", [&](const ops::Exec& e) {
        ops::LaplaceParams p;
        p.method = e.backend == ops::Backend::gpu ? ops::LaplaceMethod::multigrid : ops::LaplaceMethod::direct;
        return ops::solve_laplace(problem, p, e).solution;
    }));
}

py::dict render(const std::string& scene_path, int frame, const std::string& backend)
{
    if (!std::filesystem::exists(scene_path)) {
        PyErr_SetString(PyExc_FileNotFoundError, (scene_path + ": no such file").c_str());
        throw py::error_already_set();
    }
    const Scene scene = load_scene(scene_path);
    const int n = static_cast<int>(scene.frames.size());
    if (frame < 1 || frame > n)
        throw py::value_error(scene_path + ": frame " + std::to_string(frame) + " (the scene has frames 1-" +
                              std::to_string(n) + ")");
    render::FramePasses p = run(backend, "render", [&](const ops::Exec& exec) {
        const io::LoadedImage first = io::read_image(scene.frames.front());
        try {
            check_points_inside(scene, first.pixels.width(), first.pixels.height());
        } catch (const InvalidArgument& e) {
            throw InvalidArgument(scene_path + ": " + e.what());
        }
        render::SceneAssets assets = render::load_scene_assets(scene);
        render::FrameRenderer renderer(scene.labels, std::move(assets), exec);
        track::Chain chain(scene, {}, exec);
        const track::FrameState* state = nullptr;
        for (int k = 1; k <= frame; ++k) {
            const io::LoadedImage image =
                k == 1 ? first : io::read_image(scene.frames[static_cast<std::size_t>(k - 1)]);
            const ImageF grey = io::to_luminance(image.pixels);
            state = &chain.state(k, &grey);
            chain.release_before(k);
            if (k == frame)
                return renderer.render(k, render::lineart_of(image), state->labels, state->depth,
                                       render::RenderSettings::of(scene), nullptr, {}, &state->coords);
        }
        throw Error("render: unreachable");
    });
    ImageF color(p.color.width(), p.color.height(), 4, 1.0f);
    std::copy(p.color.data().begin(), p.color.data().end(), color.data().begin());
    py::dict out;
    out["color"] = to_array(linear_to_srgb(color));  // sRGB-encoded: the PNG's values before quantisation
    out["color_linear"] = to_array(color);
    out["labels"] = to_array(p.labels);
    out["depth"] = to_array(p.depth);
    out["normals"] = to_array(p.normals);
    out["uv"] = to_array(p.uv);
    out["base"] = to_array(p.base);
    out["shading"] = to_array(p.shading);
    out["ao"] = to_array(p.ao);
    return out;
}

py::dict segment_image(const py::object& image, float sigma, int supersample, const std::string& backend)
{
    if (supersample != 1 && supersample != 4) throw py::value_error("supersample must be 1 or 4");
    if (!(sigma >= 0.0f)) throw py::value_error("sigma must be >= 0 (0: fitted to the drawing)");
    const ImageF in = image_from(image, "image");
    segment::SegmentParams params;
    params.sigma = sigma;
    params.supersample = supersample;
    const segment::Segmentation s =
        run(backend, "segment", [&](const ops::Exec& e) { return segment::segment(in, params, e); });
    ImageU8 classes(s.labels.width(), s.labels.height(), 1, 0);
    for (std::size_t i = 0; i < classes.data().size(); ++i) {
        const std::int32_t l = s.labels.data()[i];
        classes.data()[i] = l > 0 && s.regions[static_cast<std::size_t>(l - 1)].region_class ==
                                         segment::RegionClass::foreground;
    }
    py::list regions;
    for (std::size_t i = 0; i < s.regions.size(); ++i) {
        const segment::Region& r = s.regions[i];
        py::dict e;
        e["id"] = i + 1;
        e["area"] = r.area;
        e["foreground"] = r.region_class == segment::RegionClass::foreground;
        e["cluster"] = r.cluster;
        e["color"] = py::make_tuple(r.colour[0], r.colour[1], r.colour[2]);
        regions.append(e);
    }
    py::dict out;
    out["labels"] = to_array(s.labels);
    out["classes"] = to_array(classes);
    out["regions"] = regions;
    out["sigma"] = s.sigma;
    return out;
}

}  // namespace
}  // namespace celkit::python

PYBIND11_MODULE(celkit, m)
{
    using namespace celkit::python;
    m.doc() = "celkit: texturing, shading and re-composition of hand-drawn cartoons (Vulkan compute).\n"
              "Images are numpy arrays, H x W or H x W x C (C 1-4), converted to float32.";
    m.attr("__version__") = CELKIT_VERSION_TEXT;
    // celkit's errors as Python's: a missing file FileNotFoundError, other I/O OSError, bad input
    // ValueError, no usable Vulkan device (backend="gpu") RuntimeError.
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const celkit::IoError& e) {
            const std::string what = e.what();
            PyErr_SetString(what.find(": no such file") != std::string::npos ? PyExc_FileNotFoundError : PyExc_OSError,
                            what.c_str());
        } catch (const celkit::InvalidArgument& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        } catch (const celkit::Error& e) {
            PyErr_SetString(PyExc_RuntimeError, e.what());
        }
    });
    m.def("devices", &devices, "The Vulkan devices: a list of dicts (index, name, type, compute, chosen).");
    m.def("gaussian", &gaussian, py::arg("image"), py::arg("sigma"), py::arg("backend") = "auto",
          "Gaussian blur, sigma in pixels, clamp-to-edge; float32 of the image's shape.");
    m.def("log_filter", &log_filter, py::arg("image"), py::arg("sigma"), py::arg("supersample") = 1,
          py::arg("backend") = "auto",
          "Scale-normalised Laplacian of Gaussian, -sigma^2 lap(G * I) (dark lines respond negatively); "
          "supersample 4 gives a 4x denser grid.");
    m.def("distance", &distance, py::arg("mask"), py::arg("method") = "exact", py::arg("signed") = false,
          py::arg("backend") = "auto",
          "Euclidean distance (pixels) of every pixel to the nearest feature of `mask` (bool, or integers where "
          "non-zero marks a feature); method exact, jfa (GPU) or chamfer (CPU).");
    m.def("diffuse", &diffuse, py::arg("rgba"), py::arg("backend") = "auto",
          "Harmonic fill of the pixels whose alpha is below 1 from the opaque ones (celkit diffuse): H x W x 3.");
    m.def("render", &render, py::arg("scene"), py::arg("frame") = 1, py::arg("backend") = "auto",
          "Renders frame `frame` of a scene file (the animation chain carries frame 1's painting to it): a dict "
          "of passes (color H x W x 4 in [0, 1], sRGB-encoded like the PNG; color_linear the same in scene-linear "
          "light; labels, depth, normals, uv, base (linear), shading, ao).");
    m.def("segment", &segment_image, py::arg("image"), py::arg("sigma") = 0.0f, py::arg("supersample") = 4,
          py::arg("backend") = "auto",
          "Unsupervised segmentation of a cartoon (celkit segment): labels (0 outline, regions 1..n), classes "
          "(1 foreground), regions (id, area, foreground, cluster, color) and the sigma used.");
}
