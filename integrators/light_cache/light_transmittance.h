// Transmittance from a point in a medium towards each delta light, shared by the integrators
// that gather single scattering (direct, mc-raymarch, pi-wkb, diffusion): from the light cache
// where it is built, else by a shadow ray; in a scene with dielectric boundaries, by manifold
// next-event estimation (manifold_nee.h), which finds the refracted way out of a dielectric
// (and there is no cache: its straight optical depths cannot cross an interface). Also the
// in-scattered radiance of all delta lights.
#pragma once
#include <memory>
#include <optional>

#include "core/base/direction_lobe.h"
#include "integrators/interface/parameters.h"
#include "integrators/interface/prepare_context.h"
#include "integrators/light_cache/light_caches.h"
#include "integrators/path/manifold_nee.h"

namespace pivol {

// Radiance per unit reflectance leaving an opaque surface point p (core/scene/opaque_surface.h)
// lit by the delta lights: sum of E lobe(to_light) times the transmittance of a shadow ray.
RGB surface_delta_lighting(const Scene& scene, const SceneAccel& accel, const Vec3& p, const DirectionLobe& lobe,
                           TransmittanceMethod method, SampleStream& stream, Scratch& scratch);

class LightTransmittance {
public:
    enum class CacheMode { automatic, on, off };
    // Reads `light_cache`, `light_cache_resolution` and `transmittance` from the parameters.
    explicit LightTransmittance(Parameters& params);
    // Builds the caches this scene needs ("auto": grid media only) and logs them.
    void prepare(const PrepareContext& context);

    // Light `light`'s arrival at x, in `region`, with the transmittance of the way folded into
    // its irradiance; inside a dielectric, along the refracted path (to_light is refracted).
    LightArrival arrival(int light, const Vec3& x, int region, SampleStream& stream, Scratch& scratch) const;
    // The same as a factor on a = the light's own arrival at x: its transmittance, and through a
    // dielectric the refracted irradiance over a's.
    RGB towards(int light, const LightArrival& a, const Vec3& x, int region, SampleStream& stream,
                Scratch& scratch) const;
    // sum over delta lights of E * P(-to_light, w_out) * T: radiance per unit sigma_s scattered
    // at x towards w_out (a propagation direction).
    RGB delta_inscatter(const Vec3& x, int region, const Vec3& w_out, SampleStream& stream, Scratch& scratch) const;

    TransmittanceMethod shadow_method() const { return m_shadow_method; }
    // Whether lights are reached through dielectric interfaces (the scene has one).
    bool refracts() const { return m_manifold.has_value(); }

private:
    CacheMode m_mode;
    int m_resolution;
    TransmittanceMethod m_shadow_method;
    const Scene* m_scene = nullptr;
    const SceneAccel* m_accel = nullptr;
    std::unique_ptr<LightCaches> m_caches;
    std::optional<ManifoldNee> m_manifold;  // only in scenes with dielectrics
};

}  // namespace pivol
