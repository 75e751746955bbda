// The density field of a homogeneous medium: 1 everywhere inside the shape that bounds it.
#pragma once
#include "core/media/density_field.h"

namespace pivol {

class ConstantDensity final : public DensityField {
public:
    std::string kind() const override { return "homogeneous"; }
    double at(const Vec3&) const override { return 1.0; }
    double max_value() const override { return 1.0; }
    bool uniform() const override { return true; }
    double integral(const Ray&, double t0, double t1) const override { return t1 - t0; }
    // One segment whose majorant is the density itself.
    void for_each_majorant(const Ray&, double t0, double t1, MajorantVisitor visit) const override {
        if (t0 < t1) visit({t0, t1, 1.0, true}, [](double) { return 1.0; });
    }
    double cell_length_along(const Vec3&) const override { return k_infinity; }
};

}  // namespace pivol
