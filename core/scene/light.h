// A delta light: what every integrator asks of one, behind one interface. The kinds are one
// file each in core/scene/lights/ plus their line in the scene loader; integrators never ask
// which kind a light is. The environment, seen by every ray that leaves the scene, is
// environment.h.
#pragma once
#include <optional>

#include "core/base/color.h"
#include "core/base/math.h"

namespace pivol {

// The largest value a scene may give a light (an irradiance, an intensity, a radiance, or an
// environment map's texel times its scale). Samples and their squares then stay within the
// 32-bit floats of the EXR for any but pathological geometry; an image that still overflows is
// reported and not written (render_command.cpp).
constexpr double k_max_light_value = 1e15;

// Light arriving at a point from a delta light: the unit direction towards it, the distance
// (infinite for a light infinitely far away) and the irradiance perpendicular to that
// direction, before any attenuation by media.
struct LightArrival {
    Vec3 to_light;
    double distance;
    RGB irradiance;
};

class Light {
public:
    virtual ~Light() = default;
    virtual LightArrival arrival(const Vec3& p) const = 0;
    // Where it is, for paths that must end on it exactly (manifold_nee.cpp's refracted paths,
    // pi-wkb's bundles turning towards it): a point, or none for a light infinitely far away,
    // which every point sees along the same arrival().to_light.
    virtual std::optional<Vec3> position() const = 0;
    // What leaves it along the unit direction `dir` (away from it): a light at a point, its
    // radiant intensity (arrival()'s irradiance is this over r^2); one infinitely far away, its
    // irradiance (arrival()'s itself). Refracted paths scale it by how they spread or focus.
    virtual RGB emitted(const Vec3& dir) const = 0;
};

}  // namespace pivol
