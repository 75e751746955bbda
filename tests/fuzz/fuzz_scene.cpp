// libFuzzer target: scene JSON text. Any input must parse or fail with InputError; anything
// else (a crash, a hang, another exception, a sanitizer report) is a bug. Run by `make fuzz`.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        pivol::parse_scene(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    } catch (const pivol::InputError&) {
    }
    return 0;
}
