// `volpath`: the unbiased volume walk (walk/volume_walk.h), every path to its last vertex; the
// reference every approximation is measured against.
//
// Parameters: docs/integrators.md (written from the declarations in VolumeWalk's constructor).
#pragma once
#include "integrators/interface/integrator.h"
#include "integrators/walk/volume_walk.h"

namespace pivol {

class VolPathIntegrator : public Integrator {
public:
    explicit VolPathIntegrator(Parameters& params) : m_walk(params) {}
    std::string name() const override { return "volpath"; }
    void prepare(const PrepareContext& context) override { m_walk.prepare(context); }
    RGB radiance(const Ray& ray, SampleStream& stream, Scratch& scratch) const override {
        return m_walk.radiance(ray, stream, scratch, nullptr);
    }

private:
    VolumeWalk m_walk;
};

}  // namespace pivol
