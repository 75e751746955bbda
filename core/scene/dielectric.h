// Smooth dielectric interfaces: the unpolarised Fresnel reflectance of a boundary between two
// indices of refraction and the choice, by that probability, between the mirror and the
// refracted direction (Born & Wolf, Principles of Optics, 7th ed., sec. 1.5.2; sampled as in
// Pharr, Jakob & Humphreys, PBRT 4th ed., sec. 9.5).
#pragma once
#include "core/base/math.h"

namespace pivol {

// Reflectances of the s- (perpendicular) and p- (parallel) polarised parts.
struct FresnelReflectance {
    double s, p;
    double unpolarised() const { return 0.5 * (s + p); }
};

// cos_i: cosine between the incident direction (pointing away from the surface, on the side it
// comes from) and the normal of that side; a negative cos_i means the other side, and the
// interface is seen from there (eta inverted). eta: the index of the side the normal points
// away from, over the index of the side it points into. Total internal reflection gives 1.
FresnelReflectance fresnel_polarised(double cos_i, double eta);
inline double fresnel_dielectric(double cos_i, double eta) { return fresnel_polarised(cos_i, eta).unpolarised(); }

struct DielectricSample {
    Vec3 dir;        // unit
    bool refracted;  // false: mirror reflection (total internal reflection included)
};

// The next direction of a ray travelling along `dir` that meets a smooth interface with unit
// normal n facing it (dot(n, dir) < 0): reflected with probability F, refracted (Snell's law)
// with probability 1 - F, so the Fresnel factor over its probability is 1. eta: the index
// beyond the interface over the index on the ray's side. u in [0, 1).
DielectricSample sample_dielectric(const Vec3& dir, const Vec3& n, double eta, double u);

}  // namespace pivol
