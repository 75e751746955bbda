// Distances from a point to the primitives that bound media: what SceneAccel::clearance asks of
// each primitive near the point.
#pragma once
#include <algorithm>

#include "core/base/math.h"

namespace pivol {

inline Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double s = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return a + s * ab;
}

// The point of triangle (a, b, c) nearest to p, by the Voronoi regions of its vertices, edges
// and face (Ericson, Real-Time Collision Detection, 2005, sec. 5.1.5). A degenerate triangle is
// the segments it collapses to.
inline Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    // Collapsed to a segment or a point (also within rounding, where the regions' signs lie).
    const double area2 = glm::dot(glm::cross(ab, ac), glm::cross(ab, ac));
    if (!(area2 > 1e-12 * glm::dot(ab, ab) * glm::dot(ac, ac))) {
        Vec3 best = closest_point_on_segment(p, a, b);
        for (const Vec3& q : {closest_point_on_segment(p, b, c), closest_point_on_segment(p, c, a)})
            if (glm::length(p - q) < glm::length(p - best)) best = q;
        return best;
    }
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) return a;
    const Vec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) return b;
    const Vec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) return c;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));  // edge ab
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));  // edge ac
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)  // edge bc
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    const double denom = va + vb + vc;                 // area2, up to rounding
    return a + ab * (vb / denom) + ac * (vc / denom);  // the face
}

inline double distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    return glm::length(p - closest_point_on_triangle(p, a, b, c));
}

// The point of the sphere nearest to p (at the centre every point is; then the one above it).
inline Vec3 closest_point_on_sphere_surface(const Vec3& p, const Vec3& centre, double radius) {
    const Vec3 d = p - centre;
    const double len = glm::length(d);
    return centre + (len > 0.0 ? d * (radius / len) : Vec3(0.0, 0.0, radius));
}

inline double distance_to_sphere_surface(const Vec3& p, const Vec3& centre, double radius) {
    return std::abs(glm::length(p - centre) - radius);
}

// The distance from p to the surface (the six faces) of an axis-aligned box.
inline double distance_to_box_surface(const Vec3& p, const Bounds3& box) {
    const Vec3 below = box.lo - p, above = p - box.hi;
    const Vec3 outside = glm::max(glm::max(below, above), Vec3(0.0));
    if (outside != Vec3(0.0)) return glm::length(outside);
    return std::min({-below.x, -below.y, -below.z, -above.x, -above.y, -above.z});  // inside: the nearest face
}

}  // namespace pivol
