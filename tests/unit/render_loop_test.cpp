// Progressive rendering: a time budget stops within one pass of it, and N samples rendered in
// passes give the same image, bit for bit, as N samples in one pass.
#include <gtest/gtest.h>

#include "tests/unit/render_harness.h"

using namespace pivol;
using namespace pivol::test;

namespace {
const char* k_scene = R"({"version":1, "camera":{"eye":[0,0,4],"look_at":[0,0,0],"fov_y":35},
  "film":{"width":16,"height":12,"spp":7,"output":"u.exr"},
  "media":[{"name":"m","type":"homogeneous","albedo":0.8,"sigma_t":[1,2,3],"phase":"henyey_greenstein","g":0.5}],
  "shapes":[{"type":"sphere","radius":1,"interior":"m"}],
  "lights":[{"type":"directional","to_light":[1,1,1],"irradiance":3}],
  "integrator":{"type":"volpath"}})";

RenderResult render_with(const PreparedScene& r, const RenderOptions& o, Film& film) {
    return render_image(Camera(r.scene.camera, film.width(), film.height()),
                        [&](const Ray& ray, SampleStream& s) { return r.integrator->radiance(ray, s); }, o, film);
}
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
    EXPECT_EQ(film.count(0, 0), uint64_t(res.spp));  // background pixels: every sample counted
}
