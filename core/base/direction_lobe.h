// Normalised densities of directions that can be sampled exactly: a phase function at a
// point (integrators/path/environment_lighting.h), an opaque surface's reflection
// (core/scene/opaque_surface.h), the cosine lobe of a Lambertian surface or of light leaving a
// BSSRDF's exit point. Light sampling weighs them against its own density by multiple
// importance sampling.
#pragma once
#include "core/base/math.h"
#include "core/base/rng.h"
#include "core/base/sampling.h"

namespace pivol {

struct LobeSample {
    Vec3 dir;  // looking away from the point
    double pdf;
};

class DirectionLobe {
public:
    virtual ~DirectionLobe() = default;
    virtual LobeSample sample(SampleStream& stream) const = 0;
    virtual double pdf(const Vec3& dir) const = 0;
};

// cos(theta) / pi about the unit normal n (zero below the surface).
class CosineLobe : public DirectionLobe {
public:
    explicit CosineLobe(const Vec3& n) : m_n(n) {}
    LobeSample sample(SampleStream& stream) const override {
        const Vec3 local = sample_cosine_hemisphere(stream.next2());
        return {Frame::from_normal(m_n).to_world(local), local.z * k_inv_pi};
    }
    double pdf(const Vec3& dir) const override { return std::max(0.0, glm::dot(m_n, dir)) * k_inv_pi; }

private:
    Vec3 m_n;
};

}  // namespace pivol
