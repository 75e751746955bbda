// The similarity relation with delta-Eddington's truncation (Joseph, Wiscombe and Weinman 1976,
// "The delta-Eddington approximation for radiative flux transfer", J. Atmos. Sci. 33; similarity
// relations in transport: Wyman, Patterson and Wilson 1989, J. Comput. Phys. 81, and for
// rendering Zhao, Ramamoorthi and Bala 2014, "High-order similarity relations in radiative
// transfer"): a fraction f = g^2 of a Henyey-Greenstein medium's scattering, its second moment,
// is counted as none (a forward delta); the rest scatters by a Henyey-Greenstein lobe (where
// delta-Eddington has Eddington's 1 + 3 g* mu) of the mean cosine that keeps the first moment:
//
//   sigma_s* = (1 - g^2) sigma_s,   g* = (g - f) / (1 - f) = g / (1 + g),   sigma_a* = sigma_a.
//
// The two media share sigma_s (1 - g) = sigma_s* (1 - g*) and the first moment of their phase
// functions once the delta is counted (f + (1 - f) g* = g), so deep inside an object, where the
// radiance has forgotten most of its direction, they carry the same light (docs/physics.md 7.5);
// the reduced one scatters 1 - g^2 times as often by a far broader lobe. Used by `mc-similarity`
// (walk/similarity_tail.h) for the orders of scattering past its first few.
#pragma once
#include <optional>

#include "core/media/medium.h"

namespace pivol {

// The reduced medium of a Henyey-Greenstein medium with g > 0; none for any other (isotropic
// scattering is its own; backward and Gaussian lobes have no such form here).
std::optional<Medium> delta_eddington(const Medium& medium);

}  // namespace pivol
