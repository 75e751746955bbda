// Image metrics against values computed by hand on tiny images, and `pivol diff`.
#include "apps/metrics.h"

#include <gtest/gtest.h>

#include "core/image/image_io.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;

TEST(Metrics, HandComputedValues) {
    // Two pixels. Differences: (1, 0, -1) and (0, 2, 0); reference values (0, 1, 1), (3, 0, 1).
    const std::vector<float> ref = {0, 1, 1, 3, 0, 1};
    const std::vector<float> img = {1, 1, 0, 3, 2, 1};
    const ImageMetrics m = compare_images(img, ref, 0.5);
    EXPECT_DOUBLE_EQ(m.mse, (1.0 + 0 + 1 + 0 + 4 + 0) / 6.0);
    EXPECT_DOUBLE_EQ(m.rmse, std::sqrt(1.0));
    EXPECT_DOUBLE_EQ(m.mae, (1.0 + 0 + 1 + 0 + 2 + 0) / 6.0);
    EXPECT_DOUBLE_EQ(m.rel_mse, (1 / 0.25 + 0 + 1 / 2.25 + 0 + 4 / 0.25 + 0) / 6.0);
    EXPECT_DOUBLE_EQ(m.mean_bias.r, 0.5);
    EXPECT_DOUBLE_EQ(m.mean_bias.g, 1.0);
    EXPECT_DOUBLE_EQ(m.mean_bias.b, -0.5);
    EXPECT_THROW(compare_images(img, {0, 1, 1}), std::invalid_argument);
}

TEST(Metrics, DiffCommandPrintsTheSameNumbers) {
    const std::vector<float> ref = {0, 1, 1, 3, 0, 1}, img = {1, 1, 0, 3, 2, 1};
    const std::string a = test::temp_path("diff_a.exr"), b = test::temp_path("diff_b.exr");
    write_exr(a, 2, 1, {{"", &img}}, {});
    write_exr(b, 2, 1, {{"", &ref}}, {});
    FILE* pipe = popen((std::string(PIVOL_BINARY) + " diff --json --epsilon 0.5 " + a + " " + b).c_str(), "r");
    char buf[512] = {0};
    const size_t n = fread(buf, 1, sizeof buf - 1, pipe);
    EXPECT_EQ(pclose(pipe), 0);
    const Json j = Json::parse(std::string(buf, n));
    EXPECT_NEAR(j["mse"].get<double>(), 1.0, 1e-9);
    EXPECT_NEAR(j["rel_mse"].get<double>(), (4 + 1 / 2.25 + 16) / 6.0, 1e-7);
    EXPECT_NEAR(j["mean_bias"][2].get<double>(), -0.5, 1e-9);
}
