// Every shipped scene (scenes/*.json, scenes/tests/*.json) renders at a tiny size with no
// NaN, infinite, negative or discarded samples, and shows some light.
#include <gtest/gtest.h>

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

INSTANTIATE_TEST_SUITE_P(All, ShippedScene, ::testing::ValuesIn(test::scene_files({"/scenes", "/scenes/tests"})),
                         test::test_name_of_file);
