// Textured translucent media (core/media/medium.h): a reflectance texture inverted texel by texel
// (slab_reflectance.h's table against its exact inverse), every path taking the albedo of the
// point where it enters, the diffusion profiles blended between albedo levels
// (albedo_profiles.h), and the loader's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/base/error.h"
#include "core/image/exr_file.h"
#include "core/media/slab_reflectance.h"
#include "core/scene/scene_loader.h"
#include "integrators/diffusion/albedo_profiles.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;

namespace {

constexpr double k_dark = 0.2, k_light = 0.6;  // the two reflectances of the texture

// 8 x 1 texels of reflectance: the first two k_dark, the rest k_light. A sphere's u = phi / 2 pi,
// so u < 3/16 (left of the first blend between texel centres) is dark and u > 5/16 light.
std::string two_tone_texture() {
    std::vector<float> rgb(8 * 3);
    for (int x = 0; x < 8; ++x)
        for (int c = 0; c < 3; ++c) rgb[x * 3 + c] = float(x < 2 ? k_dark : k_light);
    const std::string path = test::temp_path("two_tone.exr");
    write_exr(path, 8, 1, {ImageLayer{"", &rgb}}, {});
    return path;
}

// A sphere of 8 mean free paths' radius seen from +y, where phi runs from 0 to pi across the
// image, under a light from the camera's side; its medium is `medium` (JSON). volpath runs
// without zero-variance guiding and without Russian roulette, so that its sampling does not
// depend on the albedo: two renders of different albedos take the same paths.
// `material`: the sphere's surface (JSON members, or none: index-matched).
std::string sphere_scene(const std::string& medium, const std::string& integrator, const std::string& material = "") {
    return R"({"version": 1,
      "camera": {"type": "orthographic", "eye": [0, 5, 0], "look_at": [0, 0, 0], "up": [0, 0, 1], "view_height": 2.2},
      "film": {"width": 24, "height": 24, "spp": 2},
      "media": [)" +
           medium + R"(],
      "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "interior": "m")" +
           material + R"(}],
      "lights": [{"type": "directional", "to_light": [0.2, 1, 0.3], "irradiance": 3}],
      "integrator": )" +
           integrator + "}";
}

std::string textured_medium(const std::string& texture) {
    return R"({"name": "m", "type": "homogeneous", "mfp": 0.125, "reflectance": {"texture": ")" + texture +
           R"(", "wrap": "clamp"}})";
}

// The untextured medium of the albedo that the texture's table gives for `reflectance` (as the
// EXR's float holds it).
std::string plain_medium(double reflectance) {
    const double albedo = DiffuseReflectanceInverse(0.0).albedo(double(float(reflectance)));
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", albedo);
    return R"({"name": "m", "type": "homogeneous", "sigma_t": 8, "albedo": )" + std::string(text) + "}";
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

}  // namespace

TEST(DiffuseReflectanceInverse, MatchesTheExactInverse) {
    for (const double g : {0.0, 0.8}) {
        const DiffuseReflectanceInverse inverse(g);
        for (const double R : {0.01, 0.05, 0.2, 0.5, 0.8, 0.95, 0.99})
            EXPECT_NEAR(inverse.albedo(R), albedo_for_diffuse_reflectance(R, g), 1e-4) << "g " << g << ", R " << R;
    }
    EXPECT_EQ(DiffuseReflectanceInverse(0.0).albedo(0.0), 0.0);
    EXPECT_THROW(DiffuseReflectanceInverse(0.0).albedo(1.0), std::invalid_argument);
}

// Where the texture is one tone, each pixel is the untextured medium's of that tone to rounding;
// between, it lies between them: every path took the albedo where it entered, through an
// index-matched surface or by refraction. The view-ray integrators (direct, mc-raymarch) sample
// independently of the albedo too.
TEST(TexturedMedium, EachPathTakesTheAlbedoWhereItEnters) {
    const std::string texture = two_tone_texture();
    for (const char* material : {"", R"(, "material": {"type": "dielectric", "ior": 1.33})"})
        for (const char* integrator :
             {R"({"type": "volpath", "zero_variance": "off", "rr_depth": 1000000})", R"({"type": "direct"})",
              R"({"type": "mc-raymarch", "depth": 1, "directions_per_step": 1})"}) {
            SCOPED_TRACE(std::string(integrator) + material);
            const Film textured =
                test::render_film(test::prepare_scene(sphere_scene(textured_medium(texture), integrator, material)));
            const Film dark =
                test::render_film(test::prepare_scene(sphere_scene(plain_medium(k_dark), integrator, material)));
            const Film light =
                test::render_film(test::prepare_scene(sphere_scene(plain_medium(k_light), integrator, material)));
            int as_dark = 0, as_light = 0, between = 0, outside = 0;
            for (int y = 0; y < textured.height(); ++y)
                for (int x = 0; x < textured.width(); ++x) {
                    const double t = textured.mean(x, y).g, d = dark.mean(x, y).g, l = light.mean(x, y).g;
                    if (d == l) continue;  // off the sphere, or unlit
                    if (same(t, d))
                        ++as_dark;
                    else if (same(t, l))
                        ++as_light;
                    else if (t > std::min(d, l) && t < std::max(d, l))
                        ++between;
                    else
                        ++outside;
                }
            EXPECT_EQ(outside, 0) << integrator;
            EXPECT_GT(as_dark, 60) << integrator;
            EXPECT_GT(as_light, 90) << integrator;
            EXPECT_GT(between, 90) << integrator;
        }
}

// The integrators whose sampling follows the albedo (diffusion's profiles, pi-wkb's marches,
// mc-diffusion's tail, which a textured medium turns off) render it, each tone near its
// untextured medium's. A textured medium gets the beam model with either diffusion_model, so
// the untextured ones are rendered with the beam model too.
TEST(TexturedMedium, DiffusionIntegratorsSeeEachTone) {
    const std::string texture = two_tone_texture();
    const std::pair<const char*, const char*> integrators[] = {
        {R"({"type": "diffusion"})", R"({"type": "diffusion", "diffusion_model": "beam"})"},
        {R"({"type": "hybrid"})", R"({"type": "hybrid", "diffusion_model": "beam"})"},
        {R"({"type": "mc-diffusion"})", R"({"type": "mc-diffusion"})"}};
    for (const auto& [integrator, untextured] : integrators) {
        const Film textured =
            test::render_film(test::prepare_scene(sphere_scene(textured_medium(texture), integrator)));
        const Film dark = test::render_film(test::prepare_scene(sphere_scene(plain_medium(k_dark), untextured)));
        const Film light = test::render_film(test::prepare_scene(sphere_scene(plain_medium(k_light), untextured)));
        // Columns well inside each tone (x > 0 is phi < 90 degrees: the dark side is on the image's
        // right or left depending on the camera's handedness, so take both ends' middle rows).
        auto band = [&](const Film& f, int x0, int x1) {
            double sum = 0.0;
            for (int y = 9; y < 15; ++y)
                for (int x = x0; x < x1; ++x) sum += f.mean(x, y).g;
            return sum;
        };
        const bool dark_on_left = band(dark, 3, 7) < band(light, 3, 7) && band(textured, 3, 7) < band(textured, 17, 21);
        const int dx0 = dark_on_left ? 3 : 17, lx0 = dark_on_left ? 17 : 3;
        EXPECT_NEAR(band(textured, dx0, dx0 + 4) / band(dark, dx0, dx0 + 4), 1.0, 0.1) << integrator;
        EXPECT_NEAR(band(textured, lx0, lx0 + 4) / band(light, lx0, lx0 + 4), 1.0, 0.1) << integrator;
    }
}

TEST(AlbedoProfiles, BlendsTheLevelsAroundAnAlbedo) {
    const std::string texture = two_tone_texture();
    const Scene scene = parse_scene(sphere_scene(textured_medium(texture), R"({"type": "diffusion"})"), "t.json");
    const Medium& medium = scene.media[0];
    const AlbedoProfiles profiles(medium, DiffusionBoundary{});
    EXPECT_EQ(profiles.levels(), AlbedoProfiles::k_textured_levels);
    // An albedo between the levels: the blend against the profile of that albedo itself.
    const double albedo = DiffuseReflectanceInverse(0.0).albedo(0.4);
    const DiffusionProfile exact(medium.unit_for(RGB(albedo)), medium.phase());
    const BlendedProfile blended = profiles.at(RGB(albedo));
    for (const double r : {0.02, 0.1, 0.3})
        EXPECT_NEAR(blended.exitance(r).g / exact.exitance(r).g, 1.0, 0.02) << "r " << r;
    // Its radius density integrates to 1.
    double mass = 0.0;
    const int n = 20000;
    const double r_max = blended.max_radius(1);
    for (int i = 0; i < n; ++i) mass += blended.pdf_radius(1, (i + 0.5) * r_max / n) * r_max / n;
    EXPECT_NEAR(mass, 1.0, 1e-3);
}

TEST(TexturedMedium, ErrorsNameTheFieldAndTheProblem) {
    const std::string texture = two_tone_texture();
    auto error_of = [](const std::string& json) {
        try {
            parse_scene(json, "t.json");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    const std::string volpath = R"({"type": "volpath"})";
    const std::string no_mfp =
        R"({"name": "m", "type": "homogeneous", "reflectance": {"texture": ")" + texture + R"("}})";
    EXPECT_NE(error_of(sphere_scene(no_mfp, volpath)).find("/media/0/reflectance: a reflectance texture needs \"mfp\""),
              std::string::npos);
    const std::string bright = R"({"name": "m", "type": "homogeneous", "mfp": 1, "reflectance": {"texture": ")" +
                               texture + R"(", "scale": 2}})";
    EXPECT_NE(error_of(sphere_scene(bright, volpath)).find("/media/0/reflectance/texture: the texture's reflectance"),
              std::string::npos);
    std::string boxed = sphere_scene(textured_medium(texture), volpath);
    boxed.replace(boxed.find(R"("type": "sphere", "center": [0, 0, 0], "radius": 1)"),
                  std::string(R"("type": "sphere", "center": [0, 0, 0], "radius": 1)").size(),
                  R"("type": "box", "min": [-1, -1, -1], "max": [1, 1, 1])");
    EXPECT_NE(error_of(boxed).find("/shapes/0/interior: medium \"m\" takes its albedo from a texture, which needs "
                                   "texture coordinates, and a box has none"),
              std::string::npos)
        << error_of(boxed);
}
