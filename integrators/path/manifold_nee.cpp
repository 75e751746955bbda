// Newton iterations for the refracted path to a delta light; see manifold_nee.h and
// docs/physics.md section 12 for the equations.
#include "integrators/path/manifold_nee.h"

#include "core/scene/dielectric.h"

namespace pivol {

namespace {

constexpr int k_max_iterations = 32;
constexpr int k_max_halvings = 12;
constexpr int k_max_starts = 4;
// Converged: the refracted ray misses the light by this much, in radians (directional) or
// relative to the path's length (point): far below any pixel or phase-function detail.
constexpr double k_tolerance = 1e-10;

// A ray from x along d refracted out of the interface, with the derivatives of its interface
// point y and its outgoing direction w with respect to d's two coordinates along the unit
// vectors `basis` perpendicular to d (ray differentials, Igehy 1999).
struct DifferentialRay {
    Vec3 dir;
    InterfaceHit hit;
    Vec3 y, out_dir;
    Vec3 basis[2], dy[2], dw[2];
};

std::optional<DifferentialRay> refract_out(const Vec3& x, const Vec3& d, double ior, InterfaceTracer trace) {
    const std::optional<InterfaceHit> hit = trace(Ray{x, d});
    if (!hit) return std::nullopt;
    const Vec3& N = hit->normal;
    // Snell's law in vector form, from index ior into index 1: w = mu d - (mu c_i - c_t) N.
    const double mu = ior, c_i = glm::dot(N, d);
    const double c_t2 = 1.0 - mu * mu * (1.0 - c_i * c_i);
    if (!(c_i > 0.0) || !(c_t2 > 0.0)) return std::nullopt;  // grazing, or total internal reflection
    const double c_t = std::sqrt(c_t2);
    DifferentialRay r{d, *hit, x + hit->t * d, glm::normalize(mu * d - (mu * c_i - c_t) * N), {}, {}, {}};
    const Frame frame = Frame::from_normal(d);
    r.basis[0] = frame.s;
    r.basis[1] = frame.t;
    for (int i = 0; i < 2; ++i) {
        const Vec3& dd = r.basis[i];
        // Transfer to the surface: y moves in the tangent plane, dy = t (dd - d (N.dd)/(N.d)).
        r.dy[i] = hit->t * (dd - d * (glm::dot(N, dd) / c_i));
        // The normal turns with y by the curvature; then the derivative of Snell's law.
        const Vec3 dN = hit->curvature * r.dy[i];
        const double dc_i = glm::dot(dN, d) + glm::dot(N, dd);
        const double dc_t = mu * mu * c_i * dc_i / c_t;
        r.dw[i] = mu * dd - (mu * dc_i - dc_t) * N - (mu * c_i - c_t) * dN;
    }
    return r;
}

// The constraint c(d) that vanishes on the refracted path to the light, with its derivatives:
// the outgoing direction's difference from the light's (directional), or the outgoing ray's
// miss vector at its closest approach to the light (point), both perpendicular to w.
struct Constraint {
    Vec3 value, derivative[2];
    double scale;  // of the value, for the tolerance: 1 (an angle) or the path's length
};

Constraint constraint(const DifferentialRay& r, const Light& light) {
    const std::optional<Vec3> at = light.position();
    if (!at) return {r.out_dir - light.arrival(r.y).to_light, {r.dw[0], r.dw[1]}, 1.0};
    const Vec3& p = *at;
    const Vec3& w = r.out_dir;
    const double s = glm::dot(p - r.y, w);
    auto across = [&w](const Vec3& v) { return v - w * glm::dot(w, v); };
    // On the solution p - y is along w and dw is perpendicular to w, so the miss vector's
    // derivative is the crossing point's in the plane through the light perpendicular to w.
    return {r.y + s * w - p, {across(r.dy[0] + s * r.dw[0]), across(r.dy[1] + s * r.dw[1])}, r.hit.t + std::abs(s)};
}

double error(const Constraint& c) { return glm::length(c.value) / c.scale; }

// Gauss-Newton step in d's two coordinates: the least-squares solution of J delta = -c (J is
// 3x2 of rank 2 with c in its column space near the root, where this is Newton's step).
std::optional<Vec2> newton_step(const Constraint& c) {
    const Vec3 &j0 = c.derivative[0], &j1 = c.derivative[1];
    const double a = glm::dot(j0, j0), b = glm::dot(j0, j1), e = glm::dot(j1, j1);
    const double det = a * e - b * b;
    if (!(det > 1e-300)) return std::nullopt;
    const double g0 = -glm::dot(j0, c.value), g1 = -glm::dot(j1, c.value);
    return Vec2((e * g0 - b * g1) / det, (a * g1 - b * g0) / det);
}

// The first guess: the straight line from x towards the light meets the interface at y0;
// the direction at x that the tangent plane at y0 would refract onto the light (exact for a
// directional light behind a flat face). The straight line itself may be beyond the critical
// angle, where nothing refracts.
std::optional<Vec3> first_guess(const Vec3& x, const Vec3& seed, const Light& light, double ior,
                                InterfaceTracer trace) {
    const std::optional<InterfaceHit> hit = trace(Ray{x, seed});
    if (!hit) return std::nullopt;
    const Vec3& N = hit->normal;
    const Vec3 y0 = x + hit->t * seed;
    const std::optional<Vec3> at = light.position();
    const Vec3 out = at ? glm::normalize(*at - y0) : light.arrival(y0).to_light;
    if (!(glm::dot(out, N) > 0.0)) return std::nullopt;          // the light is below the tangent plane
    const Vec3 tangential = (out - N * glm::dot(out, N)) / ior;  // Snell: n sin(theta_in) = sin(theta_out)
    return glm::normalize(tangential + N * std::sqrt(std::max(0.0, 1.0 - glm::dot(tangential, tangential))));
}

// Where a ray from inside sphere `s` leaves it.
std::optional<InterfaceHit> sphere_exit(const Shape& s, const Ray& ray) {
    const Vec3 o = ray.origin - s.center;
    const double b = glm::dot(o, ray.dir), disc = b * b - (glm::dot(o, o) - s.radius * s.radius);
    if (!(disc >= 0.0)) return std::nullopt;
    const double t = -b + std::sqrt(disc);
    if (!(t > 0.0)) return std::nullopt;
    return InterfaceHit{t, (o + t * ray.dir) / s.radius, 1.0 / s.radius};
}

// Newton iterations from the direction `start` until the constraint vanishes; the converged
// ray and its constraint, or none.
std::optional<std::pair<DifferentialRay, Constraint>> newton(const Vec3& x, const Vec3& start, const Light& light,
                                                             double ior, InterfaceTracer trace) {
    std::optional<DifferentialRay> ray = refract_out(x, start, ior, trace);
    if (!ray) return std::nullopt;
    Constraint c = constraint(*ray, light);
    for (int iteration = 0; error(c) > k_tolerance; ++iteration) {
        const std::optional<Vec2> step = newton_step(c);
        if (!step || iteration == k_max_iterations) return std::nullopt;
        // Backtracking: halve the step until the constraint decreases (the first steps from a
        // far seed, or across a face edge, may overshoot).
        bool improved = false;
        for (double scale = 1.0; !improved && scale > std::ldexp(1.0, -k_max_halvings); scale *= 0.5) {
            const Vec3 d = glm::normalize(ray->dir + scale * (step->x * ray->basis[0] + step->y * ray->basis[1]));
            std::optional<DifferentialRay> next = refract_out(x, d, ior, trace);
            if (!next) continue;
            const Constraint next_c = constraint(*next, light);
            if (error(next_c) < error(c)) {
                ray = next;
                c = next_c;
                improved = true;
            }
        }
        if (!improved) return std::nullopt;  // stuck at a fold of the map (a caustic)
    }
    return std::make_pair(*ray, c);
}

}  // namespace

std::optional<RefractedPath> solve_refracted_path(const Vec3& x, const Vec3& seed, const Light& light, double ior,
                                                  InterfaceTracer trace) {
    // Newton from the first guess; where it stalls (near the rim of a sphere the straight
    // line's guess can lie across a fold from the solution), again from the guess that the
    // tangent plane at the guess's own interface point gives: a fixed-point iteration of the
    // flat-face refraction, which walks towards the solution while the curvature is mild.
    std::optional<std::pair<DifferentialRay, Constraint>> solved;
    std::optional<Vec3> start = seed;
    for (int attempt = 0; attempt < k_max_starts && !solved; ++attempt) {
        start = first_guess(x, *start, light, ior, trace);
        if (!start) return std::nullopt;
        solved = newton(x, *start, light, ior, trace);
    }
    if (!solved) return std::nullopt;
    const auto& [ray, c] = *solved;
    const std::optional<Vec3> at = light.position();
    const double s = at ? glm::dot(*at - ray.y, ray.out_dir) : k_infinity;
    if (!(s > 0.0)) return std::nullopt;  // the light is behind the interface point
    // Generalised geometry term (docs/physics.md): by conservation of etendue, the irradiance
    // at x is n^2 (1 - F) times the light's irradiance (intensity) over the area that the
    // directions at x map to, per unit solid angle: the constraint Jacobian's determinant.
    const double det = glm::length(glm::cross(c.derivative[0], c.derivative[1]));
    if (!(det > 0.0)) return std::nullopt;  // on a caustic: infinite, of measure zero
    const double fresnel = fresnel_dielectric(glm::dot(ray.dir, ray.hit.normal), 1.0 / ior);
    return RefractedPath{ray.dir, ray.hit, ray.out_dir, s, ior * ior * (1.0 - fresnel) / det};
}

LightArrival ManifoldNee::arrival(const Vec3& x, const Light& light, SampleStream& stream, Scratch& scratch) const {
    const auto lease = scratch.take<RayPath>();
    RayPath& path = *lease;
    LightArrival a = light.arrival(x);
    if (a.irradiance.is_black()) return a;
    const Ray shadow{x, a.to_light};
    m_accel.trace(shadow, a.distance, path);
    if (path.surface_shape < 0) {
        a.irradiance *= path_transmittance(m_scene, shadow, path, m_method, stream);
        return a;
    }
    const Shape& shape = m_scene.shapes[path.surface_shape];
    const bool leaves_dielectric = !path.surface_from_outside && shape.dielectric() &&
                                   (m_rough == RoughInterfaces::as_smooth || !shape.rough_dielectric());
    if (!leaves_dielectric) return {a.to_light, a.distance, RGB(0.0)};
    return refracted_arrival(x, a.to_light, path.surface_shape, light, stream, scratch);
}

LightArrival ManifoldNee::refracted_arrival(const Vec3& x, const Vec3& seed, int shape, const Light& light,
                                            SampleStream& stream, Scratch& scratch) const {
    const Shape& s = m_scene.shapes[shape];
    auto trace = [&](const Ray& ray) -> std::optional<InterfaceHit> {
        if (s.type == ShapeType::sphere) return sphere_exit(s, ray);  // analytic: Newton calls it a few times
        const std::optional<SceneAccel::SurfaceHit> hit = m_accel.first_shape_hit(ray, shape, scratch);
        if (!hit) return std::nullopt;
        return InterfaceHit{hit->t, hit->normal, 0.0};  // meshes have flat faces
    };
    const LightArrival blocked{seed, 0.0, RGB(0.0)};
    const std::optional<RefractedPath> p = solve_refracted_path(x, seed, light, s.dielectric()->ior, trace);
    if (!p) return blocked;
    // The path's two straight legs through the media: inside up to the interface (which must
    // be the first surface on the way), and outside from it to the light.
    const auto lease = scratch.take<RayPath>();
    RayPath& path = *lease;
    const Ray inside{x, p->dir};
    m_accel.trace(inside, k_infinity, path);
    if (path.surface_shape != shape || std::abs(path.surface_t - p->hit.t) > 1e-6 * (p->hit.t + 1e-3)) return blocked;
    const RGB T_inside = path_transmittance(m_scene, inside, path, m_method, stream);
    const Ray outside{path.surface_point_beyond(inside), p->out_dir};
    const RGB T_outside = scene_transmittance(m_scene, m_accel, outside, p->out_distance, m_method, stream, scratch);
    return {p->dir, p->hit.t + p->out_distance,
            light.emitted(-p->out_dir) * (p->irradiance_factor * T_inside * T_outside)};
}

}  // namespace pivol
