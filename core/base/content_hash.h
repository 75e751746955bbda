// FNV-1a, 64 bit: a hash that is the same on every machine and build (std::hash is not), for
// keys that are written to disk: a scene's content hash in image metadata and reference caches.
#pragma once
#include <cstdint>
#include <string_view>

namespace pivol {

constexpr uint64_t k_fnv_offset_basis = 14695981039346656037ull;

constexpr uint64_t fnv1a(std::string_view bytes, uint64_t hash = k_fnv_offset_basis) {
    for (const char c : bytes) {
        hash ^= uint8_t(c);
        hash *= 1099511628211ull;
    }
    return hash;
}

}  // namespace pivol
