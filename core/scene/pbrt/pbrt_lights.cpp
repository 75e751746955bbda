// pbrt-v4's lights as pivol's: see pbrt_lights.h.
#include "core/scene/pbrt/pbrt_lights.h"

#include <glm/gtc/quaternion.hpp>

#include "core/scene/environment.h"
#include "core/scene/equal_area_sphere.h"
#include "core/scene/pbrt/pbrt_json.h"

namespace pivol {

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

double upper_hemisphere_illuminance(const std::string& path, const PbrtParameters& p) {
    const EnvironmentMap map = load_environment_map(path, 1.0, p.where().file, "", MapProjection::equal_area);
    double sum = 0.0;
    for (int y = 0; y < map.height; ++y)
        for (int x = 0; x < map.width; ++x) {
            const Vec3 w = equal_area_square_to_sphere({(x + 0.5) / map.width, (y + 0.5) / map.height});
            if (w.z > 0.0) sum += map.texels[size_t(y) * map.width + x].luminance() * w.z;
        }
    const double illuminance = sum * 4.0 * k_pi / (double(map.width) * map.height);
    if (!(illuminance > 0.0)) p.fail("illuminance", "the map is black over its upper hemisphere");
    return illuminance;
}

// ImageInfiniteLight (lights.cpp): an equal-area square map in the light's space, its RGB
// texels as radiance times `scale`; "illuminance" sets that of a surface facing the map's
// +z, which pbrt-v4 computes from the texels' luminance over that hemisphere.
Json image_infinite_light(PbrtParameters& p, double scale, const Mat4& world_from_light, const fs::path& scene_dir) {
    if (p.has("L")) p.fail("L", "give either \"L\" or an image \"filename\", not both");
    if (p.has("portal")) p.tolerate("portal", "pivol samples the whole map (no portals)");
    const std::string name = p.one_string("filename", "");
    const double illuminance = p.one_float("illuminance", -1.0);
    if (illuminance > 0.0)
        scale *= illuminance / upper_hemisphere_illuminance(named_file(name, p.where().file).string(), p);
    if (!(scale > 0.0)) p.fail("scale", "must be positive for an image map");
    Json light = Json{{"type", "environment"},
                      {"file", scene_json_path(name, p.where().file, scene_dir)},
                      {"projection", "equal_area"},
                      {"scale", scale}};
    if (const std::optional<Json> rotation = rotation_json(Mat3(world_from_light), p)) light["rotation"] = *rotation;
    return light;
}

}  // namespace

Json pbrt_light(const std::string& type, PbrtParameters& p, const Mat4& world_from_light, double imaging_ratio,
                const fs::path& scene_dir) {
    const double scale = p.one_float("scale", 1.0) * imaging_ratio;
    if (!(scale >= 0.0)) p.fail("scale", "must not be negative");
    Json light;
    if (type == "distant") {
        // lights.cpp, DistantLight::Create: L at luminance 1, times scale, times "illuminance".
        const Vec3 from = p.one_point3("from").value_or(Vec3(0.0)), to = p.one_point3("to").value_or(Vec3(0, 0, 1));
        const Vec3 to_light = Vec3(world_from_light * glm::dvec4(from - to, 0.0));
        if (!(glm::length(to_light) > 0.0)) p.fail("to", "\"from\" and \"to\" are the same point");
        const double illuminance = p.one_float("illuminance", -1.0);
        const RGB L = p.spectrum("L", SpectrumRole::emission).value_or(RGB(1.0));
        light = Json{{"type", "directional"},
                     {"to_light", vec_json(to_light)},
                     {"irradiance", rgb_json(L * scale * (illuminance > 0.0 ? illuminance : 1.0))}};
    } else if (type == "point") {
        // PointLight::Create: I at luminance 1, times scale, times "power" / (4 pi).
        const Vec3 from = p.one_point3("from").value_or(Vec3(0.0));
        const double power = p.one_float("power", -1.0);
        const RGB I = p.spectrum("I", SpectrumRole::emission).value_or(RGB(1.0));
        light = Json{{"type", "point"},
                     {"position", vec_json(Vec3(world_from_light * glm::dvec4(from, 1.0)))},
                     {"intensity", rgb_json(I * scale * (power > 0.0 ? power / (4.0 * k_pi) : 1.0))}};
    } else if (type == "infinite" && p.has("filename")) {
        light = image_infinite_light(p, scale, world_from_light, scene_dir);
    } else if (type == "infinite") {
        // UniformInfiniteLight: "illuminance" is that of an upward surface, pi L.
        const double illuminance = p.one_float("illuminance", -1.0);
        const RGB L = p.spectrum("L", SpectrumRole::emission).value_or(RGB(1.0));
        light = Json{{"type", "environment"},
                     {"radiance", rgb_json(L * scale * (illuminance > 0.0 ? illuminance / k_pi : 1.0))}};
    } else {
        p.unsupported_here("pivol's lights are \"distant\", \"point\" and \"infinite\"");
    }
    return light;
}

std::optional<Json> rotation_json(const Mat3& m, const PbrtParameters& p) {
    const Mat3 r = m / glm::length(m[0]);
    bool rotation = glm::determinant(r) > 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) rotation = rotation && std::abs(glm::dot(r[i], r[j]) - (i == j)) < 1e-9;
    if (!rotation)
        p.unsupported_here(
            "the transform mirrors, shears or scales unequally; pivol turns maps and textured spheres by rotations "
            "only");
    const glm::dquat q = glm::quat_cast(r);
    const double degrees = glm::degrees(glm::angle(q));
    if (degrees < 1e-12) return std::nullopt;
    const Vec3 axis = glm::axis(q);
    return Json::array({axis.x, axis.y, axis.z, degrees});
}

}  // namespace pivol
