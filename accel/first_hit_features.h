// The feature buffers' values for one camera ray (core/image/feature_buffers.h): what the ray
// first meets, found by one trace and no random number, so they are the same whatever the
// integrator and leave its image unchanged. Where the ray first enters a medium (before any
// opaque or dielectric surface): the medium's single-scattering albedo sigma_s / sigma_t at unit
// density, the outward normal of the boundary it enters by (the face of a grid's own box) and
// the distance there. At an opaque surface: its reflectance. At a dielectric: the albedo of the
// medium it bounds, seen from outside, else white (clear glass). A ray that meets nothing: zeros.
#pragma once
#include "accel/scene_accel.h"
#include "core/image/feature_buffers.h"

namespace pivol {

PixelFeatures first_hit_features(const Scene& scene, const SceneAccel& accel, const Ray& ray, Scratch& scratch);

}  // namespace pivol
