// A Lambertian surface (the scene file's "diffuse"): f = reflectance / pi, a constant or a
// texture over the shape's texture coordinates; its lobe is cos(theta) / pi about the normal.
#pragma once
#include <memory>

#include "core/image/image_texture.h"
#include "core/scene/opaque_surface.h"

namespace pivol {

class DiffuseMaterial final : public OpaqueSurface {
public:
    DiffuseMaterial(const RGB& reflectance, std::shared_ptr<const ImageTexture> texture)
        : m_reflectance(reflectance), m_texture(std::move(texture)) {}
    RGB reflectance(const SurfaceView& at) const override {
        return m_texture ? m_texture->lookup(at.uv) : m_reflectance;
    }
    double lobe_pdf(const SurfaceView& at, const Vec3& dir) const override { return CosineLobe(at.normal).pdf(dir); }
    LobeSample sample_lobe(const SurfaceView& at, SampleStream& stream) const override {
        return CosineLobe(at.normal).sample(stream);
    }
    bool textured() const override { return m_texture != nullptr; }

private:
    RGB m_reflectance;
    std::shared_ptr<const ImageTexture> m_texture;
};

}  // namespace pivol
