// Delta lights. Directional: irradiance E measured perpendicular to `to_light`
// (docs/reference-scenes.md); point: radiant intensity I, irradiance I/r^2. The environment,
// seen by every ray that leaves the scene, is environment.h.
#pragma once
#include <variant>

#include "core/base/color.h"
#include "core/base/math.h"

namespace pivol {

// The largest value a scene may give a light (an irradiance, an intensity, a radiance, or an
// environment map's texel times its scale). Samples and their squares then stay within the
// 32-bit floats of the EXR for any but pathological geometry; an image that still overflows is
// reported and not written (render_command.cpp).
constexpr double k_max_light_value = 1e15;

struct DirectionalLight {
    Vec3 to_light;  // unit, from the scene towards the light
    RGB irradiance;
};

struct PointLight {
    Vec3 position;
    RGB intensity;  // W/sr per channel
};

// Light arriving at a point from a delta light: the unit direction towards it, the distance
// (infinite for directional lights) and the irradiance perpendicular to that direction,
// before any attenuation by media.
struct LightArrival {
    Vec3 to_light;
    double distance;
    RGB irradiance;
};

struct Light {
    std::variant<DirectionalLight, PointLight> kind;

    LightArrival arrival(const Vec3& p) const {
        if (const auto* d = std::get_if<DirectionalLight>(&kind)) return {d->to_light, k_infinity, d->irradiance};
        const auto& pl = std::get<PointLight>(kind);
        const Vec3 delta = pl.position - p;
        const double r2 = glm::dot(delta, delta);
        const double r = std::sqrt(r2);
        if (!(r > 0.0)) return {Vec3(0, 0, 1), 0.0, RGB(0.0)};  // at the light itself: undefined, no contribution
        return {delta / r, r, pl.intensity / r2};
    }
};

}  // namespace pivol
