// Ctrl-C and SIGTERM during a render: the handler only raises a flag; the render loop stops
// at the next sample and the application saves what it has as a partial image.
#pragma once
#include <atomic>

namespace pivol {

void install_interrupt_handlers();
// The flag the handlers raise (also settable by tests).
std::atomic<bool>& interrupt_flag();

}  // namespace pivol
