// An isotropic point light of radiant intensity I (W/sr per channel): irradiance I / r^2 at
// distance r.
#pragma once
#include "core/scene/light.h"

namespace pivol {

class PointLight final : public Light {
public:
    PointLight(const Vec3& position, const RGB& intensity) : m_position(position), m_intensity(intensity) {}
    LightArrival arrival(const Vec3& p) const override {
        const Vec3 delta = m_position - p;
        const double r2 = glm::dot(delta, delta);
        const double r = std::sqrt(r2);
        if (!(r > 0.0)) return {Vec3(0, 0, 1), 0.0, RGB(0.0)};  // at the light itself: undefined, no contribution
        return {delta / r, r, m_intensity / r2};
    }
    std::optional<Vec3> position() const override { return m_position; }
    RGB emitted(const Vec3&) const override { return m_intensity; }

private:
    Vec3 m_position;
    RGB m_intensity;
};

}  // namespace pivol
