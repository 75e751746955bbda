// The pieces of pivol's scene format (JSON) that the pbrt-v4 translation writes everywhere.
#pragma once
#include <nlohmann/json.hpp>

#include "core/base/color.h"
#include "core/base/math.h"

namespace pivol {

inline nlohmann::json rgb_json(const RGB& c) { return nlohmann::json::array({c[0], c[1], c[2]}); }
inline nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

}  // namespace pivol
