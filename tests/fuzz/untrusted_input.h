// What pivol does with one untrusted input, shared by the fuzz targets and the replay of kept
// regressions (tests/unit/fuzz_regressions_test.cpp): a scene must parse or fail with
// InputError; a mesh must load, weld and be analysed, or fail with std::runtime_error; a VDB
// file's grid "density" must load or fail with InputError; an EXR file must be read (as texels,
// as RGB, as pivol's film state and as the denoiser's input) or fail with std::runtime_error; a
// pbrt-v4 scene must translate and load or fail with InputError.
// Anything else (a crash, a hang, another exception, a sanitizer report) is a bug.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "apps/denoised_image.h"
#include "apps/film_state.h"
#include "core/base/memory_budget.h"
#include "core/image/image_io.h"
#include "core/media/grid_sources.h"
#include "core/scene/environment.h"
#include "core/scene/mesh.h"
#include "core/scene/scene_loader.h"

namespace pivol::fuzz {

enum class InputKind { scene, ply, obj, vdb, exr, pbrt };

// OpenVDB and OpenEXR read files only, so the bytes go to a file of this process's own first.
// Buffers beyond 1 GiB (a damaged bounding box or data window) are refused as a user's
// --max-memory would refuse them.
template <typename Load>
void load_from_capped_file(const std::string& bytes, const std::string& extension, Load&& load) {
    struct CappedFile {  // the cap and the file last as long as the load, however it ends
        std::string path;
        explicit CappedFile(const std::string& extension)
            : path((std::filesystem::temp_directory_path() / ("pivol_fuzz_" + std::to_string(getpid()) + extension))
                       .string()) {
            set_memory_limit(1ull << 30);
        }
        ~CappedFile() {
            set_memory_limit(0);
            std::error_code ec;
            std::filesystem::remove(path, ec);
        }
    } file(extension);
    std::ofstream(file.path, std::ios::binary | std::ios::trunc) << bytes;
    load(file.path);
}

inline void load_untrusted_vdb(const std::string& bytes) {
    load_from_capped_file(bytes, ".vdb", [](const std::string& path) {
        load_vdb_density(path, "density", Mat4(1.0), BadVoxelPolicy::reject, "fuzz.json", "/media/0/file");
    });
}

// What an environment map, `pivol diff`, `merge`, `--resume` and `pivol denoise` read of an
// EXR: the map, the variance layer, the film state with its validation, and the denoiser's
// layers (an InputError where one is missing).
inline void read_untrusted_exr(const std::string& bytes) {
    load_from_capped_file(bytes, ".exr", [](const std::string& path) {
        try {
            load_environment_map(path, 1.0, "fuzz.json", "/lights/0/file");
        } catch (const InputError&) {  // most EXRs are no map; the film state is read on
        }
        const ImageRGB variance = read_exr(path, "variance.");
        if (has_exr_channel(path, "state.count")) read_film_state(path);
        try {
            read_denoiser_input(path, variance);
        } catch (const InputError&) {  // most EXRs hold no feature buffers
        }
    });
}

// A pbrt-v4 scene file: read and translated, its includes resolved beside it, then loaded as
// the JSON scene it becomes.
inline void read_untrusted_pbrt(const std::string& bytes) {
    load_from_capped_file(bytes, ".pbrt", [](const std::string& path) { load_scene(path); });
}

inline void process_untrusted(InputKind kind, const std::string& bytes) {
    try {
        if (kind == InputKind::pbrt) {
            read_untrusted_pbrt(bytes);
            return;
        }
        if (kind == InputKind::scene) {
            parse_scene(bytes, "fuzz.json");
            return;
        }
        if (kind == InputKind::vdb) {
            load_untrusted_vdb(bytes);
            return;
        }
        if (kind == InputKind::exr) {
            read_untrusted_exr(bytes);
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
