// Scene files: JSON text to a validated Scene, with "-D" overrides and an integrator switch.
#pragma once
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace pivol {

// Reads and validates a scene file after applying `overrides` ("json/pointer=value", the
// value parsed as JSON when it parses, else taken as a string). A non-empty `integrator`
// replaces the scene's integrator (with default parameters unless it is the same one) before
// the overrides. A pbrt-v4 file (".pbrt", ".pbrt.gz") is translated first (pbrt/
// pbrt_scene_reader.h), skipping what pivol does not render if `pbrt_lenient`. Throws InputError.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {},
                 const std::string& integrator = "", bool pbrt_lenient = false);

// The same from JSON text already in memory; `file` names it in errors and anchors relative paths.
Scene parse_scene(const std::string& text, const std::string& file, const std::vector<std::string>& overrides = {},
                  const std::string& integrator = "");

// The scene as load_scene(scene.file, scene.overrides, integrator) would give it, without
// reading or building its media, grids and meshes again: how `pivol compare` renders one scene
// with several integrators from one load.
Scene with_integrator(const Scene& scene, const std::string& integrator);

}  // namespace pivol
