// `import pivol`: scenes, renders, metrics and EXR files from Python (docs/python.md).
//
// A render runs on a thread of its own with the GIL released, while the calling thread waits
// in steps of a tenth of a second holding it: there it calls the progress callback after each
// pass and checks for signals, so that Ctrl-C stops the render (the stop request every loop
// polls, core/base/stop_request.h) and raises KeyboardInterrupt well within a second. Python
// code only ever runs on the calling thread. Images are the ones `pivol render` writes for the
// same scene, seed and samples, bit for bit: the same RenderSession renders them.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <tbb/global_control.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "apps/denoised_image.h"
#include "apps/film_state.h"
#include "apps/metrics.h"
#include "apps/object_metrics.h"
#include "apps/render_session.h"
#include "apps/sample_ranges.h"
#include "core/base/error.h"
#include "core/base/stop_request.h"
#include "core/image/image_io.h"
#include "core/scene/scene_loader.h"

namespace py = pybind11;
using namespace pivol;

namespace {

// A scene loaded and checked, with its integrator; prepared (BVH, grids, tables) on its first
// render.
struct PyScene {
    std::unique_ptr<RenderSession> session;
    bool prepared = false;
};

// A rendered (or read) image: its film when rendered, so that write_exr writes what the CLI
// writes; its header either way.
struct PyImage {
    int width = 0, height = 0;
    std::vector<float> rgb, variance;
    ImageMetadata metadata;
    std::shared_ptr<Film> film;  // null for an image read from a file
};

py::array_t<float> as_array(const std::vector<float>& rgb, int width, int height) {
    py::array_t<float> a({height, width, 3});
    std::copy(rgb.begin(), rgb.end(), a.mutable_data());
    return a;
}

py::dict as_dict(const ImageMetadata& metadata) {
    py::dict d;
    for (const auto& [key, value] : metadata) std::visit([&](const auto& v) { d[py::str(key)] = v; }, value);
    return d;
}

// Overrides as the CLI's -D takes them: "pointer=value" strings, or a dict of pointers to
// values, each written as JSON.
std::vector<std::string> override_list(const py::object& overrides) {
    std::vector<std::string> list;
    if (overrides.is_none()) return list;
    if (py::isinstance<py::dict>(overrides)) {
        const py::object dumps = py::module_::import("json").attr("dumps");
        for (const auto& [pointer, value] : overrides.cast<py::dict>())
            list.push_back(py::str(pointer).cast<std::string>() + "=" + dumps(value).cast<std::string>());
        return list;
    }
    if (py::isinstance<py::str>(overrides)) return {overrides.cast<std::string>()};
    for (const py::handle item : overrides) list.push_back(py::str(item).cast<std::string>());
    return list;
}

PyScene load(const py::object& source, const py::object& overrides, const std::string& integrator, bool lenient) {
    const std::vector<std::string> list = override_list(overrides);
    PyScene s;
    if (py::isinstance<py::dict>(source)) {
        const std::string text = py::module_::import("json").attr("dumps")(source).cast<std::string>();
        // A scene given as a dict resolves its files from the working folder.
        const std::string file = (std::filesystem::current_path() / "<dict>").string();
        s.session = std::make_unique<RenderSession>(parse_scene(text, file, list, integrator));
    } else {
        s.session =
            std::make_unique<RenderSession>(load_scene(py::str(source).cast<std::string>(), list, integrator, lenient));
    }
    return s;
}

// Runs `work` on a thread of its own while this thread, holding the GIL, calls `on_wake` every
// tenth of a second and checks for signals; a signal (KeyboardInterrupt) raises the stop
// request, waits for the work to stop and propagates. The work's own exception propagates too.
void run_interruptibly(const std::function<void()>& work, const std::function<void()>& on_wake) {
    std::mutex mutex;
    std::condition_variable done_signal;
    bool done = false;
    std::exception_ptr failure;
    stop_request_flag().store(false);
    std::thread worker([&] {
        try {
            work();
        } catch (...) {
            failure = std::current_exception();
        }
        std::lock_guard<std::mutex> lock(mutex);
        done = true;
        done_signal.notify_one();
    });
    std::optional<py::error_already_set> interrupted;
    for (;;) {
        bool finished;
        {
            py::gil_scoped_release release;
            std::unique_lock<std::mutex> lock(mutex);
            finished = done_signal.wait_for(lock, std::chrono::milliseconds(100), [&] { return done; });
        }
        if (finished) break;
        if (interrupted) continue;
        try {
            on_wake();
        } catch (py::error_already_set&) {
            interrupted.emplace(py::error_already_set());
            stop_request_flag().store(true);
            continue;
        }
        if (PyErr_CheckSignals() != 0) {
            interrupted.emplace(py::error_already_set());
            stop_request_flag().store(true);
        }
    }
    worker.join();
    stop_request_flag().store(false);
    if (interrupted) throw *interrupted;
    if (failure) std::rethrow_exception(failure);
}

struct RenderRequest {
    std::optional<int> spp;
    std::optional<double> time_budget;
    int threads = 0;
    std::optional<uint64_t> seed;
    std::optional<std::string> samples;
    py::object progress;
};

PyImage render(PyScene& s, const RenderRequest& request) {
    RenderSession& session = *s.session;
    const Scene& scene = session.scene();
    std::optional<SampleRange> range;
    if (request.samples) {
        const auto ranges = parse_sample_ranges(*request.samples);
        if (!ranges || ranges->size() != 1)
            throw py::value_error("samples: expected one range A:B with 0 <= A < B, not \"" + *request.samples + "\"");
        range = ranges->front();
    }
    RenderOptions ro;
    ro.time_budget = request.time_budget.value_or(0.0);
    ro.spp = range ? int(range->end) : request.spp ? *request.spp : ro.time_budget > 0.0 ? (1 << 24) : scene.film.spp;
    if (!(ro.spp >= 1 && ro.spp <= (1 << 24))) throw py::value_error("spp must lie in [1, 16777216]");
    if (ro.time_budget < 0.0) throw py::value_error("time_budget must be positive");
    ro.seed = request.seed.value_or(scene.seed);
    ro.noise_threshold = scene.film.noise_threshold;
    if (ro.noise_threshold > 0.0 && range)
        throw py::value_error(
            "samples: the scene's film.noise_threshold (adaptive sampling) decides from all of a "
            "pixel's samples; a part cannot use it");
    ro.progress = false;
    ro.stop = &stop_request_flag();
    auto film = std::make_shared<Film>(scene.film.width, scene.film.height, scene.film.aovs);
    if (range) film->start_at_sample(range->first);
    std::mutex progress_mutex;
    std::optional<RenderResult> latest;  // the last pass's, not yet handed to `progress`
    RenderResult result;
    const auto work = [&] {
        std::optional<tbb::global_control> limit;
        if (request.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, size_t(request.threads));
        if (!s.prepared) {
            session.prepare();
            s.prepared = true;
        }
        result = session.render(ro, *film, [&](const RenderResult& r) {
            std::lock_guard<std::mutex> lock(progress_mutex);
            latest = r;
        });
    };
    const auto report = [&] {
        std::optional<RenderResult> r;
        {
            std::lock_guard<std::mutex> lock(progress_mutex);
            r.swap(latest);
        }
        if (r && !request.progress.is_none())
            request.progress(
                py::dict(py::arg("spp") = r->spp, py::arg("passes") = r->passes, py::arg("seconds") = r->seconds));
    };
    run_interruptibly(work, report);
    report();
    if (result.interrupted) throw StopRequested();  // a stop no signal of this process asked for
    PyImage image;
    image.width = film->width();
    image.height = film->height();
    image.rgb = film->mean_rgb();
    image.variance = film->variance_rgb();
    image.metadata = session.image_metadata(result, ro.seed);
    if (range) {
        image.metadata["pivol:samples"] = sample_ranges_text({*range});
        image.metadata["samplesPerPixel"] = int(range->end - range->first);
    }
    image.film = film;
    return image;
}

PyImage read_image(const std::string& path) {
    const ImageRGB mean = read_exr(path);
    PyImage image;
    image.width = mean.width;
    image.height = mean.height;
    image.rgb = mean.rgb;
    image.metadata = mean.metadata;
    try {
        image.variance = read_exr(path, "variance.").rgb;
    } catch (const std::exception&) {
        image.variance.assign(image.rgb.size(), 0.0f);  // an image without variance layers
    }
    return image;
}

const PyImage& image_of(const py::object& o, std::optional<PyImage>& storage) {
    if (py::isinstance<PyImage>(o)) return o.cast<const PyImage&>();
    storage = read_image(py::str(o).cast<std::string>());
    return *storage;
}

py::dict diff(const py::object& image, const py::object& reference, double epsilon) {
    std::optional<PyImage> a_storage, b_storage;
    const PyImage& a = image_of(image, a_storage);
    const PyImage& b = image_of(reference, b_storage);
    if (a.width != b.width || a.height != b.height)
        throw py::value_error("the images differ in size: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                              " against " + std::to_string(b.width) + "x" + std::to_string(b.height));
    const ImageMetrics m = compare_images(a.rgb, b.rgb, epsilon);
    const ObjectMetrics object = object_metrics(a.rgb, b.rgb, a.width, a.height);
    py::dict d;
    d["mse"] = m.mse;
    d["rmse"] = m.rmse;
    d["rel_mse"] = m.rel_mse;
    d["mae"] = m.mae;
    d["epsilon"] = m.epsilon;
    d["mean_bias"] = py::make_tuple(m.mean_bias.r, m.mean_bias.g, m.mean_bias.b);
    d["object_pixels"] = object.object_pixels;
    d["speckle_fraction"] = object.speckle_fraction;
    d["interior_pixels"] = object.interior_pixels;
    d["interior_speckle_fraction"] = object.interior_speckle_fraction;
    d["object_blocks"] = object.blocks;
    d["blocks_within_10_percent"] = object.blocks_within_10_percent;
    return d;
}

// NFOR, as `pivol denoise`: of an image rendered from a scene with film/aovs, or of an EXR
// rendered with --aovs.
PyImage denoise_image(const py::object& source) {
    DenoiserInput input;
    ImageMetadata metadata;
    if (py::isinstance<PyImage>(source)) {
        const PyImage& image = source.cast<const PyImage&>();
        if (!image.film || !image.film->has_features())
            throw py::value_error(
                "the image has no feature buffers: render a scene with film/aovs true, or pass an EXR rendered "
                "with --aovs");
        input = denoiser_input(*image.film);
        metadata = image.metadata;
    } else {
        const std::string path = py::str(source).cast<std::string>();
        const ImageRGB image = read_exr(path);
        input = read_denoiser_input(path, image);
        metadata = image.metadata;
    }
    std::optional<DenoisedImage> denoised;
    {
        const py::gil_scoped_release release;
        denoised.emplace(denoise(input, std::move(metadata)));
    }
    const Planes& image = denoised->image;
    return {image.width,        image.height, image.values, std::vector<float>(image.values.size(), 0.0f),
            denoised->metadata, nullptr};
}

void write_image(const PyImage& image, const std::string& path) {
    if (image.film) {
        const bool part = image.metadata.count("pivol:samples") > 0;
        write_film_exr(path, *image.film, image.metadata, part);
        return;
    }
    write_exr(path, image.width, image.height, {{"", &image.rgb}, {"variance.", &image.variance}}, image.metadata);
}

}  // namespace

PYBIND11_MODULE(pivol, m) {
    m.doc() = "pivol: light transport in participating media (docs/python.md)";
    static py::exception<InputError> scene_error(m, "SceneError", PyExc_ValueError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const InputError& e) {
            scene_error(e.what());
        } catch (const StopRequested&) {
            PyErr_SetNone(PyExc_KeyboardInterrupt);
        }
    });

    py::class_<PyScene>(m, "Scene", "A scene loaded and checked, ready to render")
        .def(py::init(&load), py::arg("source"), py::arg("overrides") = py::none(), py::arg("integrator") = "",
             py::arg("lenient") = false,
             "Loads a scene file (a path) or a scene given as a dict; overrides as -D takes them: a dict of JSON "
             "pointers to values, or a list of 'pointer=value' strings; integrator replaces the scene's; a pbrt-v4 "
             "file (.pbrt) is translated first, lenient as --lenient")
        .def_property_readonly("width", [](const PyScene& s) { return s.session->scene().film.width; })
        .def_property_readonly("height", [](const PyScene& s) { return s.session->scene().film.height; })
        .def_property_readonly("integrator", [](const PyScene& s) { return s.session->integrator().name(); })
        .def_property_readonly("spp", [](const PyScene& s) { return s.session->scene().film.spp; });

    py::class_<PyImage>(m, "Image", "A rendered or read image: linear RGB, its variance, its header")
        .def_property_readonly("rgb", [](const PyImage& i) { return as_array(i.rgb, i.width, i.height); })
        .def_property_readonly("variance", [](const PyImage& i) { return as_array(i.variance, i.width, i.height); })
        .def_property_readonly("metadata", [](const PyImage& i) { return as_dict(i.metadata); })
        .def_readonly("width", &PyImage::width)
        .def_readonly("height", &PyImage::height);

    m.def(
        "render",
        [](PyScene& scene, std::optional<int> spp, std::optional<double> time_budget, int threads,
           std::optional<uint64_t> seed, std::optional<std::string> samples, py::object progress) {
            return render(scene, {spp, time_budget, threads, seed, samples, progress});
        },
        py::arg("scene"), py::kw_only(), py::arg("spp") = py::none(), py::arg("time_budget") = py::none(),
        py::arg("threads") = 0, py::arg("seed") = py::none(), py::arg("samples") = py::none(),
        py::arg("progress") = py::none(),
        "Renders the scene as `pivol render` does: spp (default the scene's), time_budget in seconds "
        "(progressive passes), threads (0: all cores), seed (default the scene's), samples 'A:B' (a part for "
        "pivol merge), progress(dict) called after each pass; adaptive where the scene's film.noise_threshold is "
        "set. Ctrl-C raises KeyboardInterrupt.");
    m.def("denoise", &denoise_image, py::arg("image"),
          "The image denoised by NFOR, as `pivol denoise`: an Image rendered with film/aovs true, or the path of an "
          "EXR rendered with --aovs; its header records the denoiser");
    m.def("read_exr", &read_image, py::arg("path"), "Reads an EXR's RGB, its variance layers and its header");
    m.def("write_exr", &write_image, py::arg("image"), py::arg("path"),
          "Writes the image as `pivol render` does, header included (and the film's state for a samples part)");
    m.def("diff", &diff, py::arg("image"), py::arg("reference"), py::arg("epsilon") = 0.01,
          "The metrics of `pivol diff --json` of an image (an Image or an EXR path) against a reference");
    m.def(
        "write_png",
        [](const py::array_t<float, py::array::c_style | py::array::forcecast>& rgb, const std::string& path,
           double exposure) {
            if (rgb.ndim() != 3 || rgb.shape(2) != 3) throw py::value_error("expected an H x W x 3 array");
            const std::vector<float> data(rgb.data(), rgb.data() + rgb.size());
            write_png(path, int(rgb.shape(1)), int(rgb.shape(0)), data, exposure);
        },
        py::arg("rgb"), py::arg("path"), py::arg("exposure") = 0.0,
        "An 8-bit sRGB preview of linear RGB (H x W x 3), scaled by 2^exposure");
    m.def("integrators", &integrator_names, "The registered integrators");
    m.attr("__version__") = PIVOL_VERSION;
}
