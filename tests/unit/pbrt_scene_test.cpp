// pbrt-v4 scenes: the tokenizer, the spectra's colours against the CIE's published
// chromaticities, the translation of cameras, transforms, lights and materials against what
// pbrt-v4's conventions give by hand, and a pbrt scene rendering the image of its JSON twin.
#include <gtest/gtest.h>
#include <zlib.h>

#include <fstream>

#include "core/base/error.h"
#include "core/image/image_io.h"
#include "core/media/grid_sources.h"
#include "core/scene/pbrt/pbrt_scene_reader.h"
#include "core/scene/pbrt/pbrt_spectra.h"
#include "core/scene/pbrt/pbrt_tokenizer.h"
#include "core/scene/scene_loader.h"
#include "tests/unit/cli_harness.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using Json = nlohmann::json;

namespace {

const char* k_header = R"(Film "rgb" "integer xresolution" 16 "integer yresolution" 12 "string filename" "out.exr"
PixelFilter "box"
Sampler "zsobol" "integer pixelsamples" 4
)";

// The translation of `text` (after the film, sampler and filter lines unless `bare`).
PbrtTranslation translate(const std::string& text, const std::string& name = "t.pbrt", bool bare = false) {
    const std::string path = test::temp_path(name);
    test::write_text(path, (bare ? "" : k_header) + text);
    return translate_pbrt_scene(path, "");
}

// The message of the InputError that `f` throws, or "".
template <typename F>
std::string message_of(F&& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

std::string error_of(const std::string& text, bool bare = false) {
    return message_of([&] { translate(text, "error.pbrt", bare); });
}

Vec3 vec(const Json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

double chromaticity_x(const Vec3& xyz) { return xyz.x / (xyz.x + xyz.y + xyz.z); }
double chromaticity_y(const Vec3& xyz) { return xyz.y / (xyz.x + xyz.y + xyz.z); }

}  // namespace

TEST(PbrtTokenizer, ReadsWordsStringsNumbersAndBracketsWithTheirPlaces) {
    PbrtTokenizer t("Shape \"sphere\" # a comment\n  \"float radius\" [ -2.5e1 ] \"a\\\"b\"", "f.pbrt");
    std::vector<PbrtToken> tokens;
    while (auto token = t.next()) tokens.push_back(*token);
    ASSERT_EQ(tokens.size(), 7u);
    EXPECT_EQ(tokens[0].kind, PbrtToken::Kind::word);
    EXPECT_EQ(tokens[1].text, "sphere");
    EXPECT_EQ(tokens[2].text, "float radius");
    EXPECT_EQ(tokens[2].where.line, 2);
    EXPECT_EQ(tokens[2].where.column, 3);
    EXPECT_EQ(tokens[3].kind, PbrtToken::Kind::open_bracket);
    EXPECT_EQ(tokens[4].kind, PbrtToken::Kind::number);
    EXPECT_EQ(tokens[4].text, "-2.5e1");
    EXPECT_EQ(tokens[6].text, "a\"b");
}

TEST(PbrtTokenizer, AStringWithoutItsEndNamesItsLineAndColumn) {
    PbrtTokenizer t("WorldBegin\n  Shape \"sphere", "f.pbrt");
    t.next();
    t.next();
    EXPECT_NE(message_of([&] { t.next(); }).find("f.pbrt: line 2, column 9: the string does not end"),
              std::string::npos);
}

TEST(PbrtSpectra, FlatCoefficientSpectraKeepTheirValueInEveryChannel) {
    const RGB rgb = coefficient_rgb({{300.0, 0.7}, {900.0, 0.7}});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgb[c], 0.7, 2e-3) << c;
}

TEST(PbrtSpectra, ChromaticitiesMatchTheCiesPublishedOnes) {
    // The equal-energy white is (1/3, 1/3); CIE illuminant A, Planck's law at 2856 K, is
    // (0.44757, 0.40745) (CIE 15:2004, table T.3); the fit of Wyman et al. is good to ~0.002.
    const Vec3 e = cie_xyz({{360.0, 1.0}, {830.0, 1.0}});
    EXPECT_NEAR(chromaticity_x(e), 1.0 / 3.0, 2e-3);
    EXPECT_NEAR(chromaticity_y(e), 1.0 / 3.0, 2e-3);
    const Vec3 a = cie_xyz(blackbody_spectrum(2856.0));
    EXPECT_NEAR(chromaticity_x(a), 0.44757, 3e-3);
    EXPECT_NEAR(chromaticity_y(a), 0.40745, 3e-3);
    // A narrow band at 600 nm lies on the spectrum locus at (0.6270, 0.3725) (CIE 1931 table;
    // the fit's relative error grows in the far tails, where it matters little).
    const Vec3 orange = cie_xyz({{599.0, 0.0}, {600.0, 1.0}, {601.0, 0.0}});
    EXPECT_NEAR(chromaticity_x(orange), 0.6270, 4e-3);
    EXPECT_NEAR(chromaticity_y(orange), 0.3725, 4e-3);
}

TEST(PbrtSpectra, LightsAreNormalisedToLuminanceOne) {
    for (const TabulatedSpectrum& s :
         {blackbody_spectrum(3000.0), blackbody_spectrum(9000.0), TabulatedSpectrum{{400.0, 1.0}, {700.0, 3.0}}}) {
        const RGB rgb = emission_rgb(s);
        // sRGB's luminance row (IEC 61966-2-1).
        EXPECT_NEAR(0.2126729 * rgb[0] + 0.7151522 * rgb[1] + 0.0721750 * rgb[2], 1.0, 1e-3);
    }
    EXPECT_GT(emission_rgb(blackbody_spectrum(2000.0))[0], emission_rgb(blackbody_spectrum(2000.0))[2] * 3.0);
}

TEST(PbrtScene, TheMirroredLookAtOfPbrtScenesIsPivolsCamera) {
    // pbrt's LookAt is left-handed: with Scale -1 1 1 before it the image has world +x on the
    // right, as pivol's camera; without it the image is mirrored.
    const PbrtTranslation mirrored =
        translate("Scale -1 1 1\nLookAt 0 0 50  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" 30\nWorldBegin\n");
    const Json& c = mirrored.scene["camera"];
    EXPECT_NEAR(glm::length(vec(c["eye"]) - Vec3(0, 0, 50)), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(vec(c["look_at"]) - Vec3(0, 0, 49)), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(vec(c["up"]) - Vec3(0, 1, 0)), 0.0, 1e-12);
    EXPECT_FALSE(c["mirror_x"].get<bool>());
    EXPECT_DOUBLE_EQ(c["fov_y"].get<double>(), 30.0);  // landscape: fov is vertical
    const PbrtTranslation plain = translate("LookAt 0 0 50  0 0 0  0 1 0\nCamera \"perspective\"\nWorldBegin\n");
    EXPECT_TRUE(plain.scene["camera"]["mirror_x"].get<bool>());
    EXPECT_DOUBLE_EQ(plain.scene["camera"]["fov_y"].get<double>(), 90.0);  // pbrt-v4's default
}

TEST(PbrtScene, APortraitFilmsFovSpansItsWidth) {
    const PbrtTranslation t = translate(
        "Film \"rgb\" \"integer xresolution\" 10 \"integer yresolution\" 20\nCamera \"perspective\" \"float fov\" "
        "60\nWorldBegin\n",
        "portrait.pbrt", true);
    const double expected = 2.0 * std::atan(std::tan(30.0 * k_pi / 180.0) * 2.0) * 180.0 / k_pi;
    EXPECT_NEAR(t.scene["camera"]["fov_y"].get<double>(), expected, 1e-9);
}

TEST(PbrtScene, TransformsPlaceShapesAndLightsAsPbrtComposesThem) {
    const PbrtTranslation t = translate(R"(Camera "perspective"
WorldBegin
MakeNamedMedium "m" "string type" "homogeneous" "rgb sigma_a" [0.1 0.2 0.3] "rgb sigma_s" [1 1 1] "float scale" 2
AttributeBegin
  Translate 1 2 3
  Rotate 90 0 0 1
  Scale 2 2 2
  MediumInterface "m" ""
  Material "interface"
  Shape "sphere" "float radius" 1.5
  Shape "trianglemesh" "point3 P" [1 0 0  0 1 0  0 0 1] "integer indices" [0 1 2]
  LightSource "distant" "point3 from" [1 0 0] "point3 to" [0 0 0]
AttributeEnd
LightSource "point" "point3 from" [0 5 0] "float power" 100
)");
    const Json& s = t.scene["shapes"];
    ASSERT_EQ(s.size(), 2u);
    EXPECT_NEAR(glm::length(vec(s[0]["center"]) - Vec3(1, 2, 3)), 0.0, 1e-12);
    EXPECT_NEAR(s[0]["radius"].get<double>(), 3.0, 1e-12);
    EXPECT_EQ(s[0]["interior"], "m");
    // Scale, then the rotation of +x to +y about z, then the translation.
    const Json& v = s[1]["vertices"];
    EXPECT_NEAR(glm::length(Vec3(v[0], v[1], v[2]) - Vec3(1, 4, 3)), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(Vec3(v[3], v[4], v[5]) - Vec3(-1, 2, 3)), 0.0, 1e-12);
    const Json& lights = t.scene["lights"];
    EXPECT_NEAR(glm::length(vec(lights[0]["to_light"]) - Vec3(0, 2, 0)), 0.0, 1e-12);
    // pbrt-v4's "power" of a point light is its flux: intensity = power / (4 pi).
    EXPECT_NEAR(lights[1]["intensity"][0].get<double>(), 100.0 / (4.0 * k_pi), 1e-12);
    EXPECT_NEAR(t.scene["media"][0]["sigma_a"][2].get<double>(), 0.6, 1e-12);
}

TEST(PbrtScene, TheFilmsIsoAndTheShutterScaleTheLights) {
    const PbrtTranslation t = translate(
        "Film \"rgb\" \"float iso\" 400\nCamera \"perspective\" \"float shutterclose\" 0.5\nWorldBegin\n"
        "LightSource \"infinite\" \"rgb L\" [1 2 3] \"float scale\" 2\n"
        "LightSource \"distant\" \"float illuminance\" 3\n",
        "iso.pbrt", true);
    const Json& lights = t.scene["lights"];
    EXPECT_NEAR(lights[0]["radiance"][1].get<double>(), 2.0 * 2.0 * 2.0, 1e-12);  // x 0.5 s x 400 / 100
    EXPECT_NEAR(lights[1]["irradiance"][0].get<double>(), 3.0 * 2.0, 1e-12);
}

TEST(PbrtScene, ASubsurfaceMaterialIsADielectricAroundItsMedium) {
    const PbrtTranslation t = translate(R"(Camera "perspective"
WorldBegin
Material "subsurface" "rgb sigma_a" [0.032 0.17 0.48] "rgb sigma_s" [3.7 4.4 5.05] "float eta" 1.4 "float g" 0.8
Shape "sphere"
MakeNamedMaterial "skin" "string type" "subsurface" "string name" "Skin1" "float scale" 10
NamedMaterial "skin"
Translate 5 0 0
Shape "sphere"
)");
    const Json& media = t.scene["media"];
    ASSERT_EQ(media.size(), 2u);
    EXPECT_EQ(media[0]["g"].get<double>(), 0.8);
    EXPECT_EQ(media[0]["sigma_s"][1].get<double>(), 4.4);
    EXPECT_EQ(t.scene["shapes"][0]["material"]["ior"].get<double>(), 1.4);
    // Jensen et al. 2001's skin1: sigma'_s 0.74 /mm (red), taken as sigma_s as pbrt-v4 does.
    EXPECT_NEAR(media[1]["sigma_s"][0].get<double>(), 7.4, 1e-9);
    EXPECT_FALSE(media[1].contains("g"));
    EXPECT_EQ(t.scene["shapes"][1]["material"]["ior"].get<double>(), 1.33);  // pbrt-v4's default eta
}

// pbrt-v4's roughness r is GGX alpha = sqrt(r) (remaproughness, its default) or r; pivol's
// roughness is sqrt(alpha).
TEST(PbrtScene, RoughDielectricsKeepTheirGgxAlpha) {
    const PbrtTranslation t = translate(R"(Camera "perspective"
WorldBegin
Material "dielectric" "float roughness" 0.0625
Shape "sphere"
Material "dielectric" "float roughness" 0.0625 "bool remaproughness" false
Translate 5 0 0
Shape "sphere"
Material "subsurface" "float roughness" 0.01 "rgb mfp" [1 1 1] "rgb reflectance" [0.5 0.5 0.5]
Translate 5 0 0
Shape "sphere"
)");
    EXPECT_NEAR(t.scene["shapes"][0]["material"]["roughness"].get<double>(), 0.5, 1e-12);   // alpha 0.25
    EXPECT_NEAR(t.scene["shapes"][1]["material"]["roughness"].get<double>(), 0.25, 1e-12);  // alpha 0.0625
    EXPECT_NEAR(t.scene["shapes"][2]["material"]["roughness"].get<double>(), std::sqrt(0.1), 1e-12);
}

TEST(PbrtScene, IncludesAreReadRelativeToTheIncludingFileGzippedOrNot) {
    const std::string dir = test::temp_path("include_dir");
    std::filesystem::create_directories(dir + "/parts");
    test::write_text(dir + "/parts/light.pbrt", "LightSource \"point\" \"rgb I\" [1 2 3]\nInclude \"more.pbrt.gz\"\n");
    const std::string more = "LightSource \"point\" \"rgb I\" [4 5 6]\n";
    gzFile gz = gzopen((dir + "/parts/more.pbrt.gz").c_str(), "wb");
    gzwrite(gz, more.data(), unsigned(more.size()));
    gzclose(gz);
    test::write_text(dir + "/main.pbrt", std::string(k_header) +
                                             "Camera \"perspective\"\nWorldBegin\nInclude "
                                             "\"parts/light.pbrt\"\n");
    const PbrtTranslation t = translate_pbrt_scene(dir + "/main.pbrt", "");
    ASSERT_EQ(t.scene["lights"].size(), 2u);
    EXPECT_EQ(t.scene["lights"][1]["intensity"][2].get<double>(), 6.0);
}

TEST(PbrtScene, MistakesNameTheFileLineAndDirective) {
    EXPECT_NE(error_of("WorldBegin\nShape \"sphere\" \"float radius\" [1 2]\n")
                  .find("error.pbrt: line 5, column 16: "
                        "Shape \"sphere\": \"float radius\" "
                        "expected 1 value, got 2"),
              std::string::npos);
    EXPECT_NE(error_of("WorldBegin\nShape \"sphere\" \"float radiu\" 1\n").find("parameter \"float radiu\" is not one"),
              std::string::npos);
    EXPECT_NE(error_of("WorldBegn\n").find("line 4, column 1: WorldBegn: unknown directive; did you mean WorldBegin"),
              std::string::npos);
    EXPECT_NE(error_of("WorldBegin\nAreaLightSource \"diffuse\"\n").find("not supported: pivol has no area lights"),
              std::string::npos);
    EXPECT_NE(error_of("WorldBegin\nScale 1 2 1\nShape \"sphere\"\n").find("an ellipsoid"), std::string::npos);
    EXPECT_NE(error_of("WorldBegin\nMaterial \"dielectric\" \"float uroughness\" 0.1 \"float vroughness\" 0.2\n")
                  .find("pivol's rough surfaces are isotropic"),
              std::string::npos);
    EXPECT_NE(error_of("WorldBegin\nMaterial \"conductor\"\n").find("pivol's materials are"), std::string::npos);
    EXPECT_NE(error_of("WorldBegin\nMakeNamedMedium \"m\" \"string type\" \"homogeneous\" \"string preset\" "
                       "\"Skin3\"\n")
                  .find("nearest: Skin1, Skin2"),
              std::string::npos);
    EXPECT_NE(error_of("Camera \"perspective\"\n").find("no WorldBegin"), std::string::npos);
    const std::string loop = test::temp_path("loop.pbrt");
    test::write_text(loop, "Include \"loop.pbrt\"\n");
    EXPECT_NE(message_of([&] {
                  translate_pbrt_scene(loop, "");
              }).find("line 1, column 1: Include \"loop.pbrt\" includes a file that is already being read"),
              std::string::npos);
}

TEST(PbrtScene, AMistakeFoundInTheTranslatedSceneNamesThePbrtDirective) {
    const std::string path = test::temp_path("bright.pbrt");
    test::write_text(path, std::string(k_header) +
                               "Camera \"perspective\"\nWorldBegin\nMaterial \"diffuse\" \"rgb reflectance\" [2 0 0]\n"
                               "Shape \"sphere\"\n");
    EXPECT_NE(message_of([&] { load_scene(path); })
                  .find("bright.pbrt: line 7, column 1: Shape \"sphere\" (pivol's /shapes/0/material/reflectance): "
                        "reflectance must lie in [0, 1]"),
              std::string::npos);
}

TEST(PbrtScene, AUniformGridsSamplesSitAtItsCellCentres) {
    // pbrt-v4's SampledGrid: sample i of n at p0 + (i + 0.5) / n (p1 - p0), trilinear between.
    const std::vector<float> values = {1, 2, 3, 4, 5, 6, 7, 8};
    const Bounds3 box{Vec3(-1.0), Vec3(3.0)};
    const auto grid = dense_density_in_box(
        glm::ivec3(2), box, Mat4(1.0), [&](int i, int j, int k) { return values[size_t((k * 2 + j) * 2 + i)]; },
        "test grid");
    EXPECT_NEAR(grid->lookup_world(Vec3(0, 0, 0)), 1.0, 1e-6);
    EXPECT_NEAR(grid->lookup_world(Vec3(2, 2, 2)), 8.0, 1e-6);
    EXPECT_NEAR(grid->lookup_world(Vec3(1, 0, 0)), 1.5, 1e-6);
    EXPECT_NEAR(grid->lookup_world(Vec3(-1, 0, 0)), 0.5, 1e-6);  // half way to the zeros outside
    EXPECT_EQ(grid->lookup_world(Vec3(-2.5, 0, 0)), 0.0);
}

// A pbrt scene written as pbrt-v4 users write them renders the image of its JSON twin.
TEST(PbrtScene, RendersTheImageOfTheSameSceneInPivolsFormat) {
    const std::string pbrt = test::temp_path("twin.pbrt");
    test::write_text(pbrt, R"(Film "rgb" "integer xresolution" 24 "integer yresolution" 18
PixelFilter "box"
Sampler "zsobol" "integer pixelsamples" 8
Integrator "volpath" "integer maxdepth" 1000
Scale -1 1 1
LookAt 0 1 6  0 0 0  0 1 0
Camera "perspective" "float fov" 35
WorldBegin
LightSource "distant" "point3 from" [1 2 1] "point3 to" [0 0 0] "rgb L" [1 0.9 0.8] "float scale" 3
MakeNamedMedium "haze" "string type" "homogeneous" "rgb sigma_a" [0.1 0.2 0.4] "rgb sigma_s" [2 2.5 3] "float g" 0.5
AttributeBegin
  Translate 0.7 0 0
  MediumInterface "haze" ""
  Material "interface"
  Shape "sphere" "float radius" 1
AttributeEnd
)");
    const std::string json = R"({"version": 1, "camera": {"eye": [0, 1, 6], "look_at": [0, 0, 0], "fov_y": 35},
      "film": {"width": 24, "height": 18, "spp": 8},
      "media": [{"name": "haze", "type": "homogeneous", "sigma_a": [0.1, 0.2, 0.4], "sigma_s": [2, 2.5, 3],
                 "phase": "henyey_greenstein", "g": 0.5}],
      "shapes": [{"type": "sphere", "center": [0.7, 0, 0], "radius": 1, "interior": "haze"}],
      "lights": [{"type": "directional", "to_light": [1, 2, 1], "irradiance": [3, 2.7, 2.4]}],
      "integrator": {"type": "volpath", "max_depth": 1000}})";
    auto from_pbrt = std::make_unique<RenderSession>(load_scene(pbrt));
    from_pbrt->prepare();
    const Film a = test::render_film(from_pbrt), b = test::render_film(test::prepare_scene(json));
    double largest = 0.0, total = 0.0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            for (int c = 0; c < 3; ++c) {
                largest = std::max(largest, std::abs(a.mean(x, y)[c] - b.mean(x, y)[c]));
                total += b.mean(x, y)[c];
            }
    EXPECT_GT(total, 1.0);  // the sphere is lit and seen
    // The same samples through the same scene: only rounding in the camera's frame differs.
    EXPECT_LT(largest, 1e-6);

    // Without the mirroring Scale, pbrt's left-handed camera shows the scene mirrored: the
    // sphere right of centre in the JSON's image is as far left of it.
    std::string text = test::read_text(pbrt);
    text.replace(text.find("Scale -1 1 1"), 12, "");
    const std::string unmirrored = test::temp_path("twin_unmirrored.pbrt");
    test::write_text(unmirrored, text);
    auto mirrored = std::make_unique<RenderSession>(load_scene(unmirrored));
    mirrored->prepare();
    const auto centroid_x = [](const Film& f) {
        double weighted = 0.0, sum = 0.0;
        for (int y = 0; y < f.height(); ++y)
            for (int x = 0; x < f.width(); ++x) {
                weighted += (x + 0.5) * f.mean(x, y)[1];
                sum += f.mean(x, y)[1];
            }
        return weighted / sum;
    };
    const double right = centroid_x(b), left = centroid_x(test::render_film(mirrored));
    EXPECT_GT(right, 0.5 * b.width() + 2.0);
    EXPECT_NEAR(left, b.width() - right, 0.3);  // noise of 8 samples; unmirrored it would be 7 pixels off
}

// Every shipped pbrt scene renders the image of the JSON scene of its name.
TEST(PbrtScene, ShippedPbrtScenesRenderAsTheirJsonTwins) {
    int twins = 0;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(PIVOL_SOURCE_DIR) + "/scenes")) {
        if (entry.path().extension() != ".pbrt") continue;
        const std::string pbrt = entry.path().string();
        std::string json = pbrt;
        json.replace(json.size() - 5, 5, ".json");
        const std::vector<std::string> small = {"film/width=24", "film/height=18", "film/spp=4"};
        auto a = std::make_unique<RenderSession>(load_scene(pbrt, small, "volpath"));
        auto b = std::make_unique<RenderSession>(load_scene(json, small, "volpath"));
        a->prepare();
        b->prepare();
        const Film fa = test::render_film(a), fb = test::render_film(b);
        for (int c = 0; c < 3; ++c) {
            const double ma = test::image_mean(fa, c).mean, mb = test::image_mean(fb, c).mean;
            EXPECT_GT(mb, 0.0) << json;
            EXPECT_NEAR(ma, mb, 1e-6 * mb) << pbrt << " channel " << c;
        }
        ++twins;
    }
    EXPECT_GE(twins, 2);  // milk_sphere, jade_knot
}

// pbrt-v4's image infinite light: an equal-area square in the light's space, turned into the
// world by the transform at the directive (here +z, the square's centre, to world +y).
TEST(PbrtScene, ImageInfiniteLightsAreEqualAreaMapsInTheLightsSpace) {
    const int n = 16;
    std::vector<float> texels(size_t(n) * n * 3, 0.0f);
    for (int y = n / 2 - 1; y <= n / 2; ++y)
        for (int x = n / 2 - 1; x <= n / 2; ++x)
            for (int c = 0; c < 3; ++c) texels[(size_t(y) * n + x) * 3 + c] = 4.0f;
    const std::string map = test::temp_path("zenith.exr");
    write_exr(map, n, n, {ImageLayer{"", &texels}}, {});
    const PbrtTranslation t = translate(
        "Camera \"perspective\"\nWorldBegin\nAttributeBegin\nRotate -90 1 0 0\nLightSource \"infinite\" \"string "
        "filename\" \"zenith.exr\" \"float scale\" 2\nAttributeEnd\n",
        "sky.pbrt");
    const Json& light = t.scene["lights"][0];
    EXPECT_EQ(light["projection"], "equal_area");
    EXPECT_EQ(light["scale"].get<double>(), 2.0);
    const Scene s = parse_scene(t.scene.dump(), test::temp_path("sky.pbrt"));
    EXPECT_EQ(s.environment->radiance(Vec3(0, 1, 0)), RGB(8.0));
    EXPECT_EQ(s.environment->radiance(Vec3(0, -1, 0)), RGB(0.0));
    EXPECT_EQ(s.environment->radiance(Vec3(0, 0, 1)), RGB(0.0));

    const std::vector<float> wide(size_t(2 * n) * n * 3, 1.0f);
    write_exr(test::temp_path("wide.exr"), 2 * n, n, {ImageLayer{"", &wide}}, {});
    const std::string pbrt = test::temp_path("wide_sky.pbrt");
    test::write_text(pbrt, std::string(k_header) +
                               "Camera \"perspective\"\nWorldBegin\nLightSource \"infinite\" \"string filename\" "
                               "\"wide.exr\"\n");
    EXPECT_NE(message_of([&] { load_scene(pbrt); }).find("is 32 x 16 texels; an equal-area (octahedral) map is square"),
              std::string::npos);
}

// --lenient: a feature pivol does not render is skipped (a directive) or ignored (a
// parameter), each with a warning naming its place; a mistake in the file is still an error.
TEST(PbrtScene, LenientReadingSkipsWhatPivolDoesNotRenderWithAWarningEach) {
    const std::string text = std::string(k_header) + R"(Camera "perspective" "float lensradius" 0.1
WorldBegin
AreaLightSource "diffuse" "rgb L" [1 1 1]
ObjectBegin "thing"
  Shape "sphere" "float radius" 100
ObjectEnd
MakeNamedMedium "m" "string type" "homogeneous" "float fancy" 3
Material "conductor"
MediumInterface "m" ""
Material "interface"
Shape "sphere" "float radius" 5
Shape "disk"
)";
    const std::string path = test::temp_path("lenient.pbrt");
    test::write_text(path, text);
    EXPECT_NE(message_of([&] { translate_pbrt_scene(path, ""); })
                  .find("line 4, column 22: Camera \"perspective\": \"float lensradius\" pivol's cameras are pinholes "
                        "(no depth of field) (--lenient ignores it)"),
              std::string::npos);
    const PbrtTranslation t = translate_pbrt_scene(path, "", true);
    ASSERT_EQ(t.scene["shapes"].size(), 1u);  // not the object's sphere, not the disk
    EXPECT_EQ(t.scene["shapes"][0]["radius"].get<double>(), 5.0);
    std::string warnings;
    for (const std::string& w : t.warnings) warnings += w + "\n";
    for (const char* expected : {"line 4, column 22: Camera \"perspective\": \"float lensradius\"",
                                 "line 6, column 1: AreaLightSource", "line 7, column 1: ObjectBegin",
                                 "line 10, column 49: MakeNamedMedium \"m\": parameter \"float fancy\" ignored",
                                 "line 11, column 1: Material \"conductor\"", "line 15, column 1: Shape \"disk\""})
        EXPECT_NE(warnings.find(expected), std::string::npos) << expected << " in\n" << warnings;
    test::write_text(path, text + "Shape \"sphere\" \"float radius\" [1 2]\n");
    EXPECT_NE(message_of([&] { translate_pbrt_scene(path, "", true); }).find("expected 1 value, got 2"),
              std::string::npos);
}

// A pbrt-v4 "imagemap" texture as a diffuse reflectance over a trianglemesh's "uv": each pixel
// shows its texel's reflectance, the image's top the texture's top (pbrt-v4 flips v as pivol).
TEST(PbrtScene, ImagemapTexturesColourDiffuseSurfacesByTheirUvs) {
    std::vector<float> rgb(16 * 16 * 3);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x)
            for (int c = 0; c < 3; ++c) rgb[(y * 16 + x) * 3 + c] = 0.1f + 0.2f * float((x >= 8) + 2 * (y >= 8));
    write_exr(test::temp_path("pbrt_quadrants.exr"), 16, 16, {ImageLayer{"", &rgb}}, {});
    const PbrtTranslation t = translate(R"(Film "rgb" "integer xresolution" 16 "integer yresolution" 16
Sampler "zsobol" "integer pixelsamples" 4
PixelFilter "box"
Integrator "volpath" "integer maxdepth" 1
Scale -1 1 1
LookAt 0 0 5  0 0 0  0 1 0
Camera "orthographic"
WorldBegin
LightSource "distant" "point3 from" [0 0 1] "point3 to" [0 0 0] "float scale" 3.141592653589793
Texture "quadrants" "spectrum" "imagemap" "string filename" "pbrt_quadrants.exr" "string wrap" "clamp"
Material "diffuse" "texture reflectance" "quadrants"
Shape "trianglemesh" "point3 P" [-1 -1 0  1 -1 0  1 1 0  -1 1 0] "integer indices" [0 1 2  0 2 3]
    "point2 uv" [0 0  1 0  1 1  0 1]
)",
                                        "textured.pbrt", true);
    auto session = std::make_unique<RenderSession>(parse_scene(t.scene.dump(), test::temp_path("textured.pbrt")));
    session->prepare();
    const Film f = test::render_film(session);
    EXPECT_NEAR(f.mean(2, 2).g, 0.1, 1e-5);
    EXPECT_NEAR(f.mean(13, 2).g, 0.3, 1e-5);
    EXPECT_NEAR(f.mean(2, 13).g, 0.5, 1e-5);
    EXPECT_NEAR(f.mean(13, 13).g, 0.7, 1e-5);
    // A subsurface material's reflectance texture: a textured medium (its texture JSON as the
    // diffuse one's) inside the dielectric.
    const PbrtTranslation skin = translate(R"(WorldBegin
Texture "quadrants" "spectrum" "imagemap" "string filename" "pbrt_quadrants.exr"
Material "subsurface" "texture reflectance" "quadrants" "rgb mfp" [0.5 0.25 0.125]
Shape "sphere"
)",
                                           "skin.pbrt");
    const Json& medium = skin.scene["media"][0];
    EXPECT_EQ(medium["reflectance"]["texture"].get<std::string>(), test::temp_path("pbrt_quadrants.exr"));
    EXPECT_EQ(medium["mfp"], Json::parse("[0.5, 0.25, 0.125]"));
    const Scene skin_scene = parse_scene(skin.scene.dump(), test::temp_path("skin.pbrt"));
    EXPECT_TRUE(skin_scene.media[0].textured());
    EXPECT_TRUE(skin_scene.shapes[0].dielectric());
    EXPECT_NE(error_of("Camera \"perspective\"\nWorldBegin\nTexture \"c\" \"spectrum\" \"checkerboard\"\n"
                       "Material \"diffuse\" \"texture reflectance\" \"c\"\n")
                  .find("pivol reads \"spectrum\" \"imagemap\" textures only"),
              std::string::npos);
}
