// Where a volume walk (volume_walk.h) may stop before it has gathered all its light, and what
// it takes for the rest: mc-diffusion's diffusion tail (diffusion_tail.h) is one. The walk asks
// at each scattering vertex; a walk with no end is volpath's, unbiased to the last vertex.
#pragma once
#include "core/base/color.h"
#include "core/base/function_ref.h"
#include "core/base/math.h"
#include "core/base/rng.h"

namespace pivol {

class WalkEnd {
public:
    virtual ~WalkEnd() = default;
    // Whether a walk whose vertex in `region` is its (vertices + 1)-th ends there.
    // deeper_than(depth) tells whether that vertex lies at least `depth` inside its object's
    // surface; it may cost a nearest-surface query, so it is asked last.
    virtual bool ends_walk(int region, int vertices, FunctionRef<bool(double depth)> deeper_than) const = 0;
    // The fewest scattering vertices after which any walk may end: before them every vertex
    // takes its own next-event estimate.
    virtual int fewest_orders() const = 0;
    // The light the ended walk would have gathered from vertex x of `region` on, towards w_out.
    // Each delta light's unscattered part, which is what next-event estimation would have taken
    // at x, is weighted by unscattered_weight(i) (i its index in Scene::lights), as the walk
    // weighs that estimate against its light segments.
    virtual RGB in_scattered(const Vec3& x, const Vec3& w_out, int region, SampleStream& stream, Scratch& scratch,
                             FunctionRef<double(int light)> unscattered_weight) const = 0;
};

}  // namespace pivol
