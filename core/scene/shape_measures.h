// Sizes of a closed shape that estimators use to judge a medium's regime.
#pragma once
#include "core/scene/scene.h"

namespace pivol {

// Cauchy's mean chord length 4V/S: the mean length inside the shape of the chords that
// isotropic, uniformly placed lines cut through it (Cauchy 1832; for a non-convex shape a line
// may cut several chords, and 4V/S is then the mean of their lengths). A sphere's is 4r/3, a
// torus's 2a (a: the tube's radius), a slab's twice its thickness.
double mean_chord_length(const Shape& shape);

}  // namespace pivol
