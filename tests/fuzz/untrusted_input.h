// What pivol does with one untrusted input, shared by the fuzz targets and the replay of kept
// regressions (tests/unit/fuzz_regressions_test.cpp): a scene must parse or fail with
// InputError; a mesh must load, weld and be analysed, or fail with std::runtime_error.
// Anything else (a crash, a hang, another exception, a sanitizer report) is a bug.
#pragma once
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/mesh.h"
#include "core/scene.h"

namespace pivol::fuzz {

enum class InputKind { scene, ply, obj };

inline void process_untrusted(InputKind kind, const std::string& bytes) {
    try {
        if (kind == InputKind::scene) {
            parse_scene(bytes, "fuzz.json");
            return;
        }
        std::istringstream in(bytes);
        TriangleMesh mesh = kind == InputKind::ply ? read_ply(in) : read_obj(in);
        weld_vertices(mesh);
        analyse_topology(mesh);
    } catch (const InputError&) {
    } catch (const std::runtime_error&) {
    }
}

}  // namespace pivol::fuzz
