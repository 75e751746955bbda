// A light infinitely far away (the sun, as the reference scenes use it): irradiance E measured
// perpendicular to `to_light` (docs/reference-scenes.md), the same at every point.
#pragma once
#include "core/scene/light.h"

namespace pivol {

class DirectionalLight final : public Light {
public:
    DirectionalLight(const Vec3& to_light, const RGB& irradiance) : m_to_light(to_light), m_irradiance(irradiance) {}
    LightArrival arrival(const Vec3&) const override { return {m_to_light, k_infinity, m_irradiance}; }
    std::optional<Vec3> position() const override { return std::nullopt; }
    RGB emitted(const Vec3&) const override { return m_irradiance; }

private:
    Vec3 m_to_light;  // unit, from the scene towards the light
    RGB m_irradiance;
};

}  // namespace pivol
