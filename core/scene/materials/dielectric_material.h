// A refractive interface between two media; ior is the inside's index of refraction over the
// outside's. Smooth (core/scene/dielectric.h: Fresnel reflection and Snell refraction) at
// roughness 0, else rough (core/scene/rough_dielectric.h: GGX of alpha = roughness^2).
#pragma once
#include "core/scene/rough_dielectric.h"

namespace pivol {

struct DielectricMaterial {
    double ior;
    double roughness = 0.0;
    bool rough() const { return roughness > 0.0; }
    RoughDielectric microfacets() const { return RoughDielectric(ggx_alpha(roughness), ior); }
};

}  // namespace pivol
