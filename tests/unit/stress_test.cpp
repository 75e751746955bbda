// Stiff and extreme cases (scenes/stress/): every integrator renders each with finite,
// non-negative pixels and no discarded (NaN/Inf/negative) sample.
#include <gtest/gtest.h>

#include <fstream>

#include "core/stats.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

class StressScene : public ::testing::TestWithParam<std::string> {};

TEST_P(StressScene, EveryIntegratorStaysFiniteAndNonNegative) {
    for (const char* integrator : {"direct", "pi-wkb", "volpath", "mc-raymarch"}) {
        std::ifstream in(GetParam());
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        Json j = Json::parse(text);
        j["integrator"] = {{"type", integrator}};
        if (std::string(integrator) == "pi-wkb" && j["media"][0].value("phase", "") == "gaussian") {
            EXPECT_THROW(prepare_scene(j.dump()), InputError);  // documented: not supported yet
            continue;
        }
        reset_counters();
        const Film f = render_film(prepare_scene(j.dump()));
        EXPECT_EQ(total_counters().discarded_samples, 0u) << integrator;
        EXPECT_EQ(total_counters().path_cap_hits, 0u) << integrator;
        for (float v : f.mean_rgb()) {
            ASSERT_TRUE(std::isfinite(v)) << integrator;
            ASSERT_GE(v, 0.0f) << integrator;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Stress, StressScene, ::testing::ValuesIn(test::scene_files({"/scenes/stress"})),
                         test::test_name_of_file);
