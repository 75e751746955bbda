// An opaque surface: it reflects a fraction of the light that meets it and absorbs the rest.
// Integrators see every opaque material through this interface and never ask which one it is:
// its reflection at a point is a reflectance (the fraction reflected, which the feature
// buffers record as the albedo) times a normalised lobe of reflected directions that it
// samples exactly, so that f(wo, wi) cos(theta_i) = reflectance(wo) lobe(wo, wi). A path that
// samples the lobe carries the reflectance as its weight; light sampling weighs light by the
// lobe's density (Veach 1997, eq. 9.11, against the light's own). A new opaque material is
// one file in core/scene/materials/ plus its line in the scene loader.
#pragma once
#include "core/base/color.h"
#include "core/base/direction_lobe.h"

namespace pivol {

// Where a path meets the surface: the unit normal on the side it arrives from, the unit
// direction back towards where it came from, and the texture coordinates.
struct SurfaceView {
    Vec3 normal;
    Vec3 to_viewer;
    Vec2 uv;
};

class OpaqueSurface {
public:
    virtual ~OpaqueSurface() = default;
    virtual RGB reflectance(const SurfaceView& at) const = 0;
    virtual double lobe_pdf(const SurfaceView& at, const Vec3& dir) const = 0;
    virtual LobeSample sample_lobe(const SurfaceView& at, SampleStream& stream) const = 0;
    // Whether a hit needs texture coordinates.
    virtual bool textured() const = 0;
};

// The surface's lobe at one point, as the light-sampling helpers take a lobe.
class SurfaceLobe final : public DirectionLobe {
public:
    SurfaceLobe(const OpaqueSurface& surface, const SurfaceView& at) : m_surface(surface), m_at(at) {}
    LobeSample sample(SampleStream& stream) const override { return m_surface.sample_lobe(m_at, stream); }
    double pdf(const Vec3& dir) const override { return m_surface.lobe_pdf(m_at, dir); }

private:
    const OpaqueSurface& m_surface;
    SurfaceView m_at;
};

}  // namespace pivol
