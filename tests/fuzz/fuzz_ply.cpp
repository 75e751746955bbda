// libFuzzer target: PLY mesh bytes. Any input must load or fail with std::runtime_error.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    try {
        pivol::TriangleMesh mesh = pivol::read_ply(in);
        pivol::weld_vertices(mesh);
        pivol::analyse_topology(mesh);
    } catch (const std::runtime_error&) {
    }
    return 0;
}
