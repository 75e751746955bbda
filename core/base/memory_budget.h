// What pivol may still allocate. The large buffers (dense grids, light caches, the film) are
// checked against it before they are allocated, so a scene too big for the machine is refused
// with the figures (exit 2) instead of being killed by the kernel part way through.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

namespace pivol {

// A cap on the whole process (`--max-memory`); 0 (the default) means the machine's memory.
void set_memory_limit(uint64_t bytes);

// Bytes the process may still allocate: the memory the kernel reports available (and, inside a
// cgroup, what its limit leaves), and under a cap the cap less what the process holds now.
uint64_t memory_available();

// "needs N, but only M are available on this machine; make it smaller" when `bytes` exceed
// memory_available(), or nothing.
std::optional<std::string> memory_shortfall(uint64_t bytes);

// Throws InputError "<what> needs N, but only M ..." when `bytes` exceed memory_available().
// `what` names the buffer and the scene file and field that sized it.
void check_memory(const std::string& what, uint64_t bytes);

// "512M", "8G", "1.5T", "100000" (bytes; binary units K, M, G, T with an optional "iB" or "B"),
// or nullopt for anything else.
std::optional<uint64_t> parse_byte_size(const std::string& text);

// "1.5 GiB", "12.0 KiB": the figures that build logs and errors print.
std::string human_bytes(uint64_t bytes);

}  // namespace pivol
