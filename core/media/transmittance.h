// Transmittance along a segment inside one medium: analytic where the density is constant; else
// the exact optical depth (DensityField::integral), or unbiased ratio tracking over the
// field's majorant segments (Novak, Selle, Jarosz 2014, "Residual Ratio Tracking", Sec. 3).
#pragma once
#include "core/base/rng.h"
#include "core/media/medium.h"

namespace pivol {

enum class TransmittanceMethod { quadrature, ratio_tracking };

// Optical depth tau = integral of sigma_t over [t0, t1] of the ray. Exact for homogeneous
// media and, to rounding, for grids: Simpson's rule between consecutive cell faces integrates
// the trilinear density (a cubic along a line inside each cell) exactly.
RGB optical_depth(const Medium& medium, const Ray& ray, double t0, double t1);

// Unbiased estimate of exp(-tau) by ratio tracking; exact for homogeneous media.
RGB ratio_tracking_transmittance(const Medium& medium, const Ray& ray, double t0, double t1, SampleStream& stream);

RGB segment_transmittance(const Medium& medium, const Ray& ray, double t0, double t1, TransmittanceMethod method,
                          SampleStream& stream);

}  // namespace pivol
