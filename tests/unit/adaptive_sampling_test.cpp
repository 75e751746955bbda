// Adaptive sampling (core/render/adaptive_sampling.h): blocks stop where every pixel's estimated
// relative error is below the threshold and nowhere else, the image is the same for any thread
// count, an interrupted render resumed (or one continued to a higher cap) equals one render bit for
// bit, and the command line refuses it where it cannot hold (parts, and the threshold's range).
#include "core/render/adaptive_sampling.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>

#include "core/image/image_io.h"
#include "core/scene/camera.h"
#include "tests/unit/cli_harness.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

namespace {

// A forward-scattering sphere on black, 32 x 24 pixels: its edge is noisier than its middle, and
// the background sees no light.
PreparedScene sphere_on_black() {
    return prepare_scene(R"({"version": 1,
      "camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov_y": 40},
      "film": {"width": 32, "height": 24, "spp": 1},
      "media": [{"name": "m", "type": "homogeneous", "sigma_a": [0.05, 0.1, 0.2], "sigma_s": [4, 5, 6],
                 "phase": "henyey_greenstein", "g": 0.7}],
      "shapes": [{"type": "sphere", "radius": 1, "interior": "m"}],
      "lights": [{"type": "directional", "to_light": [-1, 1, 1], "irradiance": 3}],
      "integrator": {"type": "volpath"}})");
}

RenderOptions adaptive_options(int cap, double threshold) {
    RenderOptions o;
    o.spp = cap;
    o.noise_threshold = threshold;
    o.progress = false;
    o.seed = 5;
    return o;
}

Film render_adaptive(const PreparedScene& s, const RenderOptions& o, Film film) {
    s->render(o, film);
    return film;
}

Film empty_film(const PreparedScene& s) { return Film(s->scene().film.width, s->scene().film.height); }

}  // namespace

TEST(AdaptiveSampling, TargetsFollowTheProgressiveSequence) {
    std::vector<uint32_t> targets;
    for (uint32_t t = 0; t < 300;) targets.push_back(t = next_sample_target(t, 300));
    EXPECT_EQ(targets, (std::vector<uint32_t>{1, 2, 4, 8, 16, 32, 64, 128, 192, 256, 300}));
}

TEST(AdaptiveSampling, RelativeErrorOfAPixel) {
    Film film(1, 2);
    for (double v : {1.0, 3.0, 1.0, 3.0}) film.add_sample(0, 0, RGB(v));
    // Mean 2 per channel; sample variance 4/3, of the mean 1/3: error sqrt(3 / 3) over 6.
    EXPECT_NEAR(pixel_relative_error(film, 0, 0), 1.0 / 6.0, 1e-12);
    film.add_sample(0, 1, RGB(0.0));
    film.add_sample(0, 1, RGB(0.0));
    EXPECT_EQ(pixel_relative_error(film, 0, 1), 0.0);  // no light, no error
}

// Where a block stopped before the cap every pixel of it was below the threshold when it stopped
// (its samples have not changed since); blocks still above it took every sample; the background
// stopped at the minimum.
TEST(AdaptiveSampling, BlocksStopWhereEveryPixelIsBelowTheThresholdAndNowhereElse) {
    const auto s = sphere_on_black();
    const double threshold = 0.08;
    const int cap = 512;
    const Film film = render_adaptive(s, adaptive_options(cap, threshold), empty_film(s));
    const TileGrid blocks(film.width(), film.height(), k_adaptive_block);
    int stopped_early = 0, background = 0, at_cap = 0;
    for (int b = 0; b < blocks.count(); ++b) {
        const uint32_t n = film.taken(blocks.x0(b), blocks.y0(b));
        double worst = 0.0, light = 0.0;
        for (int y = blocks.y0(b); y < blocks.y1(b); ++y)
            for (int x = blocks.x0(b); x < blocks.x1(b); ++x) {
                EXPECT_EQ(film.taken(x, y), n) << "a block's pixels stop together";
                worst = std::max(worst, pixel_relative_error(film, x, y));
                light += film.mean(x, y).r + film.mean(x, y).g + film.mean(x, y).b;
            }
        if (n == uint32_t(cap)) {
            ++at_cap;
        } else {
            EXPECT_LT(worst, threshold) << "block " << b << " stopped at " << n << " samples";
            EXPECT_GE(n, k_adaptive_min_spp);
            stopped_early += n > k_adaptive_min_spp;
            background += light == 0.0 && n == k_adaptive_min_spp;
        }
    }
    EXPECT_GT(background, 0);
    EXPECT_GT(stopped_early, 0) << "no block of the sphere stopped between the minimum and the cap";
    EXPECT_GT(at_cap, 0) << "every block stopped: the threshold tests nothing";
    std::printf("blocks: %d of the background at the minimum, %d stopped later, %d at the cap of %d\n", background,
                stopped_early, at_cap, blocks.count());
}

TEST(AdaptiveSampling, SameImageForAnyThreadCount) {
    const auto s = sphere_on_black();
    const RenderOptions o = adaptive_options(256, 0.1);
    Film one = empty_film(s), two = empty_film(s);
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = render_adaptive(s, o, empty_film(s));
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = render_adaptive(s, o, empty_film(s));
    }
    EXPECT_TRUE(one == two);
}

// Interrupted mid-pass (the stop raised after a number of camera samples) and continued from the
// film it left, or stopped at a lower cap and continued to the higher one: the same film, bit for
// bit, as one uninterrupted render. Several interruption points, so that some fall inside a pass.
TEST(AdaptiveSampling, InterruptedOrContinuedRendersEqualOneRender) {
    const auto s = sphere_on_black();
    const RenderOptions o = adaptive_options(256, 0.1);
    const Film whole = render_adaptive(s, o, empty_film(s));
    const Camera camera(s->scene().camera, whole.width(), whole.height());
    for (long stop_after : {3000L, 40000L, 90000L}) {
        std::atomic<bool> stop{false};
        std::atomic<long> samples{0};
        RenderOptions interrupted = o;
        interrupted.stop = &stop;
        const Integrator& integrator = s->integrator();
        Film film = empty_film(s);
        const RenderResult r = render_image(
            camera,
            [&](const Ray& ray, SampleStream& stream, Scratch& scratch) {
                if (++samples == stop_after) stop = true;
                return integrator.radiance(ray, stream, scratch);
            },
            interrupted, film);
        EXPECT_TRUE(r.interrupted) << stop_after;
        film = render_adaptive(s, o, std::move(film));
        EXPECT_TRUE(film == whole) << "interrupted after " << stop_after << " samples and resumed";
    }
    Film lower = render_adaptive(s, adaptive_options(48, 0.1), empty_film(s));
    EXPECT_TRUE(render_adaptive(s, o, std::move(lower)) == whole) << "continued from a cap of 48";
}

TEST(AdaptiveSampling, CommandLineRefusesPartsAndThresholdsOutOfRange) {
    const std::string dir = temp_path("adaptive");
    std::filesystem::create_directories(dir);
    const std::string scene = dir + "/scene.json";
    write_text(scene, tiny_scene(dir + "/out.exr", R"(, "integrator":{"type":"volpath"})"));
    RunResult r = run_pivol("render " + scene + " -q --noise-threshold 0.1 --samples 0:4");
    EXPECT_NE(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("--noise-threshold"), std::string::npos) << r.output;
    r = run_pivol("render " + scene + " -q -D film/noise_threshold=0.1 --samples 0:4");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("/film/noise_threshold"), std::string::npos) << r.output;
    r = run_pivol("render " + scene + " -q -D film/noise_threshold=-0.1");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("noise_threshold"), std::string::npos) << r.output;
    r = run_pivol("render " + scene + " --no-png --noise-threshold 0.5 --spp 64");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("adaptive"), std::string::npos) << r.output;
}

// From the command line: an adaptive render stopped by Ctrl-C and resumed gives the image of one
// uninterrupted run, bit for bit (the blocks' decisions retaken from the partial image's state).
TEST(AdaptiveSampling, InterruptedFromTheCommandLineAndResumedEqualsOneRun) {
    const std::string dir = temp_path("adaptive_resume");
    std::filesystem::create_directories(dir);
    const std::string scene = dir + "/scene.json", whole = dir + "/whole.exr", resumed = dir + "/resumed.exr";
    write_text(scene, tiny_scene(dir + "/unused.exr", R"(, "integrator":{"type":"volpath"})"));
    const std::string render =
        "render " + scene + " --no-png -D film/width=32 -D film/height=32 --spp 3072 --noise-threshold 0.01 -o ";
    RunResult r = run_pivol(render + whole + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = run_pivol_interrupted(render + resumed, 2);
    ASSERT_EQ(r.exit_code, 130) << "the render ended before the interruption: make it longer\n" << r.output;
    r = run_pivol(render + resumed + " -q --resume " + dir + "/resumed.partial.exr");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const ImageRGB a = read_exr(whole), b = read_exr(resumed);
    EXPECT_EQ(a.rgb, b.rgb);
    EXPECT_EQ(a.metadata.at("pivol:meanSamplesPerPixel"), b.metadata.at("pivol:meanSamplesPerPixel"));
}
