// Rough dielectric interfaces: microfacet reflection and transmission with the isotropic GGX
// (Trowbridge-Reitz) distribution of normals, Walter, Marschner, Li and Torrance 2007
// ("Microfacet models for refraction through rough surfaces": D eq. 33, Smith G1 eq. 34, the
// BSDF eqs. 20-21, the Jacobians eqs. 14 and 17), its normals sampled from the distribution of
// visible normals (Heitz 2018, "Sampling the GGX distribution of visible normals", JCGT 7(4)),
// as pbrt-v4's DielectricBxDF does (Pharr, Jakob and Humphreys, PBRT 4th ed., sec. 9.7).
//
// Directions are in the interface's local frame: +z is the macro normal, pointing into the side
// of index 1 ("outside"); eta is the index of the -z side ("inside") over that of the +z side.
// Both directions point away from the surface. The BSDF is that of radiance: a transmitted
// value carries 1 / eta'^2, eta' the index beyond over the index on wo's side (Veach 1997, sec.
// 5.2), as sample_dielectric's refraction weight does.
//
// A single-scattering microfacet model loses the light that would scatter between microfacets
// more than once (Heitz, Hanika, d'Eon and Dachsbacher 2016): the hemispherical albedo of
// roughness 1 falls a few per cent below 1 (measured in tests/unit/rough_dielectric_test.cpp and
// docs/physics.md section 11.1); pivol does not compensate it.
#pragma once
#include "core/base/math.h"

namespace pivol {

// The GGX alpha of a user's roughness r in [0, 1]: alpha = r^2, the perceptual mapping of
// Burley 2012 (pbrt-v4's RoughnessToAlpha is sqrt(r): its "remaproughness" roughness is alpha^2).
inline double ggx_alpha(double roughness) { return roughness * roughness; }

class RoughDielectric {
public:
    RoughDielectric(double alpha, double eta) : m_alpha(alpha), m_eta(eta) {}

    struct Sample {
        Vec3 wi;       // unit
        double value;  // f(wo, wi) |cos theta_i| / pdf
        double pdf;    // solid angle density of wi
        bool refracted;
    };
    // A direction wi for wo by a visible normal and the Fresnel choice between its reflection
    // and refraction; none (value 0) where the chosen direction falls on the wrong side.
    // u_choice, u in [0, 1).
    Sample sample(const Vec3& wo, double u_choice, const Vec2& u) const;
    double eval(const Vec3& wo, const Vec3& wi) const;  // f(wo, wi), without the cosine
    double pdf(const Vec3& wo, const Vec3& wi) const;

    // The distribution of normals and its Smith masking, exposed for tests.
    double distribution(const Vec3& wm) const;
    double masking(const Vec3& w) const;  // G1
    // A normal from the distribution of normals visible from w (density D_w(wm) =
    // G1(w) max(0, w . wm) D(wm) / cos theta_w), Heitz 2018's method.
    Vec3 sample_visible_normal(const Vec3& w, const Vec2& u) const;
    double visible_normal_pdf(const Vec3& w, const Vec3& wm) const;

private:
    double lambda(const Vec3& w) const;
    // The half vector of wo and wi, facing +z, and eta' (1 for a reflection); false where they
    // have none (grazing, or both on one side of the half vector's plane).
    bool half_vector(const Vec3& wo, const Vec3& wi, Vec3& wm, double& eta_prime) const;

    double m_alpha, m_eta;
};

}  // namespace pivol
