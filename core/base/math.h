// Vector math for pivol: GLM configured once, rays, bounds and orthonormal frames.
#pragma once
#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>

namespace pivol {

using Vec3 = glm::dvec3;
using Vec2 = glm::dvec2;
using Mat3 = glm::dmat3;
using Mat4 = glm::dmat4;

inline constexpr double k_pi = 3.14159265358979323846;
inline constexpr double k_inv_pi = 1.0 / k_pi;
inline constexpr double k_inv_4pi = 1.0 / (4.0 * k_pi);
inline constexpr double k_infinity = std::numeric_limits<double>::infinity();

struct Ray {
    Vec3 origin;
    Vec3 dir;  // unit length
    Vec3 at(double t) const { return origin + t * dir; }
};

// Angle between unit vectors, accurate near 0 and pi where acos(dot) loses sqrt(eps)
// (docs/physics.md section 2).
inline double angle_between(const Vec3& u, const Vec3& v) {
    return 2.0 * std::atan2(glm::length(u - v), glm::length(u + v));
}

inline double max_component(const Vec3& v) { return std::max({v.x, v.y, v.z}); }
inline double max_abs_component(const Vec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }
inline bool is_finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Orthonormal frame around a unit normal: the branchless construction of Duff et al.,
// "Building an Orthonormal Basis, Revisited" (JCGT 6(1), 2017). It never degenerates,
// unlike cross(n, z), which fails for n = +-z.
struct Frame {
    Vec3 s, t, n;
    static Frame from_normal(const Vec3& n) {
        const double sign = std::copysign(1.0, n.z);
        const double a = -1.0 / (sign + n.z);
        const double b = n.x * n.y * a;
        return {Vec3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), Vec3(b, sign + n.y * n.y * a, -n.y), n};
    }
    Vec3 to_world(const Vec3& v) const { return v.x * s + v.y * t + v.z * n; }
    Vec3 to_local(const Vec3& v) const { return {glm::dot(v, s), glm::dot(v, t), glm::dot(v, n)}; }
};

// Axis-aligned box.
struct Bounds3 {
    Vec3 lo{k_infinity};
    Vec3 hi{-k_infinity};
    void expand(const Vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    void expand(const Bounds3& b) {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
    Vec3 extent() const { return hi - lo; }
    Vec3 center() const { return 0.5 * (lo + hi); }
    // Slab test; returns false when the ray misses. t0/t1 may be negative (origin inside).
    bool intersect(const Vec3& origin, const Vec3& dir, double& t0, double& t1) const {
        t0 = -k_infinity;
        t1 = k_infinity;
        for (int a = 0; a < 3; ++a) {
            const double inv = 1.0 / dir[a];
            double ta = (lo[a] - origin[a]) * inv;
            double tb = (hi[a] - origin[a]) * inv;
            if (std::isnan(ta) || std::isnan(tb)) {  // dir[a] == 0 and origin on a slab plane
                if (origin[a] < lo[a] || origin[a] > hi[a]) return false;
                continue;
            }
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
        }
        return t0 <= t1;
    }
};

inline Vec3 transform_point(const Mat4& m, const Vec3& p) { return Vec3(m * glm::dvec4(p, 1.0)); }
inline Vec3 transform_vector(const Mat4& m, const Vec3& v) { return Vec3(m * glm::dvec4(v, 0.0)); }

}  // namespace pivol
