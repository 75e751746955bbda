// Diffusion behind a smooth dielectric boundary (integrators/diffusion/diffusion_boundary.h)
// against known answers: the Fresnel moments against Egan & Hilgeman's fit and the reciprocity
// of internal and external diffuse reflectance, the exit lobe's normalisation, energy
// conservation of the Robin condition with A(eta) at albedo 1, the classical dipole's closed-form
// total with A (Jensen et al. 2001, and docs/physics.md 4.1's table), photon beam diffusion
// against that dipole, the grid solve of a lit dielectric slab against its one-dimensional
// solution, and the white furnace of a dielectric sphere under a uniform sky (both models).
#include <gtest/gtest.h>

#include "core/base/json_reader.h"
#include "core/scene/dielectric.h"
#include "integrators/diffusion/diffusion_bssrdf.h"
#include "integrators/diffusion/diffusion_profile.h"
#include "integrators/interface/parameters.h"
#include "tests/unit/render_harness.h"

using namespace pivol;

namespace {

// The integral of f(r) 2 pi r dr over (0, r_max), on a fine geometric grid.
template <typename F>
double integral_over_plane(F&& f, double r_max) {
    double sum = 0.0, r_prev = 0.0, v_prev = 0.0;
    for (double r = 1e-6; r < r_max; r *= 1.01) {
        const double v = 2.0 * k_pi * r * f(r);
        sum += 0.5 * (v + v_prev) * (r - r_prev);
        r_prev = r;
        v_prev = v;
    }
    return sum;
}

// 2 pi integral_0^1 f(mu) mu dmu: the integral of f against the cosine over the hemisphere,
// by a midpoint rule finer than the moments' own.
template <typename F>
double hemisphere_cosine_integral(F&& f) {
    constexpr int n = 1 << 20;
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
        const double mu = (k + 0.5) / n;
        sum += f(mu) * mu;
    }
    return 2.0 * k_pi * sum / n;
}

// Jensen et al. 2001's A from Egan & Hilgeman's fit of the internal diffuse reflectance.
double fitted_diffuse_reflectance(double eta) { return -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta; }

}  // namespace

// F_dr = 2 C1 from inside, integrated numerically, against the fit Jensen et al. use: it is
// within 0.1 % from eta = 1.2 to 2 (0.5 % at 1.1, measured).
TEST(DiffusionDielectric, DiffuseReflectanceMatchesEganAndHilgemansFit) {
    for (const double eta : {1.1, 1.2, 1.3, 1.4, 1.5, 2.0}) {
        const DiffusionBoundary b = DiffusionBoundary::dielectric(eta);
        EXPECT_NEAR(2.0 * b.c1 / fitted_diffuse_reflectance(eta), 1.0, eta < 1.15 ? 6e-3 : 1.5e-3) << eta;
    }
}

// Reciprocity (Stokes): the diffuse transmittance from inside is that from outside over eta^2,
// 1 - 2 C1(inside) = (1 - 2 C1(outside)) / eta^2, total internal reflection included. (A plain
// midpoint rule in mu, blind to F's kink at the critical angle, missed it by 2e-7 at eta 2.4.)
TEST(DiffusionDielectric, DiffuseTransmittanceIsReciprocal) {
    for (const double eta : {1.1, 1.33, 1.5, 2.4}) {
        const DiffusionBoundary b = DiffusionBoundary::dielectric(eta);
        EXPECT_NEAR(1.0 - 2.0 * b.c1, b.diffuse_transmittance() / (eta * eta), 1e-9) << eta;
    }
}

// The exit lobe (1 - F) / (c pi) integrates to 1 against the cosine: the exitance leaves whole.
TEST(DiffusionDielectric, ExitLobeIsNormalised) {
    for (const double eta : {1.0, 1.3, 1.5, 2.4}) {
        const DiffusionBoundary b = eta == 1.0 ? DiffusionBoundary{} : DiffusionBoundary::dielectric(eta);
        EXPECT_NEAR(hemisphere_cosine_integral([&](double mu) { return b.exit_weight(mu) * k_inv_pi; }), 1.0, 1e-6)
            << eta;
    }
}

// At albedo 1 a point source's whole power leaves the half-space, whatever the boundary: over
// the plane, C_phi integral phi + C_E integral E_n of its dipole (image at z + 4AD) is 1. This
// holds for d'Eon's A = (1 + 3 C2)/(1 - 2 C1) with the same moments in the exitance; Jensen's
// A = (1 + F_dr)/(1 - F_dr) would give 1.07 at eta = 1.3.
TEST(DiffusionDielectric, RobinConditionConservesEnergyAtAlbedoOne) {
    const double D = 1.0 / 3.0;
    for (const double eta : {1.0, 1.3, 1.5, 2.0}) {
        const DiffusionBoundary b = eta == 1.0 ? DiffusionBoundary{} : DiffusionBoundary::dielectric(eta);
        for (const double z : {0.1, 1.0}) {
            const double z_virtual = z + 4.0 * b.A() * D;
            const double out = integral_over_plane(
                [&](double r) {
                    const DipoleSurfaceField f = dipole_surface_field(r, z, z_virtual, D, 0.0);
                    return b.fluence_weight() * f.fluence + b.flux_weight() * f.flux;
                },
                1e7);
            EXPECT_NEAR(out, 1.0, 2e-4) << eta << " " << z;
        }
    }
}

// The classical dipole with a Fresnel boundary: its profile integrated over the plane equals its
// closed-form total at eta = 1.3 and 1.5, and the closed form reproduces docs/physics.md 4.1's
// R_d (skim milk at 1.3, marble at 1.5, with the fit's A as that table was computed).
TEST(DiffusionDielectric, ClassicalDipoleTotalWithAFresnelBoundary) {
    for (const double eta : {1.3, 1.5}) {
        const double A = DiffusionBoundary::dielectric(eta).A();
        for (const double reduced_albedo : {0.5, 0.9, 0.99}) {
            const double numeric = integral_over_plane(
                [&](double r) { return classical_dipole_exitance(1.0 - reduced_albedo, reduced_albedo, 0.0, r, A); },
                1e5);
            EXPECT_NEAR(numeric, classical_dipole_total_reflectance(reduced_albedo, A), 2e-4) << eta;
        }
    }
    struct Row {
        double eta, sigma_s_reduced[3], sigma_a[3], R_d[3];
    };
    for (const Row& row : {Row{1.3, {0.70, 1.22, 1.90}, {0.0014, 0.0025, 0.0142}, {0.815, 0.813, 0.682}},
                           Row{1.5, {2.19, 2.62, 3.00}, {0.0021, 0.0041, 0.0071}, {0.830, 0.791, 0.753}}}) {
        const double F_dr = fitted_diffuse_reflectance(row.eta), A = (1.0 + F_dr) / (1.0 - F_dr);
        for (int c = 0; c < 3; ++c) {
            const double reduced_albedo = row.sigma_s_reduced[c] / (row.sigma_s_reduced[c] + row.sigma_a[c]);
            EXPECT_NEAR(classical_dipole_total_reflectance(reduced_albedo, A), row.R_d[c], 6e-4) << row.eta << " " << c;
        }
    }
}

// Photon beam diffusion behind the boundary (orders >= 2, plus single scattering through it)
// against the classical dipole's total with the same A, isotropic scattering, at eta 1.3 and 1.5
// and albedo 0.9, 0.99, 0.999 (measured, with the index-matched profile against the dipole:
// BENCHMARKS.md, "Translucent objects: `skin_torus` (issue 11, first measurement)", its last
// paragraph).
TEST(DiffusionDielectric, BeamProfileAgainstTheDipole) {
    struct Row {
        double eta, albedo, low, high;
    };
    const PhaseFunction phase(HenyeyGreensteinPhase{0.0});
    for (const Row& row : {Row{1.3, 0.9, -0.02, 0.03}, Row{1.3, 0.99, 0.02, 0.07}, Row{1.3, 0.999, 0.02, 0.07},
                           Row{1.5, 0.9, -0.19, -0.13}, Row{1.5, 0.99, -0.02, 0.03}, Row{1.5, 0.999, 0.0, 0.05}}) {
        const DiffusionBoundary b = DiffusionBoundary::dielectric(row.eta);
        const DiffusionProfile profile({RGB(1.0 - row.albedo), RGB(row.albedo)}, phase, b);
        const double total = profile.total_reflectance().r + single_scattering_reflectance(row.albedo, phase, b);
        const double relative = total / classical_dipole_total_reflectance(row.albedo, b.A()) - 1.0;
        EXPECT_GT(relative, row.low) << row.eta << " " << row.albedo;
        EXPECT_LT(relative, row.high) << row.eta << " " << row.albedo;
    }
}

namespace {

test::PreparedScene prepare(const nlohmann::json& j) { return test::prepare_scene(j.dump()); }

DiffusionBssrdf make_bssrdf(const std::string& model, const test::PreparedScene& session) {
    Json parameters = {{"diffusion_model", model}};
    JsonReader reader(parameters, "test.json", "/integrator");
    Parameters p(reader);
    DiffusionBssrdf bssrdf(p);
    BuildLog log;
    bssrdf.prepare({session->scene(), session->accel(), log}, TransmittanceMethod::quadrature);
    return bssrdf;
}

}  // namespace

// A slab 12 wide and 6 thick of skin-like coefficients behind a dielectric of this ior, lit by a
// directional light of unit irradiance from `to_light`.
test::PreparedScene lit_dielectric_slab(double eta, const Vec3& to_light) {
    const nlohmann::json j = {
        {"version", 1},
        {"camera", {{"eye", {0, 0, 10}}, {"look_at", {0, 0, 0}}, {"fov_y", 30}}},
        {"film", {{"width", 1}, {"height", 1}, {"spp", 1}}},
        {"media",
         {{{"name", "m"},
           {"type", "homogeneous"},
           {"sigma_a", 0.5},
           {"sigma_s", 5.0},
           {"phase", "henyey_greenstein"},
           {"g", 0.8}}}},
        {"shapes",
         {{{"type", "box"},
           {"min", {-6, -6, -6}},
           {"max", {6, 6, 0}},
           {"interior", "m"},
           {"material", {{"type", "dielectric"}, {"ior", eta}}}}}},
        {"lights",
         {{{"type", "directional"}, {"to_light", {to_light.x, to_light.y, to_light.z}}, {"irradiance", 1.0}}}},
        {"integrator", {{"type", "volpath"}}}};
    return prepare(j);
}

// A thick dielectric slab lit along its normal (as GridDiffusion.LitSlabMatchesTheOneDimensional-
// Solution, behind ior 1.3 and 1.5): the unit irradiance enters times 1 - F(0) (manifold NEE
// through the flat face), the fluence is the half-space's with z_b = 2AD, phi(0) = C + B, the
// exitance M = phi(0) / (2A), and outside the surface the radiance along the normal is
// M (1 - F(0)) / (c pi). Measured at 48 and 96 cells along the slab's side: BENCHMARKS.md, "Grid
// diffusion (issue 11: a diffusion solve over the object's volume)" (the index-matched test's
// tolerance is 3 %).
TEST(DiffusionDielectric, GridLitSlabMatchesTheOneDimensionalSolution) {
    const double sigma_a = 0.5, sigma_s = 5.0, g = 0.8;
    for (const double eta : {1.3, 1.5}) {
        const auto session = lit_dielectric_slab(eta, Vec3(0, 0, 1));
        const DiffusionBoundary b = DiffusionBoundary::dielectric(eta);
        const double s_reduced = sigma_s * (1.0 - g), t_reduced = sigma_a + s_reduced, albedo = s_reduced / t_reduced;
        const double D = (2.0 * sigma_a + s_reduced) / (3.0 * t_reduced * t_reduced);
        const double sigma_tr = std::sqrt(sigma_a / D), z_b = 2.0 * b.A() * D;
        const double entering = 1.0 - fresnel_dielectric(1.0, eta);
        const double C = entering * albedo * s_reduced / (sigma_a - D * t_reduced * t_reduced);
        const double B = -C * (1.0 + z_b * t_reduced) / (1.0 + z_b * sigma_tr);
        const double M = (C + B) / (2.0 * b.A()), expected = M * b.exit_weight(1.0) * k_inv_pi;
        for (const int resolution : {48, 96}) {
            GridDiffusionSettings settings;
            settings.resolution = resolution;  // h = 0.25, 0.125: sigma'_t h = 0.38, 0.19
            const GridDiffusion grid(session->scene(), session->accel(), 0, settings);
            const double tolerance = resolution == 48 ? 0.035 : 0.02;
            EXPECT_NEAR(grid.radiance(Vec3(0.0), 1.0).g / expected, 1.0, tolerance) << eta << " " << resolution;
            const double exitance =
                hemisphere_cosine_integral([&](double mu) { return grid.radiance(Vec3(0.0), mu).g; });
            EXPECT_NEAR(exitance / M, 1.0, tolerance) << eta << " " << resolution;
        }
    }
}

// The white furnace behind a dielectric: an albedo-1 sphere of ior 1.3 and 1.5 under a uniform
// sky of radiance 1 looks like the sky exactly. Seen along the normal, the sky's Fresnel
// reflection F(0) plus the diffused light leaving through the boundary may not exceed 1 (beam:
// within 4 standard errors of its probe noise), and misses only what diffusion leaves to the
// integrator: the single scattering and unscattered light through the sphere. The grid at
// sigma'_t = 5, radius 1, the beam at sigma'_t = 50: the half-space profile at albedo 1 is wide,
// and on a sphere only 5 transport mean free paths in radius it returned far too little
// (measured: BENCHMARKS.md, "Grid diffusion (issue 11: a diffusion solve over the object's
// volume)").
TEST(DiffusionDielectric, WhiteFurnaceNeverGainsEnergy) {
    for (const double eta : {1.3, 1.5})
        for (const std::string model : {"grid", "beam"}) {
            const double sigma_t = model == "grid" ? 10.0 : 100.0;
            const nlohmann::json j = {{"version", 1},
                                      {"camera", {{"eye", {0, 0, 6}}, {"look_at", {0, 0, 0}}, {"fov_y", 30}}},
                                      {"film", {{"width", 1}, {"height", 1}, {"spp", 1}}},
                                      {"media",
                                       {{{"name", "m"},
                                         {"type", "homogeneous"},
                                         {"sigma_t", sigma_t},
                                         {"albedo", 1.0},
                                         {"phase", "henyey_greenstein"},
                                         {"g", 0.5}}}},
                                      {"shapes",
                                       {{{"type", "sphere"},
                                         {"radius", 1.0},
                                         {"interior", "m"},
                                         {"material", {{"type", "dielectric"}, {"ior", eta}}}}}},
                                      {"lights", {{{"type", "environment"}, {"radiance", 1.0}}}},
                                      {"integrator", {{"type", "volpath"}}}};
            const auto session = prepare(j);
            const Vec3 x_o(0, 0, 1), n_o(0, 0, 1);
            const double reflected = fresnel_dielectric(1.0, eta);
            {
                const DiffusionBssrdf bssrdf = make_bssrdf(model, session);
                const int n = model == "grid" ? 1 : 20000;
                double sum = 0.0, sum2 = 0.0;
                SampleStream stream(11);
                Scratch scratch;
                for (int i = 0; i < n; ++i) {
                    const double L = bssrdf.radiance(x_o, n_o, n_o, 0, std::nullopt, stream, scratch).g;
                    sum += L;
                    sum2 += L * L;
                }
                const double mean = sum / n, error = n > 1 ? std::sqrt((sum2 / n - mean * mean) / (n - 1)) : 0.0;
                const double total = reflected + mean;
                EXPECT_LT(total, 1.0 + 4.0 * error) << eta << " " << model;
                EXPECT_GT(total, 0.9) << eta << " " << model;
            }
        }
}

// The beam model on the same slab lit at 60 degrees: the profile integrated over the face is its
// total R, so the radiance leaving at cosine mu is R E cos(60) (1 - F(cos 60)) (1 - F(mu)) / (c pi),
// the delta light's irradiance transmitted in and the exitance in the normalised Fresnel lobe.
// Measured at ior 1 (index-matched), 1.3 and 1.5, and before the shadow rays started off the
// surface by more than the probe's hit error: BENCHMARKS.md, "Translucent objects: `skin_torus`
// (issue 11, first measurement)", its last paragraph.
TEST(DiffusionDielectric, BeamLitSlabTransmitsAndLeavesThroughFresnel) {
    const double cos_in = 0.5;
    for (const double eta : {1.0, 1.3, 1.5}) {
        const auto session = lit_dielectric_slab(eta, Vec3(std::sqrt(1.0 - cos_in * cos_in), 0.0, cos_in));
        const DiffusionBoundary b = eta == 1.0 ? DiffusionBoundary{} : DiffusionBoundary::dielectric(eta);
        const DiffusionProfile profile({RGB(0.5), RGB(5.0)}, PhaseFunction(HenyeyGreensteinPhase{0.8}), b);
        const DiffusionBssrdf bssrdf = make_bssrdf("beam", session);
        for (const double mu : {1.0, 0.5}) {
            const Vec3 n_o(0, 0, 1), w_o(std::sqrt(1.0 - mu * mu), 0.0, mu);
            const double expected =
                profile.total_reflectance().g * cos_in * b.transmittance(cos_in) * b.exit_weight(mu) * k_inv_pi;
            const int n = 20000;
            double sum = 0.0, sum2 = 0.0;
            SampleStream stream(5);
            Scratch scratch;
            for (int i = 0; i < n; ++i) {
                const double L = bssrdf.radiance(Vec3(0.0), n_o, w_o, 0, std::nullopt, stream, scratch).g;
                sum += L;
                sum2 += L * L;
            }
            const double mean = sum / n, error = std::sqrt((sum2 / n - mean * mean) / (n - 1));
            EXPECT_NEAR(mean, expected, 4.0 * error + 0.01 * expected) << eta << " " << mu;
        }
    }
}
