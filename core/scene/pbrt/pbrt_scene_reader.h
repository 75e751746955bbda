// pbrt-v4 scene files (`pivol render scene.pbrt`): the directives volume and translucent
// scenes use, translated into pivol's own scene format, which then loads and validates as any
// JSON scene does (scene_loader.h). What pivol cannot render faithfully stops with an error
// naming the file, line, column and directive; docs/pbrt-scenes.md lists what is read and how
// pbrt-v4's spectral, photometric conventions become pivol's RGB ones.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace pivol {

struct PbrtTranslation {
    nlohmann::json scene;  // in pivol's scene format (docs/scene-format.md)
    // Where each medium, shape and light of `scene` came from: its JSON pointer ("/shapes/2")
    // and the pbrt file and place of its directive, so a JSON error names the pbrt directive.
    std::vector<std::pair<std::string, std::string>> origins;
    std::vector<std::string> warnings;  // what pivol reads differently from pbrt-v4, one line each
};

// Reads `path` and the files it includes. `integrator` is the integrator the command line
// asks for (empty: the scene's own), so a pbrt integrator pivol lacks is no error then.
// Throws InputError naming the file, line and column. `lenient`: a directive of a feature pivol
// does not render is skipped, and a parameter it does not read ignored, each with a warning
// (a mistake in the file is still an error).
PbrtTranslation translate_pbrt_scene(const std::string& path, const std::string& integrator, bool lenient = false);

// Whether `path` names a pbrt-v4 scene (".pbrt", ".pbrt.gz") rather than a JSON one.
bool is_pbrt_scene_path(const std::string& path);

}  // namespace pivol
