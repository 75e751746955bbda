// Where a medium is: every medium is its coefficients at unit density times a density field,
// sigma(x) = sigma_unit * density(x) (core/media/medium.h). The field answers every question
// integrators, transmittance and the MPP march ask about the medium's structure -- the
// density at a point, its exact integral along a ray, and majorant segments for delta and
// ratio tracking (core/media/tracking.h) -- so none of them branches on the kind of medium.
// A new kind of medium is a new DensityField in its own file plus its line in the scene parser.
#pragma once
#include <optional>
#include <string>

#include "core/base/build_log.h"
#include "core/base/function_ref.h"
#include "core/base/math.h"

namespace pivol {

// A stretch [t0, t1] of a ray with a bound on the density over it: the unit of delta and
// ratio tracking (pbrt-v4's RayMajorantSegment; Novak et al. 2014, Sec. 3).
struct MajorantSegment {
    double t0, t1;
    double max_density;  // >= density everywhere on [t0, t1]
    bool tight;          // density == max_density on all of [t0, t1]: no null collisions
};

// The density at ray parameter t of the ray being walked. Fields evaluate it in their own frame
// (a grid in index space), so a lookup along the ray costs no transform.
using DensityAlongRay = FunctionRef<double(double)>;
// Called for each majorant segment in order along the ray; returns false to stop the walk.
using MajorantVisitor = FunctionRef<bool(const MajorantSegment&, DensityAlongRay)>;

class DensityField {
public:
    virtual ~DensityField() = default;

    virtual std::string kind() const = 0;  // the scene file's word for it, for messages
    virtual double at(const Vec3& p) const = 0;
    virtual double max_value() const = 0;
    // Density 1 everywhere: a homogeneous medium. Integrators may then use closed forms
    // (exponential free flights, analytic transmittance) instead of marching.
    virtual bool uniform() const = 0;
    // The integral of the density along the ray over [t0, t1], exactly (an optical depth per
    // unit extinction), and so monotone in t1.
    virtual double integral(const Ray& ray, double t0, double t1) const = 0;
    // Visits the majorant segments that cover the field's support within [t0, t1].
    virtual void for_each_majorant(const Ray& ray, double t0, double t1, MajorantVisitor visit) const = 0;

    // A field with an extent of its own (a grid's box) can fill a region without a boundary
    // shape; own_bounds_interval is where the whole line of `ray` crosses that extent.
    virtual std::optional<Bounds3> own_bounds() const { return std::nullopt; }
    virtual bool own_bounds_interval(const Ray&, double&, double&) const { return false; }

    // The world size of the finest detail (a grid's smallest voxel edge); 0 for none.
    virtual double feature_size() const { return 0.0; }
    // The ray length over which the field can change by at most one cell along `dir`
    // (infinite for a uniform field): the natural step of a quadrature along the ray.
    virtual double cell_length_along(const Vec3& dir) const = 0;
    // Samples per axis that resolve the field (a grid's largest dimension); 0 for a uniform one.
    virtual int detail_resolution() const { return 0; }
    // Records what building the field cost (reading a file, baking noise) in the render's log.
    virtual void record_build(BuildLog&) const {}
};

}  // namespace pivol
