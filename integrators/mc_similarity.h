// `mc-similarity`: volpath's walk (walk/volume_walk.h) that, inside homogeneous forward-scattering
// objects, scatters at least K times exactly and, once a transport mean free path inside the
// surface, goes on in the object's delta-Eddington medium (walk/similarity_tail.h, a WalkEnd).
// Everything nearer the surface, and the scattering at the handover vertex, is volpath's; the
// rest follows the similarity relation, which is right where light has forgotten its direction.
// Elsewhere (grids, textured or isotropic media) the walk goes on as volpath's.
//
// Parameters (all of volpath's, then similarity_orders and similarity_depth): docs/integrators.md.
#pragma once
#include "integrators/walk/similarity_tail.h"
#include "integrators/walk/volume_walk.h"

namespace pivol {

class McSimilarityIntegrator : public Integrator {
public:
    explicit McSimilarityIntegrator(Parameters& params) : m_walk(params), m_tail(params) {}
    std::string name() const override { return "mc-similarity"; }
    void prepare(const PrepareContext& context) override {
        m_walk.prepare(context);
        m_tail.prepare(context, m_walk);
    }
    RGB radiance(const Ray& ray, SampleStream& stream, Scratch& scratch) const override {
        return m_walk.radiance(ray, stream, scratch, &m_tail);
    }

private:
    VolumeWalk m_walk;
    SimilarityTail m_tail;
};

}  // namespace pivol
