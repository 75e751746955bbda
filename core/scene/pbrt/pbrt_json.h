// The pieces of pivol's scene format (JSON) that the pbrt-v4 translation writes everywhere.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/base/color.h"
#include "core/base/math.h"

namespace pivol {

inline nlohmann::json rgb_json(const RGB& c) { return nlohmann::json::array({c[0], c[1], c[2]}); }
inline nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

// The file a directive names: relative to the file the directive is in, as pbrt-v4 reads it.
inline std::filesystem::path named_file(const std::string& name, const std::string& naming_file) {
    const std::filesystem::path p(name);
    return p.is_absolute() ? p : std::filesystem::path(naming_file).parent_path() / p;
}

// That file as pivol's JSON names it: relative to the scene's folder `scene_dir`, where the
// translation's files resolve, or absolute where no relative path reaches it.
inline std::string scene_json_path(const std::string& name, const std::string& naming_file,
                                   const std::filesystem::path& scene_dir) {
    const std::filesystem::path p = named_file(name, naming_file);
    if (p.is_absolute()) return p.string();
    const std::filesystem::path relative = p.lexically_relative(scene_dir);
    return relative.empty() ? std::filesystem::absolute(p).string() : relative.string();
}

}  // namespace pivol
