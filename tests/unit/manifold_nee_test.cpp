// Manifold next-event estimation (integrators/path/manifold_nee.h) against known answers: the
// closed forms of a flat interface (the refracted image of a point light, Snell's law and
// the beam's cross-section for a directional light), the free-space inverse square law at
// ior 1, and, for a curved interface, the irradiance that forward-traced light rays deposit
// around the point (their density, counted); in whole renders, a nearly index-matched glass
// sphere lit through MNEE equals the same medium without glass lit by ordinary NEE.
#include "integrators/path/manifold_nee.h"

#include <gtest/gtest.h>

#include <functional>

#include "core/scene/dielectric.h"
#include "core/scene/lights/directional_light.h"
#include "core/scene/lights/point_light.h"
#include "tests/unit/render_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

namespace {

// The plane z = 0 seen from below (the dielectric fills z < 0).
const auto flat_interface = [](const Ray& r) -> std::optional<InterfaceHit> {
    if (!(r.dir.z > 0.0)) return std::nullopt;
    return InterfaceHit{-r.origin.z / r.dir.z, Vec3(0, 0, 1), 0.0};
};

// The unit sphere at the origin seen from inside.
const auto unit_sphere = [](const Ray& r) -> std::optional<InterfaceHit> {
    const double b = glm::dot(r.origin, r.dir), c = glm::dot(r.origin, r.origin) - 1.0;
    const double t = -b + std::sqrt(b * b - c);
    return InterfaceHit{t, glm::normalize(r.at(t)), 1.0};
};

PointLight point_light(const Vec3& p) { return PointLight(p, RGB(1.0)); }
DirectionalLight directional_light(const Vec3& to_light) {
    return DirectionalLight(glm::normalize(to_light), RGB(1.0));
}

// Sine of the refracted angle inside index n for light arriving at angle alpha outside.
double inner_sin(double alpha, double n) { return std::sin(alpha) / n; }

}  // namespace

TEST(ManifoldNee, FlatInterfacePointLightMatchesTheRefractedBeamsCrossSection) {
    // A point light at height h above the interface, x at depth z and horizontal distance X.
    // The ray leaving the light at angle alpha from the normal meets the interface at
    // h tan(alpha) and reaches depth z at X(alpha) = h tan(alpha) + z tan(theta), with
    // sin(theta) = sin(alpha) / n. The power I sin(alpha) dalpha dphi of the rays in dalpha,
    // dphi arrives over the cross-section (cos(theta) dX) (X dphi) at x, so
    //   E / I = (1 - F) sin(alpha) / (cos(theta) X dX/dalpha),
    //   dX/dalpha = h / cos^2(alpha) + z cos(alpha) / (n cos^3(theta)).
    for (const double n : {1.33, 1.5, 2.4})
        for (const double h : {0.5, 3.0})
            for (const double z : {0.1, 1.0})
                for (const double X : {0.05, 0.7, 2.5}) {
                    auto reach = [&](double alpha) {
                        const double s = inner_sin(alpha, n);
                        return h * std::tan(alpha) + z * s / std::sqrt(1 - s * s);
                    };
                    double lo = 0.0, hi = 0.5 * k_pi - 1e-12;  // X(alpha) increases: bisection
                    for (int i = 0; i < 200; ++i) (reach(0.5 * (lo + hi)) < X ? lo : hi) = 0.5 * (lo + hi);
                    const double alpha = 0.5 * (lo + hi), s = inner_sin(alpha, n), cos_t = std::sqrt(1 - s * s);
                    const double dX = h / std::pow(std::cos(alpha), 2) + z * std::cos(alpha) / (n * std::pow(cos_t, 3));
                    const double F = fresnel_dielectric(std::cos(alpha), n);
                    const double expected = (1 - F) * std::sin(alpha) / (cos_t * X * dX);

                    const Vec3 x(X, 0, -z);
                    const PointLight light = point_light(Vec3(0, 0, h));
                    const auto p = solve_refracted_path(x, glm::normalize(Vec3(0, 0, h) - x), light, n, flat_interface);
                    ASSERT_TRUE(p) << n << " " << h << " " << z << " " << X;
                    EXPECT_NEAR(p->irradiance_factor / expected, 1.0, 1e-7) << n << " " << h << " " << z << " " << X;
                    EXPECT_NEAR(p->dir.x, -s, 1e-9);  // towards the light, tilted back by Snell's law
                    EXPECT_NEAR(p->out_distance, h / std::cos(alpha), 1e-7 * h);
                }
}

TEST(ManifoldNee, FlatInterfaceNormalIncidenceSeesTheApparentSourceAtDepthNH) {
    // Right below the light, the paraxial rays seem to come from n h above the interface
    // (the apparent depth), and the irradiance is n^2 I / (z + n h)^2 times 1 - F(0).
    const double n = 1.5, h = 2.0, z = 0.3, F = std::pow((n - 1) / (n + 1), 2);
    const auto p = solve_refracted_path(Vec3(0, 0, -z), Vec3(0, 0, 1), point_light(Vec3(0, 0, h)), n, flat_interface);
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->irradiance_factor, (1 - F) * n * n / std::pow(z + n * h, 2), 1e-12);
}

TEST(ManifoldNee, FlatInterfaceDirectionalLightIsTheBeamsCompression) {
    // A plane wave: irradiance E cos(alpha) on the interface, 1 - F of it transmitted and
    // spread over a cross-section cos(theta) per unit area: E_x / E = (1 - F) cos(alpha) / cos(theta).
    for (const double n : {1.33, 1.5})
        for (const double alpha : {0.0, 0.3, 1.0, 1.5}) {
            const DirectionalLight light = directional_light(Vec3(std::sin(alpha), 0, std::cos(alpha)));
            const Vec3 x(0.2, -0.4, -0.7);
            const auto p = solve_refracted_path(x, light.arrival(x).to_light, light, n, flat_interface);
            ASSERT_TRUE(p) << n << " " << alpha;
            const double s = inner_sin(alpha, n), cos_t = std::sqrt(1 - s * s);
            const double F = fresnel_dielectric(std::cos(alpha), n);
            EXPECT_NEAR(p->irradiance_factor, (1 - F) * std::cos(alpha) / cos_t, 1e-9) << n << " " << alpha;
            EXPECT_NEAR(p->dir.x, s, 1e-9);
        }
}

TEST(ManifoldNee, IorOneIsFreeSpace) {
    // No refraction and no Fresnel loss: the inverse square law, in every direction (from a
    // seed off the straight line, so that Newton has work to do).
    const Vec3 x(0.3, -0.2, 0.5), light_at(2.0, 1.0, -3.0);
    const Vec3 seed = glm::normalize(light_at - x + Vec3(0.5, 0.5, 0.0));
    const auto p = solve_refracted_path(x, seed, point_light(light_at), 1.0, unit_sphere);
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->irradiance_factor * glm::dot(light_at - x, light_at - x), 1.0, 1e-9);
    EXPECT_NEAR(glm::length(p->dir - glm::normalize(light_at - x)), 0.0, 1e-9);
    const auto d =
        solve_refracted_path(x, glm::normalize(Vec3(1, 2, 1.5)), directional_light(Vec3(1, 2, 3)), 1.0, unit_sphere);
    ASSERT_TRUE(d);
    EXPECT_NEAR(d->irradiance_factor, 1.0, 1e-9);
}

namespace {

// Irradiance at x (perpendicular to the arriving rays) from forward-traced rays: each ray,
// refracted into the unit sphere with its Fresnel transmittance, deposits its power in the
// disk of radius `radius` around x perpendicular to it if it passes that close. `rays`
// yields the rays leaving the light (origin, direction, power).
template <typename Rays>
double counted_irradiance(const Vec3& x, double n, double radius, Rays&& rays) {
    double flux = 0.0;
    rays([&](const Vec3& o, const Vec3& d, double power) {
        const double b = glm::dot(o, d), c = glm::dot(o, o) - 1.0;
        if (b * b - c <= 0.0) return;
        const Vec3 y = o + (-b - std::sqrt(b * b - c)) * d, N = glm::normalize(y);
        const double cos_i = -glm::dot(N, d);
        const DielectricSample s = sample_dielectric(d, N, n, 1.0);  // u = 1: always refracted
        const Vec3 to_x = x - y;
        const double along = glm::dot(to_x, s.dir);
        if (along > 0.0 && glm::length(to_x - along * s.dir) < radius)
            flux += power * (1.0 - fresnel_dielectric(cos_i, n));
    });
    return flux / (k_pi * radius * radius);
}

}  // namespace

TEST(ManifoldNee, SphereAgreesWithTheDensityOfForwardTracedRays) {
    // The curved interface focuses: the geometry term carries the sphere's curvature. Rays
    // from the light are traced on a fine regular grid over a window around the solution's
    // interface point, wide enough to hold every ray that passes within `radius` of x.
    const double n = 1.35, radius = 2e-3, window = 8 * radius;
    const int grid = 1200;
    for (const Vec3& x : {Vec3(0, 0, 0), Vec3(0.3, 0.1, 0.2), Vec3(-0.5, 0.2, 0.6), Vec3(0.2, -0.1, -0.4)}) {
        const DirectionalLight sun = directional_light(Vec3(0, 0, 1));
        const auto p = solve_refracted_path(x, Vec3(0, 0, 1), sun, n, unit_sphere);
        ASSERT_TRUE(p);
        const Vec3 y = x + p->hit.t * p->dir;
        const double parallel = counted_irradiance(x, n, radius, [&](auto&& shoot) {
            const double cell = window / grid;
            for (int i = 0; i < grid; ++i)
                for (int j = 0; j < grid; ++j)
                    shoot(Vec3(y.x + (i + 0.5) * cell - 0.5 * window, y.y + (j + 0.5) * cell - 0.5 * window, 2.0),
                          Vec3(0, 0, -1), cell * cell);
        });
        EXPECT_NEAR(p->irradiance_factor / parallel, 1.0, 3e-3)
            << "directional, x = " << x.x << " " << x.y << " " << x.z;

        const Vec3 at(0.4, -0.3, 3.0);
        const auto q = solve_refracted_path(x, glm::normalize(at - x), point_light(at), n, unit_sphere);
        ASSERT_TRUE(q);
        const Frame f = Frame::from_normal(-q->out_dir);
        const double cone = window / q->out_distance;  // a window of directions around the solution's
        const double point = counted_irradiance(x, n, radius, [&](auto&& shoot) {
            const double cell = cone / grid;
            for (int i = 0; i < grid; ++i)
                for (int j = 0; j < grid; ++j) {
                    const double a = (i + 0.5) * cell - 0.5 * cone, b = (j + 0.5) * cell - 0.5 * cone;
                    const double solid_angle = cell * cell / std::pow(1 + a * a + b * b, 1.5);
                    shoot(at, glm::normalize(f.to_world(Vec3(a, b, 1))), solid_angle);
                }
        });
        EXPECT_NEAR(q->irradiance_factor / point, 1.0, 3e-3) << "point, x = " << x.x << " " << x.y << " " << x.z;
    }
}

namespace {

// Every refracted path from x to the light, found from seeds spread over the sphere of
// directions (a Fibonacci lattice), duplicates merged.
std::vector<RefractedPath> all_refracted_paths(const Vec3& x, const Light& light, double n) {
    std::vector<RefractedPath> found;
    const int seeds = 256;
    for (int i = 0; i < seeds; ++i) {
        const double z = 1.0 - (2.0 * i + 1.0) / seeds, r = std::sqrt(1.0 - z * z), phi = 2.39996322972865332 * i;
        const auto p = solve_refracted_path(x, Vec3(r * std::cos(phi), r * std::sin(phi), z), light, n, unit_sphere);
        if (!p) continue;
        const bool known = std::any_of(found.begin(), found.end(),
                                       [&](const RefractedPath& f) { return glm::length(f.dir - p->dir) < 1e-6; });
        if (!known) found.push_back(*p);
    }
    return found;
}

}  // namespace

TEST(ManifoldNee, SphereSolutionsBeyondTheSeedsAreMeasured) {
    // A directional light over a sphere of ior 1.35: where several refracted paths reach a
    // point, the straight seed finds one, and near the edge of the shadow zone under the rim
    // (where the solution leaves close to the critical angle) Newton can stall. Measured over
    // the sphere's volume (a meridian grid weighted by the distance from the axis): the shares
    // of the volume that is unlit, has several paths, or has one that the seed misses, and the
    // share of the delta light's irradiance (summed over all paths) that the seeded solution
    // misses in each case. At the centre, by symmetry, the axial path is the only one.
    const double n = 1.35;
    const DirectionalLight sun = directional_light(Vec3(0, 0, 1));
    EXPECT_EQ(all_refracted_paths(Vec3(0.0), sun, n).size(), 1u);
    double volume = 0.0, unlit = 0.0, several = 0.0, stalled = 0.0;
    double total = 0.0, missed_several = 0.0, missed_stalled = 0.0;
    const int grid = 32;
    for (int i = 0; i < grid; ++i)
        for (int j = 0; j < 2 * grid; ++j) {
            const Vec3 x((i + 0.5) / grid, 0.0, (j + 0.5) / grid - 1.0);
            if (glm::length(x) > 0.995) continue;
            const std::vector<RefractedPath> all = all_refracted_paths(x, sun, n);
            const auto seeded = solve_refracted_path(x, Vec3(0, 0, 1), sun, n, unit_sphere);
            double sum = 0.0;
            for (const RefractedPath& p : all) sum += p.irradiance_factor;
            const double missed = sum - (seeded ? seeded->irradiance_factor : 0.0);
            EXPECT_GE(missed, -1e-6 * sum);  // the seeded solution is one of them (to rounding)
            volume += x.x;
            total += x.x * sum;
            if (all.empty()) unlit += x.x;
            if (all.size() > 1) several += x.x, missed_several += x.x * missed;
            if (all.size() == 1 && !seeded) stalled += x.x, missed_stalled += x.x * missed;
        }
    RecordProperty("volume_share_unlit_several_stalled", std::to_string(unlit / volume) + " " +
                                                             std::to_string(several / volume) + " " +
                                                             std::to_string(stalled / volume));
    RecordProperty("irradiance_share_missed_several_stalled",
                   std::to_string(missed_several / total) + " " + std::to_string(missed_stalled / total));
    std::cout << "ior " << n << ": " << 100 * unlit / volume << " % of the volume is unlit; " << 100 * several / volume
              << " % has several paths, whose missed light is " << 100 * missed_several / total << " % of all; "
              << 100 * stalled / volume << " % has one that the seed misses, " << 100 * missed_stalled / total
              << " % of all\n";
    // The share measured: BENCHMARKS.md, "mc-diffusion: walks hand over only two transport mean
    // free paths deep (issue 11)", its paragraph on glass.
    EXPECT_LT(missed_stalled, 0.005 * total);
}

namespace {

// A sphere of radius 1 holding an absorbing, scattering medium, lit by a directional and a
// point light only, seen by volpath; `material` its boundary (none: index-matched).
Json lit_sphere(const Json& material, const std::string& manifold_nee = "on", double sigma_s = 1.5) {
    Json shape = {{"type", "sphere"}, {"center", {0, 0, 0}}, {"radius", 1.0}, {"interior", "milk"}};
    if (!material.is_null()) shape["material"] = material;
    return {{"version", 1},
            {"camera", {{"eye", {0, 0, 4}}, {"look_at", {0, 0, 0}}, {"fov_y", 35}}},
            {"film", {{"width", 16}, {"height", 16}, {"spp", 32}, {"output", "m.exr"}}},
            {"media", {{{"name", "milk"}, {"type", "homogeneous"}, {"sigma_a", 0.5}, {"sigma_s", sigma_s}}}},
            {"shapes", {shape}},
            {"lights",
             {{{"type", "directional"}, {"to_light", {-1, 1, 1}}, {"irradiance", 3.0}},
              {{"type", "point"}, {"position", {1.5, -2, 1}}, {"intensity", 10.0}}}},
            {"integrator", {{"type", "volpath"}, {"manifold_nee", manifold_nee}}}};
}

}  // namespace

TEST(ManifoldNee, NearlyIndexMatchedGlassRendersAsNoGlass) {
    // ior 1 + 1e-9: the interface stops every ray and every shadow ray, yet refracts nothing
    // and reflects nothing, so MNEE through it must give what ordinary NEE gives without it.
    // With sigma_t = 12, vertices deeper than 0.38 connect by Russian roulette (clear balls).
    const Json glass = {{"type", "dielectric"}, {"ior", 1.0 + 1e-9}};
    for (const double sigma_s : {1.5, 11.5}) {
        const Film a = render_film(prepare_scene(lit_sphere(glass, "on", sigma_s).dump()));
        const Film b = render_film(prepare_scene(lit_sphere(Json(), "on", sigma_s).dump()), 7);
        for (int c = 0; c < 3; ++c) {
            const Estimate ea = image_mean(a, c), eb = image_mean(b, c);
            EXPECT_GT(eb.mean, 0.05);
            EXPECT_NEAR(ea.mean, eb.mean, 4.0 * std::hypot(ea.standard_error, eb.standard_error))
                << sigma_s << " " << c;
        }
    }
    // Off: the light is blocked by the interface, and nothing else lights the medium.
    const Film off = render_film(prepare_scene(lit_sphere(glass, "off").dump()));
    EXPECT_EQ(image_mean(off, 0).mean, 0.0);
}

namespace {

// A disk of angular radius `half_angle` (a whole number of map rows) of uniform radiance,
// irradiance 1 perpendicular to its axis, the rest of the sky black: a sun that path tracing
// can hit. Its axis is the map's +y turned by `world_from_map`.
std::shared_ptr<const Environment> sun_disk(double half_angle, const Mat3& world_from_map) {
    EnvironmentMap map;
    map.height = 720;  // a row is a quarter degree
    map.width = 2 * map.height;
    const int rows = int(std::lround(half_angle / k_pi * map.height));
    const double radiance = 1.0 / (k_pi * std::pow(std::sin(k_pi * rows / map.height), 2));  // E = L pi sin^2
    map.texels.assign(size_t(map.width) * map.height, RGB(0.0));
    std::fill_n(map.texels.begin(), size_t(map.width) * rows, RGB(radiance));
    return std::make_shared<Environment>(std::move(map), world_from_map);
}

// Thick milk under the flat top face (y = 0) of a wide glass block, seen by a camera inside
// it looking down: every path reaches the sky through that one face (the others are 4 mean
// free paths and more away), and no camera ray sees the sun or its reflection unscattered.
Json milk_under_glass(int spp) {
    return {{"version", 1},
            {"camera", {{"eye", {0, -0.05, 0}}, {"look_at", {0, -1, 0}}, {"up", {0, 0, -1}}, {"fov_y", 60}}},
            {"film", {{"width", 8}, {"height", 8}, {"spp", spp}, {"output", "m.exr"}}},
            {"media", {{{"name", "milk"}, {"type", "homogeneous"}, {"sigma_a", 0.5}, {"sigma_s", 1.5}}}},
            {"shapes",
             {{{"type", "box"},
               {"min", {-8, -4, -8}},
               {"max", {8, 0, 8}},
               {"interior", "milk"},
               {"material", {{"type", "dielectric"}, {"ior", 1.35}}}}}},
            {"lights", Json::array()},
            {"integrator", {{"type", "volpath"}}}};
}

// Milk in a glass ball of radius 1, seen from inside near its top, looking down.
Json milk_in_glass_ball(int spp) {
    Json j = milk_under_glass(spp);
    j["camera"]["eye"] = {0, 0.6, 0};
    j["shapes"][0] = {{"type", "sphere"},
                      {"center", {0, 0, 0}},
                      {"radius", 1.0},
                      {"interior", "milk"},
                      {"material", {{"type", "dielectric"}, {"ior", 1.35}}}};
    return j;
}

Estimate render_mean(Scene scene) {
    RenderSession session(std::move(scene));
    session.prepare();
    Film film(session.scene().film.width, session.scene().film.height);
    RenderOptions o;
    o.spp = session.scene().film.spp;
    o.progress = false;
    session.render(o, film);
    return image_mean(film, 0);
}

// Path tracing reaches a sun disk only by escaping through the interface within it; MNEE
// lights every vertex from the delta sun of the same irradiance. As the disk shrinks the two
// must agree. Returns the path-traced image means over MNEE's for disks of 16 and 8 degrees.
std::vector<double> path_traced_over_mnee(const std::function<Json(int spp)>& scene, int spp_8_degrees) {
    const Mat3 tilt = Mat3(glm::rotate(Mat4(1.0), glm::radians(35.0), Vec3(0, 0, 1)));
    Json delta = scene(64);
    const Vec3 axis = tilt * Vec3(0, 1, 0);
    delta["lights"] = {{{"type", "directional"}, {"to_light", {axis.x, axis.y, axis.z}}, {"irradiance", 1.0}}};
    const Estimate mnee = render_mean(parse_scene(delta.dump(), "test.json"));
    std::vector<double> ratios;
    for (const double degrees : {16.0, 8.0}) {
        Scene pt = parse_scene(scene(degrees == 8.0 ? spp_8_degrees : spp_8_degrees / 4).dump(), "test.json");
        pt.environment = sun_disk(glm::radians(degrees), tilt);
        const Estimate e = render_mean(std::move(pt));
        std::cout << "sun of " << degrees << " degrees: path traced " << e.mean << " +- " << e.standard_error
                  << ", MNEE (delta sun) " << mnee.mean << " +- " << mnee.standard_error << "\n";
        ratios.push_back(e.mean / mnee.mean);
        if (degrees == 8.0) {
            // The disk's directions differ from its axis by at most 8 degrees outside (6 inside),
            // which changes path lengths to the interface by 1 - cos(6 deg) = 0.5 %.
            EXPECT_NEAR(e.mean, mnee.mean, 4.0 * std::hypot(e.standard_error, mnee.standard_error) + 0.005 * mnee.mean);
        }
    }
    return ratios;
}

}  // namespace

TEST(ManifoldNee, PathTracingTowardsAShrinkingSunTendsToMneeThroughAFlatFace) {
    const std::vector<double> r = path_traced_over_mnee(milk_under_glass, 16384);
    RecordProperty("path_traced_over_mnee_16_8_degrees", std::to_string(r[0]) + " " + std::to_string(r[1]));
}

TEST(ManifoldNee, PathTracingTowardsAShrinkingSunTendsToMneeThroughASphere) {
    const std::vector<double> r = path_traced_over_mnee(milk_in_glass_ball, 16384);
    RecordProperty("path_traced_over_mnee_16_8_degrees", std::to_string(r[0]) + " " + std::to_string(r[1]));
}

namespace {

// The first face of `mesh` that the ray from inside crosses: its distance and outward unit
// normal (Moller-Trumbore, every face tried).
std::pair<double, Vec3> first_face(const TriangleMesh& mesh, const Ray& r) {
    std::pair<double, Vec3> best{k_infinity, Vec3(0.0)};
    for (const glm::uvec3& f : mesh.triangles) {
        const Vec3 a = mesh.positions[f.x], e1 = mesh.positions[f.y] - a, e2 = mesh.positions[f.z] - a;
        const Vec3 p = glm::cross(r.dir, e2);
        const double det = glm::dot(e1, p);
        if (std::abs(det) < 1e-14) continue;
        const Vec3 s = r.origin - a, q = glm::cross(s, e1);
        const double u = glm::dot(s, p) / det, v = glm::dot(r.dir, q) / det, t = glm::dot(e2, q) / det;
        if (u < 0 || v < 0 || u + v > 1 || !(t > 0) || t >= best.first) continue;
        Vec3 n = glm::normalize(glm::cross(e1, e2));
        if (glm::dot(n, a) < 0) n = -n;  // convex around the origin: outward
        best = {t, n};
    }
    return best;
}

}  // namespace

TEST(ManifoldNee, FacetedSphereWalksOntoTheFaceThatRefractsTowardsTheLight) {
    // Flat faces refract a directional light into parallel beams: x is lit through the face
    // whose refracted beam covers it, with the flat-face irradiance (1 - F) E cos(theta_o) /
    // cos(theta_i), times the absorbing medium's exp(-sigma_a t). The straight line towards the
    // light leaves through another face, so Newton must walk across an edge.
    Scene s;
    s.media.push_back(homogeneous_medium("absorber", RGB(0.3), RGB(0.0)));
    Shape glass = mesh_shape(icosphere(1));
    const double n = 1.5;
    glass.material = DielectricMaterial{n};
    add_bounded_shape(s, glass, 0);
    const Vec3 to_light = glm::normalize(Vec3(0.6, 0.2, 1.0));
    s.lights.push_back(std::make_shared<DirectionalLight>(to_light, RGB(2.0)));
    const SceneAccel accel(s);
    const ManifoldNee mnee(s, accel);
    SampleStream stream(3);
    Scratch scratch;
    const TriangleMesh& mesh = s.shapes[0].mesh;
    int walks = 0, lit = 0;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) {
            const Vec3 x(-0.4 + 0.2 * i, -0.4 + 0.2 * j, 0.1 * (i - j));
            const LightArrival a = mnee.arrival(x, *s.lights[0], stream, scratch);
            if (a.irradiance.is_black()) continue;  // between the faces' beams, or Newton stalled at an edge
            ++lit;
            const auto [t, N] = first_face(mesh, Ray{x, a.to_light});
            walks += glm::length(first_face(mesh, Ray{x, to_light}).second - N) > 1e-3;
            const DielectricSample out = sample_dielectric(a.to_light, -N, 1.0 / n, 1.0);  // u = 1: refracted
            EXPECT_NEAR(glm::length(out.dir - to_light), 0.0, 1e-8);
            const double cos_i = glm::dot(a.to_light, N), cos_o = glm::dot(to_light, N);
            const double expected = 2.0 * (1 - fresnel_dielectric(cos_o, n)) * cos_o / cos_i * std::exp(-0.3 * t);
            EXPECT_NEAR(a.irradiance[0] / expected, 1.0, 1e-7);
        }
    std::cout << lit << " of 25 points lit, " << walks << " through another face than the straight line's\n";
    EXPECT_GT(walks, 0);
}
