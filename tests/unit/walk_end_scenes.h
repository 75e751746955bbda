// Scenes the tests of volpath's walk ends (mc-diffusion's diffusion tail, mc-similarity's
// similarity tail) share; each takes the integrator object, whose type and parameters vary.
#pragma once
#include "core/base/json_reader.h"

namespace pivol::test {

// A forward-scattering half-space (g = 0.8, reduced albedo 0.95 as skin's red) lit and seen
// along its normal: a box 3 diffusion lengths (1 / sigma_tr = 3.2) from the pixels seen to its
// sides, 2.5 deep.
inline Json forward_half_space(const Json& integrator) {
    Json j = Json::parse(R"({
      "version": 1,
      "camera": {"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "view_height": 2},
      "film": {"width": 8, "height": 8, "spp": 1024},
      "media": [{"name": "m", "type": "homogeneous", "sigma_a": 0.04, "sigma_s": 4,
                 "phase": "henyey_greenstein", "g": 0.8}],
      "shapes": [{"name": "slab", "type": "box", "min": [-10, -10, -8], "max": [10, 10, 0], "interior": "m"}],
      "lights": [{"type": "directional", "to_light": [0, 0, 1], "irradiance": 3.14159}]
    })");
    j["integrator"] = integrator;
    return j;
}

// A white (albedo 1) sphere of phase g under a uniform sky of 1: every pixel is 1.
inline Json white_furnace(double g, const Json& integrator) {
    Json j = Json::parse(R"({
      "version": 1,
      "camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov_y": 35},
      "film": {"width": 16, "height": 16, "spp": 64},
      "media": [{"name": "white", "type": "homogeneous", "sigma_a": 0, "sigma_s": 10,
                 "phase": "henyey_greenstein", "g": 0}],
      "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "interior": "white"}],
      "lights": [{"type": "environment", "radiance": 1}]
    })");
    j["media"][0]["g"] = g;
    j["integrator"] = integrator;
    return j;
}

// A forward-scattering sphere (g = 0.9, albedos 0.997-0.992) lit by a directional and a point
// light, where light segments (docs/physics.md 3.1) carry much of the light.
inline Json lit_forward_sphere(const Json& integrator) {
    Json j = Json::parse(R"({
      "version": 1,
      "camera": {"eye": [0, 0, 4], "look_at": [0, 0, 0], "fov_y": 30},
      "film": {"width": 12, "height": 12, "spp": 1024},
      "media": [{"name": "m", "type": "homogeneous", "sigma_a": [0.05, 0.1, 0.2], "sigma_s": [15, 20, 25],
                 "phase": "henyey_greenstein", "g": 0.9}],
      "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "interior": "m"}],
      "lights": [{"type": "directional", "to_light": [0.3, 1, 0.4], "irradiance": 2},
                 {"type": "point", "position": [-1.5, 0.5, 1.0], "intensity": 1}]
    })");
    j["integrator"] = integrator;
    return j;
}

}  // namespace pivol::test
