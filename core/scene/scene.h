// The scene as the renderer sees it, after parsing and validation (scene_loader.h).
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/base/json_reader.h"
#include "core/media/medium.h"
#include "core/scene/camera.h"
#include "core/scene/environment.h"
#include "core/scene/light.h"
#include "core/scene/materials/dielectric_material.h"
#include "core/scene/mesh.h"
#include "core/scene/opaque_surface.h"

namespace pivol {

// How far from the origin any position of a scene may lie (camera, shapes after their
// transforms, point lights, grid boxes). Embree traces single-precision rays and asserts that
// their origins lie within 1.8e18 of the origin; at 1e12 a float still resolves 1e5 units.
constexpr double k_max_coordinate = 1e12;

enum class ShapeType { mesh, sphere, box };

struct Shape {
    std::string name;
    ShapeType type = ShapeType::sphere;
    TriangleMesh mesh;  // mesh and box shapes
    Vec3 center{0.0};   // sphere
    double radius = 1.0;
    Mat3 sphere_rotation{1.0};       // sphere: its own axes in the world, for its texture coordinates
    int interior_medium = -1;        // index into Scene::media, or -1
    bool interior_textured = false;  // the interior medium takes its albedo from a texture (medium.h)
    // What its boundary does to light: nothing (monostate: index-matched, it only separates
    // media), reflect what it does not absorb (an opaque surface, opaque_surface.h), or reflect
    // and refract it between two media (a dielectric). Integrators treat the three by different
    // physics (only refraction has specular chains, manifold next-event estimation and a
    // diffusion boundary condition), so they ask which of the three it does, never which material.
    std::variant<std::monostate, std::shared_ptr<const OpaqueSurface>, DielectricMaterial> material;
    Bounds3 bounds;

    bool index_matched() const { return std::holds_alternative<std::monostate>(material); }
    const OpaqueSurface* opaque() const {
        const auto* surface = std::get_if<std::shared_ptr<const OpaqueSurface>>(&material);
        return surface ? surface->get() : nullptr;
    }
    const DielectricMaterial* dielectric() const { return std::get_if<DielectricMaterial>(&material); }
    // Whether a hit on it needs texture coordinates: a textured opaque surface, or the boundary of
    // a textured medium.
    bool textured() const { return interior_textured || (opaque() && opaque()->textured()); }
    // Texture coordinates at point p of the surface, on triangle `triangle` at barycentric
    // (b1, b2) of a mesh. A sphere's are pbrt-v4's: u = phi / 2 pi about its +z, v = 1 - theta / pi
    // from +z.
    Vec2 uv_at(const Vec3& p, unsigned triangle, double b1, double b2) const {
        if (type != ShapeType::sphere) return mesh.uv_at(triangle, b1, b2);
        const Vec3 d = glm::transpose(sphere_rotation) * (p - center);
        double phi = std::atan2(d.y, d.x);
        if (phi < 0.0) phi += 2.0 * k_pi;
        const double theta = std::acos(std::clamp(d.z / glm::length(d), -1.0, 1.0));
        return {phi / (2.0 * k_pi), 1.0 - theta / k_pi};
    }
    bool rough_dielectric() const { return dielectric() && dielectric()->rough(); }
};

// A volume of space filled by one medium: the inside of a shape, or, for a grid medium that
// no shape bounds, the grid's own box.
struct MediumRegion {
    int medium = -1;
    int shape = -1;  // -1: bounded by the grid medium's box
    Bounds3 bounds;
};

struct FilmSettings {
    int width = 512, height = 384, spp = 16;
    std::string output = "out/image.exr";
    std::string png;  // empty: no preview
    double exposure = 0.0;
    double noise_threshold = 0.0;  // > 0: adaptive sampling (core/render/adaptive_sampling.h)
    bool aovs = false;             // the feature buffers (core/image/feature_buffers.h)
    bool denoise = false;          // also write OUT.denoised.exr (core/denoise/nfor.h)
};

struct IntegratorSettings {
    std::string name = "direct";
    Json params = Json::object();  // the "integrator" object without "type"
    std::string pointer = "/integrator";
};

struct Scene {
    std::string file;
    std::string units = "m";
    std::string content_hash;              // of everything the image depends on (not spp or output paths)
    std::string scene_only_hash;           // the same without the integrator and the seed, which
                                           // images compared with each other may differ in
    std::vector<std::string> overrides;    // the "-D json/pointer=value" applied, in order
    std::string resolved_json;             // the scene after overrides: what an image header records
    std::string source_json;               // the file's text, before the overrides (with_integrator)
    uint64_t inputs_hash = 0;              // of the bytes of input_files
    std::vector<std::string> input_files;  // meshes and grids read, resolved
    CameraSettings camera;
    FilmSettings film;
    std::vector<Medium> media;
    std::vector<Shape> shapes;
    std::vector<MediumRegion> regions;
    std::vector<std::shared_ptr<const Light>> lights;
    std::shared_ptr<const Environment> environment;  // none: black; shared by copies of the scene
    IntegratorSettings integrator;
    uint64_t seed = 0;

    // How messages name a shape: 'its name', or its JSON pointer when it has none.
    std::string shape_label(int shape) const {
        const std::string& name = shapes[shape].name;
        return name.empty() ? "/shapes/" + std::to_string(shape) : "'" + name + "'";
    }

    // What a ray looking along `dir` sees once it has left the scene.
    RGB environment_radiance(const Vec3& dir) const { return environment ? environment->radiance(dir) : RGB(0.0); }
    // The first shape with a dielectric boundary, or -1.
    int first_dielectric_shape() const {
        for (size_t i = 0; i < shapes.size(); ++i)
            if (shapes[i].dielectric()) return int(i);
        return -1;
    }
};

}  // namespace pivol
