// Every opaque material against the physics its interface promises (core/scene/opaque_surface.h):
// a normalised lobe that it samples exactly (chi-square), f cos = reflectance x lobe with a
// reciprocal f, energy conserved, and nothing below the surface.
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "core/scene/materials/diffuse_material.h"
#include "tests/unit/chi2.h"

namespace pivol {
namespace {

struct NamedSurface {
    std::string name;
    std::shared_ptr<const OpaqueSurface> surface;
};

// Each opaque material the scene loader makes: a new one joins this list.
std::vector<NamedSurface> every_opaque_material() {
    return {{"diffuse", std::make_shared<DiffuseMaterial>(RGB(0.2, 0.5, 0.9), nullptr)}};
}

std::vector<SurfaceView> views() {
    std::vector<SurfaceView> out;
    for (const Vec3& n : {Vec3(0, 0, 1), glm::normalize(Vec3(0.4, -0.7, 0.3))})
        for (const double tilt : {0.1, 0.8, 1.4}) {
            const Frame f = Frame::from_normal(n);
            out.push_back({n, f.to_world(Vec3(std::sin(tilt), 0.0, std::cos(tilt))), Vec2(0.3, 0.6)});
        }
    return out;
}

// BRDF f = reflectance lobe / cos(theta_i), from the interface's factors.
RGB brdf(const OpaqueSurface& s, const SurfaceView& at, const Vec3& wi) {
    return s.reflectance(at) * (s.lobe_pdf(at, wi) / glm::dot(at.normal, wi));
}

TEST(OpaqueSurface, LobeSamplesItsOwnDensity) {
    for (const NamedSurface& m : every_opaque_material())
        for (const SurfaceView& at : views()) {
            SampleStream stream(7);
            const test::Chi2Result chi2 =
                test::chi2_direction_test([&](int) { return m.surface->sample_lobe(at, stream).dir; },
                                          [&](const Vec3& d) { return m.surface->lobe_pdf(at, d); }, at.normal, 200000);
            EXPECT_GT(chi2.p_value, 0.001) << m.name << ": " << chi2.table;
            for (int i = 0; i < 1000; ++i) {
                const LobeSample s = m.surface->sample_lobe(at, stream);
                EXPECT_NEAR(s.pdf, m.surface->lobe_pdf(at, s.dir), 1e-12 * s.pdf) << m.name;
                EXPECT_GE(glm::dot(s.dir, at.normal), 0.0) << m.name << ": no direction below the surface";
            }
        }
}

TEST(OpaqueSurface, LobeIsNormalisedAndZeroBelowTheSurface) {
    // Quadrature over the sphere in the normal's frame (midpoint in cos theta and phi).
    for (const NamedSurface& m : every_opaque_material())
        for (const SurfaceView& at : views()) {
            const Frame f = Frame::from_normal(at.normal);
            const int n_mu = 400, n_phi = 64;
            double above = 0.0, below = 0.0;
            for (int i = 0; i < n_mu; ++i)
                for (int j = 0; j < n_phi; ++j) {
                    const double mu = -1.0 + 2.0 * (i + 0.5) / n_mu, phi = 2.0 * k_pi * (j + 0.5) / n_phi;
                    const double s = std::sqrt(1.0 - mu * mu);
                    const double p =
                        m.surface->lobe_pdf(at, f.to_world(Vec3(s * std::cos(phi), s * std::sin(phi), mu)));
                    (mu > 0.0 ? above : below) += p * (2.0 / n_mu) * (2.0 * k_pi / n_phi);
                }
            EXPECT_NEAR(above, 1.0, 1e-4) << m.name;
            EXPECT_EQ(below, 0.0) << m.name;
        }
}

TEST(OpaqueSurface, BrdfIsReciprocalAndConservesEnergy) {
    for (const NamedSurface& m : every_opaque_material())
        for (const SurfaceView& at : views()) {
            const RGB albedo = m.surface->reflectance(at);
            for (int c = 0; c < 3; ++c) {
                EXPECT_GE(albedo[c], 0.0) << m.name;
                EXPECT_LE(albedo[c], 1.0) << m.name;
            }
            for (const SurfaceView& other : views()) {
                if (glm::length(other.normal - at.normal) > 1e-12) continue;
                // f(wo, wi) = f(wi, wo): swap the viewer and the light.
                const Vec3 wi = other.to_viewer;
                SurfaceView swapped = at;
                swapped.to_viewer = wi;
                const RGB forward = brdf(*m.surface, at, wi), backward = brdf(*m.surface, swapped, at.to_viewer);
                for (int c = 0; c < 3; ++c) EXPECT_NEAR(forward[c], backward[c], 1e-12) << m.name;
            }
        }
}

TEST(OpaqueSurface, DiffuseIsLambertian) {
    // f = rho / pi: lobe cos / pi, reflectance rho whatever the viewer, a texture's texel at uv.
    const DiffuseMaterial plain(RGB(0.25, 0.5, 0.75), nullptr);
    for (const SurfaceView& at : views()) {
        EXPECT_EQ(plain.reflectance(at), RGB(0.25, 0.5, 0.75));
        const Vec3 wi = glm::normalize(at.normal + Vec3(0.1, 0.2, -0.05));
        EXPECT_NEAR(plain.lobe_pdf(at, wi), glm::dot(at.normal, wi) / k_pi, 1e-15);
    }
    EXPECT_FALSE(plain.textured());
    auto texture = std::make_shared<const ImageTexture>(2, 1, std::vector<RGB>{RGB(0.1), RGB(0.9)}, TextureWrap::clamp);
    const DiffuseMaterial textured(RGB(0.5), texture);
    EXPECT_TRUE(textured.textured());
    EXPECT_EQ(textured.reflectance({Vec3(0, 0, 1), Vec3(0, 0, 1), Vec2(0.25, 0.5)}), texture->lookup(Vec2(0.25, 0.5)));
    EXPECT_EQ(textured.reflectance({Vec3(0, 0, 1), Vec3(0, 0, 1), Vec2(0.75, 0.5)}), texture->lookup(Vec2(0.75, 0.5)));
}

}  // namespace
}  // namespace pivol
