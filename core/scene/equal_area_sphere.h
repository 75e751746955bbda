// The equal-area octahedral mapping between the unit square and the sphere of directions
// (Clarberg 2008, "Fast equal-area mapping of the (hemi)sphere using SIMD", JGT 13(3); the
// square's centre is +z, its corners -z), in which pbrt-v4 stores its environment maps. It
// preserves area: a texel of an N x N map covers 4 pi / N^2 steradians wherever it lies, so
// a point uniform in the texel is uniform in its solid angle.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/base/math.h"

namespace pivol {

inline Vec3 equal_area_square_to_sphere(const Vec2& p) {
    const double u = 2.0 * p.x - 1.0, v = 2.0 * p.y - 1.0;
    const double up = std::abs(u), vp = std::abs(v);
    // The signed distance from the square's inner diamond gives the hemisphere and the radius.
    const double signed_distance = 1.0 - (up + vp);
    const double r = 1.0 - std::abs(signed_distance);
    const double phi = (r == 0.0 ? 1.0 : (vp - up) / r + 1.0) * k_pi / 4.0;
    const double z = std::copysign(1.0 - r * r, signed_distance);
    const double planar = r * std::sqrt(std::max(0.0, 2.0 - r * r));
    return {std::copysign(std::cos(phi), u) * planar, std::copysign(std::sin(phi), v) * planar, z};
}

inline Vec2 equal_area_sphere_to_square(const Vec3& d) {
    const double x = std::abs(d.x), y = std::abs(d.y), z = std::abs(d.z);
    const double r = std::sqrt(std::max(0.0, 1.0 - z));
    const double a = std::max(x, y), b = a == 0.0 ? 0.0 : std::min(x, y) / a;
    double phi = std::atan(b) * 2.0 / k_pi;
    if (x < y) phi = 1.0 - phi;
    double v = phi * r, u = r - v;
    if (d.z < 0.0) {
        std::swap(u, v);
        u = 1.0 - u;
        v = 1.0 - v;
    }
    return {0.5 * (std::copysign(u, d.x) + 1.0), 0.5 * (std::copysign(v, d.y) + 1.0)};
}

}  // namespace pivol
