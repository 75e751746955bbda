// Transmittance through every medium and boundary between two points of the scene.
#pragma once
#include "accel/scene_accel.h"
#include "core/media/transmittance.h"

namespace pivol {

// Optical depth along ray for t in (0, t_max), deterministic (analytic / quadrature);
// infinite when an opaque surface blocks the way.
RGB scene_optical_depth(const Scene& scene, const SceneAccel& accel, const Ray& ray, double t_max, Scratch& scratch);

// Transmittance along the ray with the chosen estimator; 0 when blocked.
RGB scene_transmittance(const Scene& scene, const SceneAccel& accel, const Ray& ray, double t_max,
                        TransmittanceMethod method, SampleStream& stream, Scratch& scratch);

// The optical depth along a ray already traced into `path` (as scene_optical_depth).
RGB path_optical_depth(const Scene& scene, const Ray& ray, const RayPath& path);

// The same along a ray already traced into `path`, up to its first surface (not included).
RGB path_transmittance(const Scene& scene, const Ray& ray, const RayPath& path, TransmittanceMethod method,
                       SampleStream& stream);

}  // namespace pivol
