// First-hit features from one trace of the camera ray.
#include "accel/first_hit_features.h"

#include <cmath>

namespace pivol {

namespace {

// Where the path entered a textured medium, the albedo it takes there (medium.h).
RGB single_scattering_albedo(const Medium& medium, const std::optional<RGB>& entry) {
    const Coefficients c = medium.unit_for(entry);
    RGB albedo;
    for (int i = 0; i < 3; ++i) albedo[i] = c.sigma_t()[i] > 0.0 ? c.sigma_s[i] / c.sigma_t()[i] : 0.0;
    return albedo;
}

// The outward normal of the face of `box` nearest to p (a point on it).
Vec3 box_face_normal(const Bounds3& box, const Vec3& p) {
    Vec3 normal(0.0);
    double nearest = k_infinity;
    for (int axis = 0; axis < 3; ++axis)
        for (const double side : {-1.0, 1.0}) {
            const double d = std::abs(p[axis] - (side < 0.0 ? box.lo[axis] : box.hi[axis]));
            if (d < nearest) {
                nearest = d;
                normal = Vec3(0.0);
                normal[axis] = side;
            }
        }
    return normal;
}

}  // namespace

PixelFeatures first_hit_features(const Scene& scene, const SceneAccel& accel, const Ray& ray, Scratch& scratch) {
    const auto lease = scratch.take<RayPath>();
    RayPath& path = *lease;
    accel.trace(ray, k_infinity, path);
    if (!path.segments.empty()) {
        const MediumSegment& s = path.segments.front();
        const MediumRegion& region = scene.regions[s.region];
        const Vec3 normal = s.entry_shape >= 0 ? s.entry_normal
                            : s.t0 > 0.0       ? box_face_normal(region.bounds, ray.at(s.t0))
                                               : Vec3(0.0);  // the camera is inside
        return {single_scattering_albedo(scene.media[region.medium], entry_albedo(scene, s)), normal, s.t0};
    }
    if (path.surface_shape < 0) return {};
    const Shape& shape = scene.shapes[path.surface_shape];
    const Vec3 outward = path.surface_from_outside ? path.surface_normal : -path.surface_normal;
    RGB albedo(1.0);
    if (const OpaqueSurface* surface = shape.opaque()) {
        albedo = surface->reflectance({path.surface_normal, -ray.dir, path.surface_uv});
    } else if (const int region = accel.region_of_shape(path.surface_shape); region >= 0 && path.surface_from_outside) {
        const Medium& medium = scene.media[scene.regions[region].medium];
        albedo = single_scattering_albedo(medium, medium.albedo_entering_at(path.surface_uv));
    }
    return {albedo, outward, path.surface_t};
}

}  // namespace pivol
