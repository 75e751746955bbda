// The feature buffers (--aovs): the first hit's albedo, normal and depth against the geometry
// they come from, exactly; the colour unchanged by them; half images that add up to the image;
// and parts, resumed renders and merges that carry them bit for bit.
#include <gtest/gtest.h>

#include "accel/first_hit_features.h"
#include "core/image/image_io.h"
#include "tests/unit/cli_harness.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;

namespace {

// A sphere of radius 10 at the origin (sigma_a 0.01, sigma_s 1), seen from z = 40.
const std::string k_sphere_scene = R"({"version":1, "camera":{"eye":[0,0,40],"look_at":[0,0,0],"fov_y":35},
  "film":{"width":12,"height":8,"spp":4,"aovs":true},
  "media":[{"name":"m","type":"homogeneous","sigma_a":0.01,"sigma_s":1,"phase":"henyey_greenstein","g":0.9}],
  "shapes":[{"type":"sphere","radius":10,"interior":"m"},
            {"type":"box","min":[-100,-100,-30],"max":[100,100,-20],"material":{"type":"diffuse","reflectance":[0.2,0.4,0.6]}}],
  "lights":[{"type":"directional","to_light":[-1,1,1],"irradiance":3.14}],
  "integrator":{"type":"volpath"}})";

}  // namespace

TEST(FeatureBuffers, FirstHitOfASphereMediumAndAnOpaqueBox) {
    const test::PreparedScene s = test::prepare_scene(k_sphere_scene);
    // Towards the sphere off its centre: the analytic entry point.
    const Vec3 origin(0, 0, 40), dir = glm::normalize(Vec3(0.1, 0.05, -1));
    Scratch scratch;
    const PixelFeatures f = first_hit_features(s->scene(), s->accel(), {origin, dir}, scratch);
    const double b = glm::dot(origin, dir), t = -b - std::sqrt(b * b - (glm::dot(origin, origin) - 100.0));
    EXPECT_NEAR(f.depth, t, 1e-9);
    const Vec3 normal = origin + t * dir;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(f.normal[i], normal[i] / 10.0, 1e-9);
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(f.albedo[c], 1.0 / 1.01);
    // Past the sphere, the box's top face: its reflectance, its outward normal +z.
    const Vec3 past = glm::normalize(Vec3(0.6, 0.0, -1));
    const PixelFeatures g = first_hit_features(s->scene(), s->accel(), {origin, past}, scratch);
    EXPECT_NEAR(g.depth, 60.0 / -past.z, 1e-6 * 70.0);  // boxes are Embree triangles, in float
    EXPECT_NEAR(g.normal.z, 1.0, 1e-12);
    EXPECT_EQ(g.albedo.r, 0.2);
    EXPECT_EQ(g.albedo.b, 0.6);
    // Away from everything: zeros.
    const PixelFeatures none = first_hit_features(s->scene(), s->accel(), {origin, Vec3(0, 0, 1)}, scratch);
    EXPECT_EQ(none.depth, 0.0);
    EXPECT_EQ(none.albedo.g, 0.0);
    EXPECT_EQ(glm::length(none.normal), 0.0);
}

TEST(FeatureBuffers, LeaveTheColourUnchangedAndSplitItIntoHalves) {
    const test::PreparedScene with = test::prepare_scene(k_sphere_scene);
    std::string plain_json = k_sphere_scene;
    plain_json.replace(plain_json.find(R"("aovs":true)"), 11, R"("aovs":false)");
    const test::PreparedScene without = test::prepare_scene(plain_json);
    const Film a = test::render_film(with), b = test::render_film(without);
    ASSERT_TRUE(a.has_features());
    ASSERT_FALSE(b.has_features());
    EXPECT_EQ(a.mean_rgb(), b.mean_rgb());
    const FeatureImages f = a.feature_images();
    const std::vector<float> mean = a.mean_rgb();
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const size_t i = size_t(y) * a.width() + x;
            EXPECT_EQ(a.features(x, y).even_count, 2u);  // samples 0 and 2 of 4
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(0.5 * (f.even[3 * i + c] + f.odd[3 * i + c]), mean[3 * i + c],
                            1e-6 * (1.0 + mean[3 * i + c]));
        }
    // The centre pixel lies wholly on the sphere: every sample's albedo is the medium's, so their
    // mean is exactly it.
    const size_t centre = size_t(a.height() / 2) * a.width() + a.width() / 2;
    EXPECT_EQ(f.albedo[3 * centre], float(1.0 / 1.01));
}

TEST(FeatureBuffers, PartsResumedAndMergedCarryThemBitForBit) {
    const std::string dir = test::temp_path("aovs_merge");
    std::filesystem::create_directories(dir);
    const std::string scene = dir + "/scene.json";
    test::write_text(scene, test::tiny_scene(dir + "/unused.exr", R"(, "integrator":{"type":"volpath"})"));
    auto render = [&](const std::string& name, const std::string& args) {
        const std::string out = dir + "/" + name + ".exr";
        const test::RunResult r = test::run_pivol("render " + scene + " --aovs --no-png -q -o " + out + " " + args);
        EXPECT_EQ(r.exit_code, 0) << r.output;
        return out;
    };
    const std::string whole = render("whole", "--spp 7");
    const std::string a = render("a", "--samples 0:3"), b = render("b", "--samples 3:7");
    const std::string merged = dir + "/merged.exr";
    ASSERT_EQ(test::run_pivol("merge " + b + " " + a + " -o " + merged).exit_code, 0);
    const std::vector<std::string> layers = {"albedo.", "even.", "odd.", "even.variance.", "odd.variance."};
    for (const std::string& layer : layers) EXPECT_EQ(read_exr(merged, layer).rgb, read_exr(whole, layer).rgb) << layer;
    const std::vector<std::string> normal_and_depth = {"normal.X", "normal.Y", "normal.Z", "Z"};
    EXPECT_EQ(read_exr_float_channels(merged, normal_and_depth), read_exr_float_channels(whole, normal_and_depth));
    // A part resumed to its end is the part rendered at once.
    const std::string partial = render("partial", "--samples 3:5");
    const std::string resumed = render("resumed", "--samples 3:7 --resume " + partial);
    for (const std::string& layer : layers) EXPECT_EQ(read_exr(resumed, layer).rgb, read_exr(b, layer).rgb) << layer;
    // Without --aovs the part cannot be resumed, nor merged with one rendered with them.
    const test::RunResult r =
        test::run_pivol("render " + scene + " --no-png -q -o " + dir + "/x.exr --samples 3:7 --resume " + b);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    const test::RunResult plain =
        test::run_pivol("render " + scene + " --no-png -q -o " + dir + "/plain.exr --samples 7:9");
    ASSERT_EQ(plain.exit_code, 0) << plain.output;
    EXPECT_EQ(test::run_pivol("merge " + merged + " " + dir + "/plain.exr -o " + dir + "/mixed.exr").exit_code, 2);
}
