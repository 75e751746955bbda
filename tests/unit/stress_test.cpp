// Stiff and extreme cases (scenes/stress/): every integrator renders each with finite,
// non-negative pixels and no discarded (NaN/Inf/negative) sample, and the scenes with a
// physical bound meet it: an empty grid shows the sky unchanged, an albedo-0 medium only
// absorbs (never brighter than the sky), an albedo-1 furnace stays at the sky's radiance
// (exactly on average for volpath, never above it for the approximations).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "accel/scene_transmittance.h"
#include "core/base/stats.h"
#include "core/scene/scene_loader.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

namespace {

Json read_scene_json(const std::string& path) {
    std::ifstream in(path);
    return Json::parse(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
}

// Every stress scene's sky is uniform; the bounds below are in its units.
RGB sky_radiance(const Json& scene) {
    for (const Json& light : scene["lights"])
        if (light["type"] == "environment")
            return RGB(light["radiance"][0], light["radiance"][1], light["radiance"][2]);
    return RGB(0.0);
}

void expect_physical_bound(const std::string& scene, const std::string& integrator, const Film& film, const RGB& sky) {
    const std::vector<float> rgb = film.mean_rgb();
    double mean = 0.0;
    for (size_t i = 0; i < rgb.size(); ++i) {
        const double s = sky[int(i % 3)];
        if (scene == "vdb_empty") {
            ASSERT_NEAR(rgb[i], s, 1e-6) << integrator;
        } else if (scene == "albedo_0") {
            ASSERT_LE(rgb[i], s + 1e-6) << integrator;
        } else if (scene == "furnace_albedo_1" && integrator != "volpath" && integrator != "diffusion") {
            // The environment's MIS estimate (environment_lighting.h) is not bounded by the sky
            // sample by sample, as phase sampling alone was (each half is at most L): the bound
            // holds up to the pixel's noise (zero for pi-wkb's closed-form sky).
            const int pixel = int(i / 3);
            const double sigma =
                std::sqrt(film.variance_of_mean(pixel % film.width(), pixel / film.width())[int(i % 3)]);
            ASSERT_LE(rgb[i], s * (1.0 + 1e-4) + 4.5 * sigma) << integrator;
        }
        mean += rgb[i] / s;
    }
    // 1024 samples of about 0.1 standard deviation each: 3 % of 0.5 is more than 4 sigma.
    if (scene == "furnace_albedo_1" && integrator == "volpath") {
        EXPECT_NEAR(mean / rgb.size(), 1.0, 0.03);
    }
    // Diffusion's probes are random too: its mean, not each pixel, stays within the sky's.
    if (scene == "furnace_albedo_1" && integrator == "diffusion") {
        EXPECT_LE(mean / rgb.size(), 1.03);
    }
}

}  // namespace

class StressScene : public ::testing::TestWithParam<std::string> {};

TEST_P(StressScene, EveryIntegratorStaysFiniteNonNegativeAndWithinPhysicalBounds) {
    const std::string name = std::filesystem::path(GetParam()).stem().string();
    for (const char* integrator : {"direct", "pi-wkb", "volpath", "mc-raymarch", "diffusion"}) {
        Json j = read_scene_json(GetParam());
        j["integrator"] = {{"type", integrator}};
        reset_counters();
        const Film f = render_film(prepare_scene(j.dump(), GetParam()));
        EXPECT_EQ(total_counters().discarded_samples, 0u) << integrator;
        EXPECT_EQ(total_counters().path_cap_hits, 0u) << integrator;
        EXPECT_EQ(total_counters().truncated_rays, 0u) << integrator;
        for (float v : f.mean_rgb()) {
            ASSERT_TRUE(std::isfinite(v)) << integrator;
            ASSERT_GE(v, 0.0f) << integrator;
        }
        expect_physical_bound(name, integrator, f, sky_radiance(j));
    }
}

// The grid with NaN, infinite and negative voxels that vdb_bad_voxels_clamped clamps is
// refused by default, with the count and the first offending voxel.
TEST(StressScene, BadVoxelsAreRejectedUnlessClamped) {
    const std::string path = std::string(PIVOL_SOURCE_DIR) + "/scenes/stress/vdb_bad_voxels_clamped.json";
    try {
        load_scene(path, {"/media/0/bad_voxels=\"reject\""});
        FAIL() << "bad voxels were accepted";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("has 3 NaN, infinite or negative voxels, the first at ("), std::string::npos) << what;
        EXPECT_NE(what.find("/media/0/file"), std::string::npos) << what;
    }
}

INSTANTIATE_TEST_SUITE_P(Stress, StressScene, ::testing::ValuesIn(test::scene_files({"/scenes/stress"})),
                         test::test_name_of_file);

// Embree works in float relative to the centre of the scene's shapes and spheres are
// intersected in double, so a scene 1e6 from the origin renders as it does at the origin:
// for the exact sphere and for a triangle mesh (a box).
TEST(StressScene, FarFromTheOriginRendersAsAtTheOrigin) {
    const Json far = read_scene_json(std::string(PIVOL_SOURCE_DIR) + "/scenes/stress/far_from_origin.json");
    for (const bool box : {false, true}) {
        auto translated = [&](double offset) {
            Json j = far;
            const Vec3 shift(offset - 1e6);
            auto move = [&](Json& p) {
                for (int a = 0; a < 3; ++a) p[a] = p[a].get<double>() + shift[a];
            };
            move(j["camera"]["eye"]);
            move(j["camera"]["look_at"]);
            if (box)
                j["shapes"][0] = {{"type", "box"},
                                  {"min", {offset - 1, offset - 1, offset - 1}},
                                  {"max", {offset + 1, offset + 1, offset + 1}},
                                  {"interior", "m"}};
            else
                move(j["shapes"][0]["center"]);
            j["integrator"] = {{"type", "direct"}};
            return render_film(prepare_scene(j.dump())).mean_rgb();
        };
        const std::vector<float> at_origin = translated(0.0), far_away = translated(1e6);
        double sum = 0.0, max_difference = 0.0;
        for (size_t i = 0; i < at_origin.size(); ++i) {
            sum += at_origin[i];
            max_difference = std::max(max_difference, double(std::abs(far_away[i] - at_origin[i])));
        }
        EXPECT_GT(sum, 0.0);
        EXPECT_LT(max_difference, 1e-4 * sum / at_origin.size()) << (box ? "box" : "sphere");
    }
}

// Along camera rays through every stress scene, the optical depth to a growing distance is
// finite, non-negative and non-decreasing, so exp(-tau) lies in [0, 1] and never grows; a
// ratio-tracking estimate lies in [0, 1] as well.
TEST_P(StressScene, TransmittanceIsInZeroOneAndMonotone) {
    const PreparedScene r = prepare_scene(read_scene_json(GetParam()).dump(), GetParam());
    const Camera camera(r->scene().camera, 4, 4);
    Scratch scratch;
    for (int p = 0; p < 16; ++p) {
        const Ray ray = camera.generate_ray((p % 4 + 0.5) / 4.0, (p / 4 + 0.5) / 4.0);
        const double far = 4.0 * glm::length(r->scene().camera.eye - r->scene().camera.look_at) + 1.0;
        RGB previous(0.0);
        for (int k = 0; k <= 64; ++k) {
            const double t = far * k / 64.0;
            const RGB tau = scene_optical_depth(r->scene(), r->accel(), ray, t, scratch);
            for (int c = 0; c < 3; ++c) {
                ASSERT_TRUE(std::isfinite(tau[c]) || tau[c] == k_infinity) << "pixel " << p << " t " << t;
                ASSERT_GE(tau[c], previous[c] * (1.0 - 1e-12)) << "pixel " << p << " t " << t;
            }
            previous = tau;
            SampleStream stream(7, uint64_t(p), uint64_t(k));
            const RGB T = scene_transmittance(r->scene(), r->accel(), ray, t, TransmittanceMethod::ratio_tracking,
                                              stream, scratch);
            ASSERT_GE(T.min(), 0.0);
            ASSERT_LE(T.max(), 1.0);
        }
    }
}
