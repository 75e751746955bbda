// Every shipped scene (scenes/*.json, scenes/tests/*.json) renders at a tiny size with no
// NaN, infinite, negative or discarded samples, and shows some light; its denoised image keeps
// its mean.
#include <gtest/gtest.h>

#include "apps/denoised_image.h"
#include "apps/render_session.h"
#include "core/base/stats.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;

class ShippedScene : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedScene, RendersFiniteAndLit) {
    RenderSession session(GetParam(), {"/film/width=24", "/film/height=18", "/film/spp=2"}, "");
    session.prepare();
    Film film(session.scene().film.width, session.scene().film.height);
    RenderOptions o;
    o.spp = session.scene().film.spp;
    o.progress = false;
    reset_counters();
    session.render(o, film);
    EXPECT_EQ(total_counters().discarded_samples, 0u);
    double max_value = 0.0;
    for (float v : film.mean_rgb()) {
        ASSERT_TRUE(std::isfinite(v));
        ASSERT_GE(v, 0.0f);
        max_value = std::max(max_value, double(v));
    }
    EXPECT_GT(max_value, 1e-4) << "the image is black";
}

// The denoiser moves each channel's mean over the image by at most 0.5 % (of the image's
// brightest channel mean, so that a nearly black channel is not judged by its own tiny mean).
TEST_P(ShippedScene, DenoisingKeepsTheImagesMean) {
    RenderSession session(GetParam(), {"/film/width=64", "/film/height=48", "/film/spp=32", "/film/aovs=true"}, "");
    session.prepare();
    Film film(session.scene().film.width, session.scene().film.height, true);
    RenderOptions o;
    o.spp = session.scene().film.spp;
    o.progress = false;
    session.render(o, film);
    const Planes denoised = nfor_denoise(denoiser_input(film));
    const std::vector<float> noisy = film.mean_rgb();
    double before[3] = {}, after[3] = {};
    for (size_t i = 0; i < noisy.size(); ++i) {
        before[i % 3] += noisy[i];
        after[i % 3] += denoised.values[i];
    }
    const double scale = std::max({before[0], before[1], before[2]});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(after[c], before[c], 0.005 * scale) << "channel " << c;
}

INSTANTIATE_TEST_SUITE_P(All, ShippedScene, ::testing::ValuesIn(test::scene_files({"/scenes", "/scenes/tests"})),
                         test::test_name_of_file);
