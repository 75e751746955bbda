// The check every light-segments test makes (docs/physics.md 3.1: segments are an MIS partner of
// next-event estimation, or of what stands in for it): the image's expectation stays, its
// variance falls.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/base/json_reader.h"
#include "tests/unit/render_harness.h"

namespace pivol::test {

// The variance of the pixel means summed over the image (channels averaged).
inline double total_variance(const Film& f) {
    double var = 0.0;
    for (int y = 0; y < f.height(); ++y)
        for (int x = 0; x < f.width(); ++x) var += f.variance_of_mean(x, y).mean();
    return var;
}

// Renders `scene` with integrator.light_segments on (seed 3) and off (seed 4) and expects the
// image means to agree within 4 standard errors per channel (a weight left out or counted twice
// moves them by far more) and the variance with segments below 0.8 of that without.
inline void expect_segments_keep_the_mean_and_lower_the_variance(Json scene, const std::string& what) {
    scene["integrator"]["light_segments"] = "on";
    const Film on = render_film(prepare_scene(scene.dump()), 3);
    scene["integrator"]["light_segments"] = "off";
    const Film off = render_film(prepare_scene(scene.dump()), 4);
    for (int c = 0; c < 3; ++c) {
        const Estimate a = image_mean(on, c), b = image_mean(off, c);
        EXPECT_NEAR(a.mean, b.mean, 4 * std::hypot(a.standard_error, b.standard_error)) << what << " channel " << c;
        std::printf("%s channel %d: %.5f +- %.5f with segments, %.5f +- %.5f without\n", what.c_str(), c, a.mean,
                    a.standard_error, b.mean, b.standard_error);
    }
    const double ratio = total_variance(on) / total_variance(off);
    EXPECT_LT(ratio, 0.8) << what;
    std::printf("%s: variance with segments / without %.3f\n", what.c_str(), ratio);
}

}  // namespace pivol::test
