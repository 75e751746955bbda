// Image metrics against values computed by hand on tiny images, and `pivol diff`.
#include "apps/metrics.h"

#include <gtest/gtest.h>

#include "apps/object_metrics.h"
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

namespace {
// A 64x64 image: a smooth disk of radius 24 (luminance rising to the right) on black.
std::vector<float> disk_image() {
    std::vector<float> rgb(64 * 64 * 3, 0.0f);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            if ((x - 32) * (x - 32) + (y - 32) * (y - 32) < 24 * 24)
                for (int c = 0; c < 3; ++c) rgb[3 * (size_t(y) * 64 + x) + c] = float(1.0 + x / 64.0);
    return rgb;
}
}  // namespace

TEST(ObjectMetrics, CountsIsolatedPixelsAndBlocksOffTheReference) {
    const std::vector<float> reference = disk_image();
    const ObjectMetrics same = object_metrics(reference, reference, 64, 64);
    EXPECT_GT(same.object_pixels, 1700u);   // pi 24^2 = 1810
    EXPECT_EQ(same.speckle_fraction, 0.0);  // the disk's edge against black is no speckle
    EXPECT_GT(same.blocks, 10u);
    EXPECT_EQ(same.blocks_within_10_percent, 1.0);

    std::vector<float> speckled = reference;
    for (const int x : {20, 30, 40}) speckled[3 * (size_t(32) * 64 + x) + 1] = 0.0f;  // three black pixels
    speckled[3 * (size_t(32) * 64 + 25)] = 10.0f;                                     // a bright one
    const ObjectMetrics s = object_metrics(speckled, reference, 64, 64);
    EXPECT_NEAR(s.speckle_fraction, 4.0 / double(s.object_pixels), 1e-12);

    std::vector<float> brighter = reference;  // one block wholly inside the disk, 20 % too bright
    for (int y = 24; y < 32; ++y)
        for (int x = 24; x < 32; ++x)
            for (int c = 0; c < 3; ++c) brighter[3 * (size_t(y) * 64 + x) + c] *= 1.2f;
    const ObjectMetrics b = object_metrics(brighter, reference, 64, 64);
    EXPECT_NEAR(b.blocks_within_10_percent, 1.0 - 1.0 / double(b.blocks), 1e-12);
    EXPECT_THROW(object_metrics(reference, reference, 32, 64), std::invalid_argument);
}
