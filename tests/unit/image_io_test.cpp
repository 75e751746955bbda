// Image files without OpenImageIO in the process: an EXR's layers, raw words and attributes
// round-trip bit for bit; PNG previews read back their bytes; damaged EXRs (truncated, or a
// header claiming a vast image) fail with the file's name before anything large is allocated;
// and the formats only OpenImageIO reads (a Radiance .hdr here) still load, through the module.
#include "core/image/image_io.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/scene/environment.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;

namespace {

constexpr int k_width = 5, k_height = 3;

std::vector<float> awkward_floats(float offset) {
    std::vector<float> v(k_width * k_height * 3);
    for (size_t i = 0; i < v.size(); ++i) v[i] = offset + float(i) / 7.0f;
    v[0] = -0.0f;
    v[1] = std::numeric_limits<float>::denorm_min();
    v[2] = std::numeric_limits<float>::infinity();
    v[3] = std::bit_cast<float>(0x7fc01234u);  // a NaN with a payload
    return v;
}

std::vector<uint32_t> awkward_words(uint32_t seed) {
    std::vector<uint32_t> w(k_width * k_height);
    for (size_t i = 0; i < w.size(); ++i) w[i] = seed * 2654435761u + uint32_t(i) * 40503u;
    w[0] = 0;
    w[1] = 0xffffffffu;
    w[2] = 0x7fc01234u;  // what a double's NaN half looks like
    return w;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

std::string bytes_of(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// A 4 x 2 Radiance RGBE file (flat scanlines): texel (x, y) is 2^x * (1, 0.5, 1.5) / 2^y.
std::string write_hdr_map() {
    std::string bytes = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 4\n";
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) bytes += {char(128), char(64), char(192), char(129 + x - y)};
    const std::string path = test::temp_path("map.hdr");
    write_bytes(path, bytes);
    return path;
}

}  // namespace

TEST(ImageIo, ExrRoundTripsLayersRawWordsAndAttributesBitForBit) {
    const std::vector<float> beauty = awkward_floats(0.5f), variance = awkward_floats(3.0f);
    const std::vector<RawChannel> raw{{"state.a", awkward_words(1)}, {"state.b", awkward_words(2)}};
    const ImageMetadata metadata{
        {"pivol:text", std::string("two\nlines, \xc3\xa9")}, {"pivol:seed", -7}, {"renderTimeSeconds", 1.25f}};
    const std::string path = test::temp_path("round_trip.exr");
    write_exr(path, k_width, k_height, {{"", &beauty}, {"variance.", &variance}}, metadata, raw);

    const ImageRGB image = read_exr(path);
    EXPECT_EQ(image.width, k_width);
    EXPECT_EQ(image.height, k_height);
    EXPECT_TRUE(same_bits(image.rgb, beauty));
    EXPECT_TRUE(same_bits(read_exr(path, "variance.").rgb, variance));
    EXPECT_EQ(image.stored_type, "float");
    EXPECT_EQ(image.metadata, metadata);  // nothing lost, nothing added

    const std::vector<RawChannel> words = read_exr_raw_channels(path, {"state.b", "state.a"});
    EXPECT_EQ(words[0].words, raw[1].words);
    EXPECT_EQ(words[1].words, raw[0].words);
    EXPECT_TRUE(has_exr_channel(path, "state.a"));
    EXPECT_FALSE(has_exr_channel(path, "state.c"));
    EXPECT_THROW(read_exr_raw_channels(path, {"R"}), std::runtime_error);  // a float channel

    const ImageTexels texels = read_image_texels(path);
    const std::vector<std::string> names{"R", "G", "B", "state.a", "state.b", "variance.B", "variance.G", "variance.R"};
    EXPECT_EQ(texels.channel_names, names);  // R, G, B first, as OpenImageIO ordered them
}

TEST(ImageIo, PngPreviewReadsBackItsBytes) {
    std::vector<float> display(k_width * k_height * 3);
    for (size_t i = 0; i < display.size(); ++i) display[i] = float(i * 17 % 256) / 255.0f;
    const std::string path = test::temp_path("bytes.png");
    write_display_png(path, k_width, k_height, display);
    const ImageRGB png = read_exr(path);
    EXPECT_EQ(png.width, k_width);
    EXPECT_EQ(png.stored_type, "uint8");
    EXPECT_FALSE(png.stored_as_float);
    EXPECT_EQ(png.rgb, display);
}

TEST(ImageIo, DamagedExrFailsNamingTheFile) {
    const std::vector<float> grey(64 * 64 * 3, 0.5f);
    const std::string path = test::temp_path("whole.exr");
    write_exr(path, 64, 64, {{"", &grey}}, {});
    const std::string bytes = bytes_of(path);

    const std::string truncated = test::temp_path("truncated.exr");
    write_bytes(truncated, bytes.substr(0, bytes.size() / 2));
    try {
        read_exr(truncated);
        ADD_FAILURE() << "a truncated EXR was read";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("cannot read \"" + truncated + "\""), std::string::npos) << e.what();
    }

    // The header's data window, patched to claim a million texels square (12 TB of floats):
    // refused from the header alone, before the pixels are allocated.
    const std::string key("dataWindow\0box2i\0", 17);
    const size_t at = bytes.find(key);
    ASSERT_NE(at, std::string::npos);
    std::string vast = bytes;
    const int32_t edge = 999999;
    std::memcpy(&vast[at + key.size() + 4 + 8], &edge, 4);
    std::memcpy(&vast[at + key.size() + 4 + 12], &edge, 4);
    const std::string huge = test::temp_path("huge.exr");
    write_bytes(huge, vast);
    try {
        read_image_texels(huge);
        ADD_FAILURE() << "a vast EXR was read";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("the image of 1000000 x 1000000 texels needs"), std::string::npos)
            << e.what();
    }
}

TEST(ImageIo, HdrEnvironmentMapLoadsThroughTheModule) {
    const EnvironmentMap map = load_environment_map(write_hdr_map(), 1.0, "scene.json", "/lights/0/file");
    ASSERT_EQ(map.width, 4);
    ASSERT_EQ(map.height, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) {
            const double scale = std::ldexp(1.0, x - y);
            const RGB& L = map.texels[size_t(y) * 4 + x];
            EXPECT_NEAR(L.r, scale, 0.01 * scale);
            EXPECT_NEAR(L.g, 0.5 * scale, 0.01 * scale);
            EXPECT_NEAR(L.b, 1.5 * scale, 0.01 * scale);
        }
}
