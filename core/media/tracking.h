// The one tracking routine: tentative collisions inside one majorant segment, at exponential
// distances of rate sigma_maj (Woodcock tracking; Novak, Selle, Jarosz 2014, "Residual Ratio
// Tracking", Sec. 3). Delta tracking (volpath's free flights) decides at each one between a
// real and a null collision; ratio tracking (shadow-ray transmittance) multiplies by the null
// probability. Callers take their segments from DensityField::for_each_majorant.
#pragma once

#include "core/base/rng.h"
#include "core/base/sampling.h"
#include "core/base/stop_request.h"

namespace pivol {

// Calls on_collision(t, step) at each tentative collision in (ta, tb), where step is the sampled
// distance from the previous one (or from ta); on_collision returns false to stop. Returns false
// when stopped, true when the walk passed tb. A zero majorant has no collisions.
template <typename OnCollision>
bool sample_tentative_collisions(double ta, double tb, double sigma_maj, SampleStream& stream,
                                 OnCollision&& on_collision) {
    if (!(sigma_maj > 0.0)) return true;
    for (double t = ta;;) {
        const double step = sample_unit_exponential(stream.next()) / sigma_maj;
        t += step;
        if (t >= tb) return true;
        poll_stop_request();  // a dense grid may hold a walk here for long
        if (!on_collision(t, step)) return false;
    }
}

}  // namespace pivol
