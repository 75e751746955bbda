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
// A 64x64 image: a smooth disk of radius 24 (luminance rising to the right) on black, its
// outline's pixels as partly covered as a renderer's box filter leaves them (4x4 subpixels).
double disk_coverage(int x, int y) {
    int inside = 0;
    for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
            const double u = x + (sx + 0.5) / 4.0 - 32.0, v = y + (sy + 0.5) / 4.0 - 32.0;
            inside += u * u + v * v < 24.0 * 24.0;
        }
    return inside / 16.0;
}

std::vector<float> disk_image() {
    std::vector<float> rgb(64 * 64 * 3, 0.0f);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int c = 0; c < 3; ++c)
                rgb[3 * (size_t(y) * 64 + x) + c] = float(disk_coverage(x, y) * (1.0 + x / 64.0));
    return rgb;
}
}  // namespace

TEST(ObjectMetrics, CountsIsolatedPixelsAndBlocksOffTheReference) {
    const std::vector<float> reference = disk_image();
    const ObjectMetrics same = object_metrics(reference, reference, 64, 64);
    EXPECT_GT(same.object_pixels, 1700u);   // pi 24^2 = 1810
    EXPECT_EQ(same.speckle_fraction, 0.0);  // the disk's partly covered outline against black is no speckle
    EXPECT_GT(same.blocks, 10u);
    EXPECT_EQ(same.blocks_within_10_percent, 1.0);

    std::vector<float> outline = reference;  // an outline pixel a quarter covered, drawn as if wholly
    int x_quarter = 0, y_quarter = 0;
    while (disk_coverage(x_quarter, y_quarter) < 0.2 || disk_coverage(x_quarter, y_quarter) > 0.4)
        if (++x_quarter == 64) x_quarter = 0, ++y_quarter;
    for (int c = 0; c < 3; ++c) outline[3 * (size_t(y_quarter) * 64 + x_quarter) + c] = float(1.0 + x_quarter / 64.0);
    const ObjectMetrics o = object_metrics(outline, reference, 64, 64);
    EXPECT_NEAR(o.speckle_fraction, 1.0 / double(same.object_pixels), 1e-12);
    EXPECT_EQ(o.interior_speckle_fraction, 0.0) << "an outline pixel is not in the interior";

    std::vector<float> holed = reference;  // a reference's black noise pixel is object, not a hole in it
    for (int c = 0; c < 3; ++c) holed[3 * (size_t(40) * 64 + 30) + c] = 0.0f;
    EXPECT_EQ(object_metrics(holed, holed, 64, 64).object_pixels, same.object_pixels);

    std::vector<float> speckled = reference;
    for (const int x : {20, 30, 40}) speckled[3 * (size_t(32) * 64 + x) + 1] = 0.0f;  // three black pixels
    speckled[3 * (size_t(32) * 64 + 25)] = 10.0f;                                     // a bright one
    const ObjectMetrics s = object_metrics(speckled, reference, 64, 64);
    EXPECT_NEAR(s.speckle_fraction, 4.0 / double(s.object_pixels), 1e-12);
    EXPECT_NEAR(s.interior_speckle_fraction, 4.0 / double(s.interior_pixels), 1e-12);
    EXPECT_LT(s.interior_pixels, s.object_pixels);

    std::vector<float> brighter = reference;  // one block wholly inside the disk, 20 % too bright
    for (int y = 24; y < 32; ++y)
        for (int x = 24; x < 32; ++x)
            for (int c = 0; c < 3; ++c) brighter[3 * (size_t(y) * 64 + x) + c] *= 1.2f;
    const ObjectMetrics b = object_metrics(brighter, reference, 64, 64);
    EXPECT_NEAR(b.blocks_within_10_percent, 1.0 - 1.0 / double(b.blocks), 1e-12);
    EXPECT_THROW(object_metrics(reference, reference, 32, 64), std::invalid_argument);
}
