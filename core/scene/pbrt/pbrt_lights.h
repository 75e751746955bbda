// pbrt-v4's lights (lights.cpp: DistantLight, PointLight, UniformInfiniteLight and
// ImageInfiniteLight::Create, with their photometric normalisation) as pivol's lights.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/base/math.h"
#include "core/scene/pbrt/pbrt_parameters.h"

namespace pivol {

// The light of `type` ("distant", "point", "infinite") with parameters `p`, placed by
// `world_from_light` and scaled by the film's `imaging_ratio`; files are written relative to
// `scene_dir`. Throws PbrtUnsupported for another type.
nlohmann::json pbrt_light(const std::string& type, PbrtParameters& p, const Mat4& world_from_light,
                          double imaging_ratio, const std::filesystem::path& scene_dir);

// The rotation part of `m` as pivol's [axis x, y, z, degrees] (nothing for none); a mirror or a
// shear throws PbrtUnsupported naming `p`'s directive.
std::optional<nlohmann::json> rotation_json(const Mat3& m, const PbrtParameters& p);

}  // namespace pivol
