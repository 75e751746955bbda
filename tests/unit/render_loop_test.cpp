// Progressive rendering: a time budget stops within one pass of it, and N samples rendered in
// passes give the same image, bit for bit, as N samples in one pass; an interrupted render
// saved to a partial EXR and resumed gives the same film as an uninterrupted one.
#include <gtest/gtest.h>

#include <atomic>

#include "apps/film_state.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

namespace {
const char* k_scene = R"({"version":1, "camera":{"eye":[0,0,4],"look_at":[0,0,0],"fov_y":35},
  "film":{"width":16,"height":12,"spp":7,"output":"u.exr"},
  "media":[{"name":"m","type":"homogeneous","albedo":0.8,"sigma_t":[1,2,3],"phase":"henyey_greenstein","g":0.5}],
  "shapes":[{"type":"sphere","radius":1,"interior":"m"}],
  "lights":[{"type":"directional","to_light":[1,1,1],"irradiance":3}],
  "integrator":{"type":"volpath"}})";

RenderResult render_with(const PreparedScene& r, const RenderOptions& o, Film& film) { return r->render(o, film); }
}  // namespace

TEST(RenderLoop, ProgressivePassesEqualOnePass) {
    const PreparedScene r = prepare_scene(k_scene);
    RenderOptions o;
    o.progress = false;
    o.spp = 7;
    Film once(16, 12), passes(16, 12);
    const RenderResult a = render_with(r, o, once);
    o.time_budget = 1e6;  // never runs out: passes of 1, 1, 2, 3 up to the cap of 7
    const RenderResult b = render_with(r, o, passes);
    EXPECT_EQ(a.passes, 1);
    EXPECT_EQ(b.passes, 4);
    EXPECT_EQ(b.spp, 7);
    EXPECT_TRUE(once == passes);
}

TEST(RenderLoop, TimeBudgetStopsWithinOnePass) {
    const PreparedScene r = prepare_scene(k_scene);
    RenderOptions o;
    o.progress = false;
    o.spp = 1 << 24;
    o.time_budget = 0.4;
    Film film(16, 12);
    const RenderResult res = render_with(r, o, film);
    EXPECT_GE(res.seconds, o.time_budget);
    EXPECT_LE(res.seconds - o.time_budget, res.last_pass_seconds + 0.05);
    EXPECT_GT(res.spp, 1);
    EXPECT_EQ(film.count(0, 0), uint32_t(res.spp));  // background pixels: every sample counted
}

TEST(RenderLoop, InterruptedAndResumedThroughAPartialExrEqualsUninterrupted) {
    const PreparedScene r = prepare_scene(k_scene);
    const Camera camera(r->scene().camera, 16, 12);
    RenderOptions o;
    o.progress = false;
    o.spp = 7;
    Film uninterrupted(16, 12);
    render_with(r, o, uninterrupted);
    for (const int stop_after : {1, 500, 1000}) {
        // The stop is raised from inside the render, mid-tile, after `stop_after` samples.
        std::atomic<bool> stop{false};
        std::atomic<int> samples{0};
        o.stop = &stop;
        Film first(16, 12);
        const RenderResult interrupted = render_image(
            camera,
            [&](const Ray& ray, SampleStream& s, Scratch& scratch) {
                if (++samples >= stop_after) stop = true;
                return r->integrator().radiance(ray, s, scratch);
            },
            o, first);
        ASSERT_TRUE(interrupted.interrupted);
        EXPECT_LT(first.min_taken(), 7u);
        const std::string partial = temp_path("resume_" + std::to_string(stop_after) + ".partial.exr");
        write_film_exr(partial, first, {{"pivol:partial", 1}}, true);
        StoredFilm stored = read_film_state(partial);
        EXPECT_TRUE(stored.film == first);  // the double sums survive the EXR bit for bit
        stop = false;
        const RenderResult resumed = render_with(r, o, stored.film);
        EXPECT_FALSE(resumed.interrupted);
        EXPECT_EQ(resumed.spp, 7);
        EXPECT_TRUE(stored.film == uninterrupted) << "stopped after " << stop_after;
    }
}

TEST(RenderLoop, AnImageWithoutStateCannotBeResumed) {
    Film film(4, 3);
    film.add_sample(1, 1, RGB(0.25));
    const std::string path = temp_path("no_state.exr");
    write_film_exr(path, film, {}, false);
    EXPECT_THROW(read_film_state(path), std::runtime_error);
}
