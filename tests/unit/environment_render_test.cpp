// Environment maps in whole renders: the axis convention through the equirectangular camera, a
// constant map against the uniform sky for every integrator, rotating map and scene together,
// and known answers under a non-constant map (a Lambertian plane; pi-wkb's sky term).
#include <gtest/gtest.h>

#include "core/image/image_io.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

namespace {

// Writes a w x h RGB float EXR whose texel (x, y) is f(x, y); returns its path.
template <typename F>
std::string write_map(const std::string& name, int w, int h, const F& f) {
    std::vector<float> rgb(size_t(w) * h * 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const RGB L = f(x, y);
            for (int c = 0; c < 3; ++c) rgb[(size_t(y) * w + x) * 3 + c] = float(L[c]);
        }
    const std::string path = temp_path(name);
    write_exr(path, w, h, {ImageLayer{"", &rgb}}, {});
    return path;
}

// A sky that differs in every direction: a warm glow around one texel block, a gradient.
RGB varied_sky(int x, int y) {
    const double glow = (x >= 9 && x <= 11 && y >= 3 && y <= 4) ? 6.0 : 0.0;
    return RGB(0.2 + 0.02 * x + glow, 0.3 + 0.03 * y + 0.5 * glow, 0.5 - 0.02 * y);
}

// A homogeneous HG sphere seen from +z, lit by the sky and optionally a directional light.
Json sphere_scene(const Json& sky, const std::string& integrator, bool with_sun) {
    Json lights = Json::array({sky});
    if (with_sun) lights.push_back({{"type", "directional"}, {"to_light", {-1, 1, 1}}, {"irradiance", 2.0}});
    return {{"version", 1},
            {"camera", {{"eye", {0, 0, 4}}, {"look_at", {0, 0, 0}}, {"fov_y", 35}}},
            {"film", {{"width", 16}, {"height", 16}, {"spp", 32}, {"output", "e.exr"}}},
            {"media",
             {{{"name", "m"},
               {"type", "homogeneous"},
               {"sigma_a", {0.05, 0.1, 0.2}},
               {"sigma_s", 2.0},
               {"phase", "henyey_greenstein"},
               {"g", 0.6}}}},
            {"shapes", {{{"type", "sphere"}, {"center", {0.2, 0.1, 0}}, {"radius", 1.0}, {"interior", "m"}}}},
            {"lights", lights},
            {"integrator", {{"type", integrator}}}};
}

// |a - b| within `sigmas` of their combined standard error, per channel of the image mean.
void expect_same_mean(const Film& a, const Film& b, double sigmas, const std::string& what) {
    for (int c = 0; c < 3; ++c) {
        const Estimate ea = image_mean(a, c), eb = image_mean(b, c);
        EXPECT_NEAR(ea.mean, eb.mean, sigmas * std::hypot(ea.standard_error, eb.standard_error) + 1e-12)
            << what << ", channel " << c;
        EXPECT_GT(ea.mean, 0.0) << what;
    }
}

Json rotated(const Mat3& r, const Vec3& v) {
    const Vec3 w = r * v;
    return {w.x, w.y, w.z};
}

}  // namespace

TEST(EnvironmentRender, EquirectangularCameraSeesTheMapAsStored) {
    const int w = 24, h = 12;
    auto texel = [](int x, int y) { return RGB(1.0 + x, 0.5 + y, 0.25 * (x + y)); };
    const Json sky = {{"type", "environment"}, {"file", write_map("convention.exr", w, h, texel)}};
    const Json j = {{"version", 1},
                    {"camera", {{"type", "equirectangular"}, {"eye", {0, 0, 0}}, {"look_at", {0, 0, -1}}}},
                    {"film", {{"width", w}, {"height", h}, {"spp", 4}, {"output", "e.exr"}}},
                    {"lights", {sky}}};
    const Film film = render_film(prepare_scene(j.dump()));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) EXPECT_EQ(film.mean(x, y), texel(x, y)) << x << ", " << y;
}

TEST(EnvironmentRender, ConstantMapRendersLikeTheUniformSky) {
    const RGB L(0.375, 0.625, 1.25);  // exact in float, as the map stores them
    const Json uniform = {{"type", "environment"}, {"radiance", {L.r, L.g, L.b}}};
    const Json map = {{"type", "environment"},
                      {"file", write_map("constant.exr", 16, 8, [&](int, int) { return L * 0.5; })},
                      {"scale", 2.0}};
    // pi-wkb's sky term integrates P_MS in closed form for any constant sky, and its direct part
    // takes no environment samples: the same image, bit for bit. The others sample the map by
    // its own distribution instead of uniformly: the same mean within the noise.
    {
        const Film a = render_film(prepare_scene(sphere_scene(uniform, "pi-wkb", true).dump()));
        const Film b = render_film(prepare_scene(sphere_scene(map, "pi-wkb", true).dump()));
        EXPECT_TRUE(a == b);
    }
    for (const char* integrator : {"direct", "volpath", "mc-raymarch", "diffusion", "hybrid"}) {
        const Film a = render_film(prepare_scene(sphere_scene(uniform, integrator, true).dump()));
        const Film b = render_film(prepare_scene(sphere_scene(map, integrator, true).dump()));
        expect_same_mean(a, b, 4.5, integrator);
    }
}

TEST(EnvironmentRender, RotatingMapAndSceneTogetherLeavesTheImageUnchanged) {
    const std::string file = write_map("varied.exr", 16, 8, varied_sky);
    const Vec3 axis = glm::normalize(Vec3(0.4, -1.0, 0.7));
    const double degrees = 57.0;
    const Mat3 r(glm::rotate(Mat4(1.0), degrees * k_pi / 180.0, axis));
    for (const char* integrator : {"volpath", "pi-wkb", "direct"}) {
        Json j = sphere_scene({{"type", "environment"}, {"file", file}}, integrator, true);
        const Film plain = render_film(prepare_scene(j.dump()));
        j["lights"][0]["rotation"] = {axis.x, axis.y, axis.z, degrees};
        j["lights"][1]["to_light"] = rotated(r, glm::normalize(Vec3(-1, 1, 1)));
        j["camera"] = {{"eye", rotated(r, Vec3(0, 0, 4))}, {"look_at", {0, 0, 0}}, {"up", rotated(r, Vec3(0, 1, 0))}};
        j["camera"]["fov_y"] = 35;
        j["shapes"][0]["center"] = rotated(r, Vec3(0.2, 0.1, 0));
        const Film turned = render_film(prepare_scene(j.dump()));
        expect_same_mean(plain, turned, 4.5, integrator);
        int outliers = 0;  // pixels differing by more than 4.5 of their standard errors
        for (int y = 0; y < 16; ++y)
            for (int x = 0; x < 16; ++x) {
                const RGB d = plain.mean(x, y) - turned.mean(x, y);
                const RGB v = plain.variance_of_mean(x, y) + turned.variance_of_mean(x, y);
                for (int c = 0; c < 3; ++c) outliers += std::abs(d[c]) > 4.5 * std::sqrt(v[c]) + 1e-9;
            }
        EXPECT_LE(outliers, 4) << integrator;
    }
}

TEST(EnvironmentRender, LambertianPlaneReflectsTheCosineWeightedUpperHemisphere) {
    // Rows of 16 x 8 texels, each constant in theta and varying in phi by 1 + 0.5 cos(phi),
    // whose cosine terms cancel over a row. A plane of albedo rho facing +y reflects
    // L = rho sum_rows L_row (sin^2 theta_1 - sin^2 theta_0) over the upper rows (int cos dw / pi
    // over the row); the lower hemisphere, 20 times brighter, must not leak in.
    auto row_radiance = [](int y) { return y < 4 ? RGB(0.5 + 0.3 * y, 1.0, 2.0 - 0.4 * y) : RGB(20.0); };
    const std::string file = write_map("rows.exr", 16, 8, [&](int x, int y) {
        return row_radiance(y) * (1.0 + 0.5 * std::cos(2 * k_pi * (x + 0.5) / 16));
    });
    const RGB rho(0.8, 0.6, 0.4);
    RGB expected;
    for (int y = 0; y < 4; ++y)
        expected += row_radiance(y) * (std::pow(std::sin(k_pi * (y + 1) / 8), 2) - std::pow(std::sin(k_pi * y / 8), 2));
    expected *= rho;
    for (const char* integrator : {"direct", "volpath"}) {
        const Json j = {{"version", 1},
                        {"camera", {{"eye", {0, 3, 0}}, {"look_at", {0, 0, 0}}, {"up", {0, 0, -1}}, {"fov_y", 30}}},
                        {"film", {{"width", 8}, {"height", 8}, {"spp", 256}, {"output", "e.exr"}}},
                        {"shapes",
                         {{{"type", "box"},
                           {"min", {-10, -1, -10}},
                           {"max", {10, 0, 10}},
                           {"material", {{"type", "diffuse"}, {"reflectance", {rho.r, rho.g, rho.b}}}}}}},
                        {"lights", {{{"type", "environment"}, {"file", file}}}},
                        {"integrator", {{"type", integrator}}}};
        const Film film = render_film(prepare_scene(j.dump()));
        for (int c = 0; c < 3; ++c) {
            const Estimate e = image_mean(film, c);
            EXPECT_NEAR(e.mean, expected[c], 4.5 * e.standard_error + 1e-9) << integrator << ", channel " << c;
        }
    }
}

TEST(EnvironmentRender, PiWkbSkyTermOfAnIsotropicMediumIsTheMapsMean) {
    // Isotropic scattering makes P_MS = 1/(4 pi) at every depth, so eq. 20's integral of the map
    // is its mean: pi-wkb under the map must match pi-wkb under a uniform sky of that mean. The
    // sphere is optically thick and fills the view, so no background is seen through it.
    const std::string file = write_map("varied_iso.exr", 16, 8, varied_sky);
    const Environment env = [&] {
        const Scene s = parse_scene(Json{{"version", 1},
                                         {"camera", {{"eye", {0, 0, 4}}, {"look_at", {0, 0, 0}}}},
                                         {"film", {{"width", 1}, {"height", 1}}},
                                         {"lights", {{{"type", "environment"}, {"file", file}}}}}
                                        .dump(),
                                    "mean.json");
        return *s.environment;
    }();
    Json j = sphere_scene({{"type", "environment"}, {"file", file}}, "pi-wkb", false);
    j["media"][0] = {{"name", "m"}, {"type", "homogeneous"}, {"sigma_a", 0.5}, {"sigma_s", 20.0}};
    j["camera"]["fov_y"] = 10;
    j["shapes"][0]["center"] = {0, 0, 0};
    j["film"]["spp"] = 64;
    const Film mapped = render_film(prepare_scene(j.dump()));
    j["lights"][0] = {{"type", "environment"}, {"radiance", {env.mean().r, env.mean().g, env.mean().b}}};
    const Film uniform = render_film(prepare_scene(j.dump()));
    expect_same_mean(mapped, uniform, 4.5, "pi-wkb");
}
