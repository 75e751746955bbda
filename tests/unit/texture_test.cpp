// Image textures (core/image/image_texture.h) and texture coordinates: bilinear lookups
// between texel centres, the wrap modes, sRGB decoding of 8-bit images, UVs read from OBJ, PLY
// and inline meshes, and a textured diffuse surface rendering each texel's reflectance.
#include <gtest/gtest.h>

#include <sstream>

#include "core/base/error.h"
#include "core/image/image_io.h"
#include "core/image/image_texture.h"
#include "core/scene/mesh.h"
#include "core/scene/scene_loader.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;

namespace {

// 2 x 2 texels: top row 0 and 1, bottom row 2 and 3 (grey).
ImageTexture four_texels(TextureWrap wrap) {
    return ImageTexture(2, 2, {RGB(0.0), RGB(1.0), RGB(2.0), RGB(3.0)}, wrap);
}

// A 16 x 16 EXR whose quadrants hold one reflectance each: top-left 0.1, top-right 0.3,
// bottom-left 0.5, bottom-right 0.7.
std::string quadrant_texture() {
    std::vector<float> rgb(16 * 16 * 3);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x)
            for (int c = 0; c < 3; ++c) rgb[(y * 16 + x) * 3 + c] = 0.1f + 0.2f * float((x >= 8) + 2 * (y >= 8));
    const std::string path = test::temp_path("quadrants.exr");
    write_exr(path, 16, 16, {ImageLayer{"", &rgb}}, {});
    return path;
}

}  // namespace

TEST(ImageTexture, LooksUpTexelCentresExactlyAndBlendsBetweenThem) {
    const ImageTexture t = four_texels(TextureWrap::clamp);
    // v = 0 is the bottom row: texel centres at u, v = 0.25 and 0.75.
    EXPECT_EQ(t.lookup({0.25, 0.75}), RGB(0.0));
    EXPECT_EQ(t.lookup({0.75, 0.75}), RGB(1.0));
    EXPECT_EQ(t.lookup({0.25, 0.25}), RGB(2.0));
    EXPECT_EQ(t.lookup({0.75, 0.25}), RGB(3.0));
    EXPECT_NEAR(t.lookup({0.5, 0.5}).r, 1.5, 1e-12);  // the mean of all four
    EXPECT_EQ(t.lookup({-3.0, 0.75}), RGB(0.0));      // clamped to the edge texel
}

TEST(ImageTexture, RepeatWrapsAroundEvenFarAway) {
    const ImageTexture t = four_texels(TextureWrap::repeat);
    EXPECT_NEAR(t.lookup({1.0, 0.75}).r, 0.5, 1e-12);  // between the last column and the first again
    EXPECT_NEAR(t.lookup({1e6 + 0.75, 0.25}).r, 3.0, 1e-9);
    EXPECT_NEAR(t.lookup({-0.25, -0.75}).r, 3.0, 1e-12);  // u 0.75 and v 0.25 again: bottom right
}

TEST(ImageTexture, EightBitImagesAreDecodedFromSrgb) {
    // 188 / 255 is the sRGB encoding of a linear 0.5 (to the 8 bits' step).
    const std::vector<float> display(4 * 4 * 3, 188.0f / 255.0f);
    const std::string png = test::temp_path("half.png");
    write_display_png(png, 4, 4, display);
    const auto t = load_image_texture(png, TextureWrap::repeat, 1.0, "s.json", "/p");
    EXPECT_NEAR(t->lookup({0.3, 0.6}).g, 0.5, 0.004);
    try {
        load_image_texture(test::temp_path("nothing.png"), TextureWrap::repeat, 1.0, "s.json", "/p");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("s.json: /p: texture \""), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
    }
}

TEST(TextureCoordinates, AreReadFromObjAndPlyPerTriangleCorner) {
    std::istringstream obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0.5 1\nf 1/1 2/2 3/3\n");
    const TriangleMesh a = read_obj(obj);
    ASSERT_TRUE(a.has_uvs());
    EXPECT_NEAR(glm::length(a.uv_at(0, 0.5, 0.5) - Vec2(0.75, 0.5)), 0.0, 1e-12);
    std::istringstream no_vt("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_FALSE(read_obj(no_vt).has_uvs());
    std::istringstream ply(
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "property float s\nproperty float t\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n");
    const TriangleMesh b = read_ply(ply);
    ASSERT_TRUE(b.has_uvs());
    EXPECT_NEAR(glm::length(b.uv_at(0, 0.25, 0.5) - Vec2(0.25, 0.5)), 0.0, 1e-12);
}

// A quad facing a light along its normal (E = pi): each pixel's radiance is the reflectance of
// the texel it sees, the top of the image the top of the texture.
TEST(TexturedSurface, RendersEachTexelsReflectance) {
    const std::string texture = quadrant_texture();
    const std::string scene = R"({"version": 1,
      "camera": {"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "view_height": 2},
      "film": {"width": 16, "height": 16, "spp": 4},
      "shapes": [{"type": "mesh", "vertices": [-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0],
                  "triangles": [0, 1, 2, 0, 2, 3], "uvs": [0, 0, 1, 0, 1, 1, 0, 1],
                  "material": {"type": "diffuse", "reflectance": {"texture": ")" +
                              texture + R"(", "wrap": "clamp"}}}],
      "lights": [{"type": "directional", "to_light": [0, 0, 1], "irradiance": 3.141592653589793}],
      "integrator": {"type": "direct"}})";
    for (const char* integrator : {"direct", "volpath"}) {
        auto session = std::make_unique<RenderSession>(parse_scene(scene, "textured.json", {}, integrator));
        session->prepare();
        const Film f = test::render_film(session);
        EXPECT_NEAR(f.mean(2, 2).g, 0.1, 1e-5) << integrator;
        EXPECT_NEAR(f.mean(13, 2).g, 0.3, 1e-5) << integrator;
        EXPECT_NEAR(f.mean(2, 13).g, 0.5, 1e-5) << integrator;
        EXPECT_NEAR(f.mean(13, 13).g, 0.7, 1e-5) << integrator;
    }
}

TEST(TexturedSurface, AShapeWithoutTextureCoordinatesIsAnError) {
    const std::string texture = quadrant_texture();
    const std::string scene = R"({"version": 1, "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
      "film": {"width": 4, "height": 4},
      "shapes": [{"type": "box", "min": [-1, -1, -1], "max": [1, 1, 1],
                  "material": {"type": "diffuse", "reflectance": {"texture": ")" +
                              texture + R"("}}}]})";
    try {
        parse_scene(scene, "box.json");
        FAIL() << "a textured box was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("box.json: /shapes/0/material: the texture needs texture coordinates, "
                                             "and a box has none"),
                  std::string::npos)
            << e.what();
    }
}
