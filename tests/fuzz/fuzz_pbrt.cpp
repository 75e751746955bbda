// libFuzzer target: pbrt-v4 scene files (see untrusted_input.h for what must hold). Run by `make fuzz`.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/untrusted_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    pivol::fuzz::process_untrusted(pivol::fuzz::InputKind::pbrt,
                                   std::string(reinterpret_cast<const char*>(data), size));
    return 0;
}
