// GGX microfacet reflection and transmission; see rough_dielectric.h.
#include "core/scene/rough_dielectric.h"

#include <algorithm>
#include <cmath>

#include "core/scene/dielectric.h"

namespace pivol {

namespace {

double tan2_theta(const Vec3& w) {
    const double cos2 = w.z * w.z;
    return std::max(0.0, 1.0 - cos2) / cos2;
}

Vec3 reflect(const Vec3& wo, const Vec3& n) { return -wo + 2.0 * glm::dot(wo, n) * n; }

// Snell's law through a facet of normal n (on wo's side or not): false on total internal
// reflection. eta: the index of the -z side over the +z side's; eta_prime: beyond over wo's side.
bool refract(const Vec3& wo, Vec3 n, double eta, Vec3& wt, double& eta_prime) {
    double cos_i = glm::dot(n, wo);
    eta_prime = eta;
    if (cos_i < 0.0) {  // wo is inside
        eta_prime = 1.0 / eta;
        cos_i = -cos_i;
        n = -n;
    }
    const double sin2_t = std::max(0.0, 1.0 - cos_i * cos_i) / (eta_prime * eta_prime);
    if (sin2_t >= 1.0) return false;
    const double cos_t = std::sqrt(1.0 - sin2_t);
    wt = glm::normalize(-wo / eta_prime + (cos_i / eta_prime - cos_t) * n);
    return true;
}

}  // namespace

// Walter et al. 2007 eq. 33 (GGX).
double RoughDielectric::distribution(const Vec3& wm) const {
    if (!(wm.z > 0.0)) return 0.0;
    const double cos4 = wm.z * wm.z * wm.z * wm.z, e = 1.0 + tan2_theta(wm) / (m_alpha * m_alpha);
    return 1.0 / (k_pi * m_alpha * m_alpha * cos4 * e * e);
}

// Smith's Lambda for GGX (Heitz 2014, "Understanding the masking-shadowing function", eq. 72).
double RoughDielectric::lambda(const Vec3& w) const {
    const double t2 = tan2_theta(w);
    if (!std::isfinite(t2)) return k_infinity;
    return 0.5 * (std::sqrt(1.0 + m_alpha * m_alpha * t2) - 1.0);
}

double RoughDielectric::masking(const Vec3& w) const { return 1.0 / (1.0 + lambda(w)); }

Vec3 RoughDielectric::sample_visible_normal(const Vec3& w, const Vec2& u) const {
    // Heitz 2018, listing 1: stretch to the hemisphere configuration, sample the projected
    // half disk, unstretch.
    Vec3 wh = glm::normalize(Vec3(m_alpha * w.x, m_alpha * w.y, w.z));
    if (wh.z < 0.0) wh = -wh;
    const Vec3 t1 = wh.z < 0.99999 ? glm::normalize(glm::cross(Vec3(0.0, 0.0, 1.0), wh)) : Vec3(1.0, 0.0, 0.0);
    const Vec3 t2 = glm::cross(wh, t1);
    const double r = std::sqrt(u.x), phi = 2.0 * k_pi * u.y;
    double p1 = r * std::cos(phi), p2 = r * std::sin(phi);
    const double s = 0.5 * (1.0 + wh.z);
    p2 = (1.0 - s) * std::sqrt(std::max(0.0, 1.0 - p1 * p1)) + s * p2;
    const double p3 = std::sqrt(std::max(0.0, 1.0 - p1 * p1 - p2 * p2));
    const Vec3 nh = p1 * t1 + p2 * t2 + p3 * wh;
    return glm::normalize(Vec3(m_alpha * nh.x, m_alpha * nh.y, std::max(1e-9, nh.z)));
}

double RoughDielectric::visible_normal_pdf(const Vec3& w, const Vec3& wm) const {
    return masking(w) / std::abs(w.z) * distribution(wm) * std::max(0.0, glm::dot(w, wm));
}

bool RoughDielectric::half_vector(const Vec3& wo, const Vec3& wi, Vec3& wm, double& eta_prime) const {
    const bool reflection = wo.z * wi.z > 0.0;
    eta_prime = reflection ? 1.0 : (wo.z > 0.0 ? m_eta : 1.0 / m_eta);
    // Walter et al. eq. 13 (reflection) and eq. 16 (transmission): h = -(eta_i wi + eta_o wo).
    wm = wi * eta_prime + wo;
    if (wo.z == 0.0 || wi.z == 0.0 || !(glm::dot(wm, wm) > 0.0)) return false;
    wm = glm::normalize(wm);
    if (wm.z < 0.0) wm = -wm;
    // Facets seen from behind by either direction carry no light.
    return glm::dot(wm, wi) * wi.z > 0.0 && glm::dot(wm, wo) * wo.z > 0.0;
}

double RoughDielectric::eval(const Vec3& wo, const Vec3& wi) const {
    Vec3 wm;
    double eta_prime;
    if (!half_vector(wo, wi, wm, eta_prime)) return 0.0;
    const double F = fresnel_dielectric(glm::dot(wo, wm), m_eta);
    const double G = 1.0 / (1.0 + lambda(wo) + lambda(wi));
    if (eta_prime == 1.0 && wo.z * wi.z > 0.0)  // Walter et al. eq. 20
        return distribution(wm) * G * F / std::abs(4.0 * wi.z * wo.z);
    // eq. 21, with the radiance's 1 / eta'^2
    const double denom = glm::dot(wi, wm) + glm::dot(wo, wm) / eta_prime;
    return distribution(wm) * (1.0 - F) * G *
           std::abs(glm::dot(wi, wm) * glm::dot(wo, wm) / (denom * denom * wi.z * wo.z)) / (eta_prime * eta_prime);
}

double RoughDielectric::pdf(const Vec3& wo, const Vec3& wi) const {
    Vec3 wm;
    double eta_prime;
    if (!half_vector(wo, wi, wm, eta_prime)) return 0.0;
    const double F = fresnel_dielectric(glm::dot(wo, wm), m_eta);
    const double visible = visible_normal_pdf(wo.z < 0.0 ? -wo : wo, wm);            // as sample() draws it
    if (wo.z * wi.z > 0.0) return visible / (4.0 * std::abs(glm::dot(wo, wm))) * F;  // eq. 14
    const double denom = glm::dot(wi, wm) + glm::dot(wo, wm) / eta_prime;
    return visible * std::abs(glm::dot(wi, wm)) / (denom * denom) * (1.0 - F);  // eq. 17
}

RoughDielectric::Sample RoughDielectric::sample(const Vec3& wo, double u_choice, const Vec2& u) const {
    // Normals face +z; seen from inside, the visible ones are those facing -wo.
    const Vec3 wm = sample_visible_normal(wo.z < 0.0 ? -wo : wo, u);
    const double F = fresnel_dielectric(glm::dot(wo, wm), m_eta);
    Sample s{Vec3(0.0), 0.0, 0.0, false};
    if (u_choice < F) {
        s.wi = reflect(wo, wm);
        if (!(wo.z * s.wi.z > 0.0)) return {};
    } else {
        double eta_prime;
        if (!refract(wo, wm, m_eta, s.wi, eta_prime) || !(wo.z * s.wi.z < 0.0)) return {};
        s.refracted = true;
    }
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.0)) return {};
    s.value = eval(wo, s.wi) * std::abs(s.wi.z) / s.pdf;
    return s;
}

}  // namespace pivol
