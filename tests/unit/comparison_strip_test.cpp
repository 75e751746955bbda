// The comparison strip's layout: no text overlaps another text or an image, at tiny image sizes
// (where labels are far wider than the images) as at ordinary ones, and the written PNG has
// the layout's size.
#include "apps/comparison_strip.h"

#include <gtest/gtest.h>

#include "core/image/image_io.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;

namespace {

const std::vector<std::string> k_labels{"direct, 32s", "pi-wkb, 32s", "volpath, 32s", "mc-raymarch, 32s"};

void expect_nothing_overlaps(const StripLayout& l, const std::string& size) {
    std::vector<std::pair<std::string, StripBox>> parts;
    for (const StripText& t : l.texts) parts.push_back({"text \"" + t.text + "\"", t.box});
    for (size_t i = 0; i < l.images.size(); ++i) parts.push_back({"image " + std::to_string(i), l.images[i]});
    parts.push_back({"colour bar", l.bar});
    for (size_t i = 0; i < parts.size(); ++i) {
        const StripBox& b = parts[i].second;
        EXPECT_TRUE(b.x0 >= 0 && b.y0 >= 0 && b.x1 <= l.width && b.y1 <= l.height) << size << ": " << parts[i].first;
        for (size_t j = i + 1; j < parts.size(); ++j)
            EXPECT_FALSE(b.overlaps(parts[j].second))
                << size << ": " << parts[i].first << " overlaps " << parts[j].first;
    }
}

}  // namespace

TEST(ComparisonStrip, NoLabelOverlapsAtAnySize) {
    for (const auto& [w, h] :
         {std::pair{1, 1}, std::pair{4, 3}, std::pair{12, 8}, std::pair{64, 48}, std::pair{512, 384}}) {
        const StripLayout l = layout_comparison_strip(w, h, k_labels, StripSettings{});
        EXPECT_EQ(l.images.size(), 2 * k_labels.size() + 1);
        EXPECT_EQ(l.texts.size(), k_labels.size() + 3);
        expect_nothing_overlaps(l, std::to_string(w) + "x" + std::to_string(h));
    }
}

TEST(ComparisonStrip, TinyImagesWriteAStripOfTheLayoutsSize) {
    const int w = 4, h = 3;
    const std::vector<float> reference(w * h * 3, 0.5f), image(w * h * 3, 0.25f);
    std::vector<StripPanel> panels;
    for (const std::string& label : k_labels) panels.push_back({label, &image});
    const std::string path = test::temp_path("tiny_strip.png");
    write_comparison_strip(path, w, h, reference, panels, StripSettings{});
    const StripLayout l = layout_comparison_strip(w, h, k_labels, StripSettings{});
    const ImageRGB png = read_exr(path);
    EXPECT_EQ(png.width, l.width);
    EXPECT_EQ(png.height, l.height);
}
