// `mc-diffusion`: volpath's walk (walk/volume_walk.h) ended inside homogeneous translucent
// objects by diffusion after K scatterings (diffusion_tail.h, a WalkEnd; Wang & Jacques 1993's
// hybrid Monte Carlo-diffusion method). Orders up to K are volpath's, exactly; the rest is a
// diffusion solve over the object seen from the walk's last vertex. Elsewhere (grids, objects
// it cannot diffuse) the walk goes on as volpath's.
//
// Parameters (all of volpath's, then mc_orders and grid_resolution): docs/integrators.md.
#pragma once
#include "integrators/diffusion/diffusion_tail.h"
#include "integrators/walk/volume_walk.h"

namespace pivol {

class McDiffusionIntegrator : public Integrator {
public:
    explicit McDiffusionIntegrator(Parameters& params);
    std::string name() const override { return "mc-diffusion"; }
    void prepare(const PrepareContext& context) override;
    RGB radiance(const Ray& ray, SampleStream& stream, Scratch& scratch) const override {
        return m_walk.radiance(ray, stream, scratch, &m_tail);
    }

private:
    VolumeWalk m_walk;
    DiffusionTail m_tail;
};

}  // namespace pivol
